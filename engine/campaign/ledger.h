#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/trial.h"

namespace SQLite {
class Database;
class Statement;
}

namespace dasr {

class FolderLock;

/// One campaign's durable record: DIR/campaign.sqlite in WAL mode, with a manifest (campaign text
/// and hash, seed, program version, start time, host) and one row per trial, keyed by its index,
/// committed as it arrives. Rows hold only deterministic values, so separate processes (shards,
/// MPI ranks) that run disjoint trials produce rows that merge into one campaign by union.
/// Not thread-safe: one writer.
class Ledger {
 public:
  static constexpr const char* kFileName = "campaign.sqlite";

  /// Opens DIR's ledger for `campaign` as its one writer (DIR's FolderLock: InputError "another dasr
  /// run (pid N) is writing DIR" while another process writes it), creating DIR and the database if
  /// missing. An existing ledger of a different campaign (another hash) is refused with InputError
  /// unless `fresh`, which deletes it first.
  Ledger(const std::string& dir, const Campaign& campaign, bool fresh);
  /// How an existing ledger is opened: to read (stats, export, report, replay; works in a folder the
  /// user cannot write), or to add derived tables (dasr fit's rates and fits).
  enum class Access { kRead, kUpdate };
  /// Opens an existing ledger; InputError if there is none.
  explicit Ledger(const std::string& dir, Access access = Access::kRead);
  /// Whether this process may write DIR's ledger (the folder and the database file are writable).
  static bool Writable(const std::string& dir);
  ~Ledger();

  const std::string& path() const { return path_; }
  std::string Manifest(const std::string& key) const;
  /// Indices of the trials already recorded.
  std::vector<std::int64_t> DoneTrials() const;
  void InsertSeries(std::int64_t trial, const std::string& csv);
  bool HasSeries(std::int64_t trial) const;
  /// The trials whose time series are retained, in order.
  std::vector<std::int64_t> SeriesTrials() const;
  /// Up to `count` trial indices ordered by `metric` (largest first; NULLs last).
  std::vector<std::int64_t> Worst(const std::string& metric, int count) const;
  std::vector<std::int64_t> NonPassing() const;
  /// How many rows have each outcome.
  std::map<std::string, std::int64_t> OutcomeCounts() const;
  std::int64_t SeriesCount() const;
  /// The trial table as CSV (header row; metrics with 17 significant digits), ordered by trial; for a
  /// rare-event campaign, each row's level, chain, step and parent (estimator_points) at the end.
  std::string ExportCsv() const;
  void SetManifest(const std::string& key, const std::string& value);
  /// Adds wall time of a run to the manifest's `run_seconds` (summed over runs, killed ones too: the
  /// runner adds its time every second) and sets `finish_time` to now (UTC).
  void RecordRunTime(double seconds);
  /// One stored trial row: metrics by NumericMetrics() order (NaN for NULL), texts by TextMetrics()
  /// order. What travels between processes (MPI ranks) for a finished trial.
  struct Row {
    std::int64_t trial = 0;
    std::string outcome, detail, inputs;
    std::string u;  ///< the trial's point of the input space, a JSON array (replayed bit for bit)
    std::vector<double> metrics;
    std::vector<std::string> texts;
    std::string margins;  ///< MarginsJson of the trial's requirement margins (empty: an old reader's ledger)
  };
  /// The row a finished trial stores.
  static Row RowOf(const TrialRecord& record);
  /// The margins of a stored row of `campaign`, from its outcome and metrics (trial.h, Margins): what
  /// its `margins` column holds, also for a ledger written before that column existed.
  static std::vector<double> MarginsOf(const Campaign& campaign, const Row& row);
  void InsertRow(const Row& row);
  /// Commits a row of subset simulation and its place in the algorithm (table estimator_points:
  /// trial, level, chain, step, parent) in one transaction.
  void InsertSubsetRow(const Row& row, const SubsetPoint& point);
  /// The estimator_points rows (index and place; u empty), ordered by trial; none in a Monte Carlo ledger.
  std::vector<SubsetPoint> SubsetPoints() const;
  /// The same by trial, and how both exports write them: the header's last columns and each row's
  /// cells (each with its leading comma; empty cells for a trial without a place, and "" for a
  /// ledger without places).
  std::map<std::int64_t, SubsetPoint> SubsetPlaces() const;
  static std::string PlaceHeader(const std::map<std::int64_t, SubsetPoint>& places);
  static std::string PlaceCells(const std::map<std::int64_t, SubsetPoint>& places, std::int64_t trial);
  std::vector<Row> Rows() const;
  /// The stored row of one trial, if it is recorded.
  std::optional<Row> StoredRow(std::int64_t trial) const;
  /// Deletes the rows (and series) of trials >= `trial`; returns how many rows went.
  std::int64_t DeleteFrom(std::int64_t trial);
  /// A retained time series (CSV text), or empty.
  std::string Series(std::int64_t trial) const;
  /// Stores (replaces) one trial's identified rate for a channel in the table `trial_rates`:
  /// k_hat [1/s], its standard error and RMS log residual (NaN for a running estimate), and its source.
  void StoreTrialRate(std::int64_t trial, const std::string& channel, double k_hat, double se, double quality,
                      const std::string& source);
  /// Stores (replaces) one channel's rate fit k_hat = alpha k + beta in the table `fits`.
  /// Runs `writes` (Store* calls) as one transaction: one commit instead of one per row.
  void InOneTransaction(const std::function<void()>& writes);
  void StoreFit(const std::string& channel, int n, double alpha, double alpha_lower, double alpha_upper, double beta,
                double beta_lower, double beta_upper);
  /// Adds every trial row and time series of the ledger in `dir` (a shard of the same campaign:
  /// same hash) that this one lacks. Rows both hold must agree (they are deterministic); InputError
  /// otherwise. Returns the number of trial rows added.
  std::int64_t MergeFrom(const std::string& dir);

 private:
  void CreateSchema();
  /// Demands every metric column (a ledger of another dasr version is an InputError).
  // Checks the trials table's columns; has_margins_ says whether it has the margins column.
  void CheckSchema();
  // Adds the margins column to a ledger written before margins were stored, each row's from its
  // stored outcome and metrics (trial.h, Margins).
  void AddMargins(const Campaign& campaign);
  bool has_margins_ = true;
  /// The trial indices `sql` selects; `limit` >= 0 binds its one placeholder (a LIMIT).
  std::vector<std::int64_t> TrialList(const std::string& sql, int limit = -1) const;
  /// The rows `where` selects (an SQL condition on `trial`, or "1"), ordered by trial.
  std::vector<Row> SelectRows(const std::string& where, std::int64_t trial = -1) const;
  std::string path_;
  std::unique_ptr<FolderLock> lock_;  ///< the writer's (before db_: released after it closes)
  std::unique_ptr<SQLite::Database> db_;
  std::unique_ptr<SQLite::Statement> insert_row_;  ///< prepared once (after db_: destroyed first)
};

/// The campaign a ledger holds, parsed from its stored text (the base scenario and robot files are
/// read again). InputError if they have changed since the campaign ran (another hash): its
/// statistics, fits and replays would not be those of the rows.
Campaign StoredCampaign(const Ledger& ledger);

}  // namespace dasr
