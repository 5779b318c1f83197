#include "campaign/ledger.h"

#include <SQLiteCpp/SQLiteCpp.h>
#include <cctype>
#include <chrono>
#include <cstring>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <unistd.h>

#include "campaign/folder_lock.h"
#include "campaign/input_space.h"
#include "campaign/metrics.h"
#include "common/input_error.h"
#include "common/version.h"

namespace dasr {
namespace {

constexpr const char* kProgramVersion = kVersionLine;

std::string Host() {
  char name[256] = {};
  gethostname(name, sizeof(name) - 1);
  return name;
}

// `path` as the path of an SQLite URI: every byte but unreserved ones and '/' percent-encoded.
std::string UriPath(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (std::isalnum(static_cast<unsigned char>(c)) || std::strchr("/-._~", c) != nullptr) {
      out += c;
    } else {
      out += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    }
  }
  return out;
}

std::string NowUtc() {
  const std::time_t t = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

}  // namespace

Ledger::Ledger(const std::string& dir, const Campaign& campaign, bool fresh)
    : lock_(std::make_unique<FolderLock>(dir, "run")) {
  std::error_code ec;
  path_ = (std::filesystem::path(dir) / kFileName).string();
  if (fresh) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix, ec);
  }
  const bool existed = std::filesystem::exists(path_);
  try {
    db_ = std::make_unique<SQLite::Database>(path_, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db_->setBusyTimeout(10000);  // first: a reader (dasr stats) may hold the new file while it turns to WAL
    db_->exec("PRAGMA journal_mode=WAL");
    db_->exec("PRAGMA synchronous=NORMAL");
    CreateSchema();
    CheckSchema();
  } catch (const SQLite::Exception& e) {
    throw InputError(path_ + ": cannot open the campaign database (" + e.what() + ")");
  }
  const std::string hash = Manifest("campaign_hash");
  if (existed && !hash.empty() && hash != campaign.hash) {
    db_.reset();
    throw InputError(path_ + ": holds another campaign (hash " + hash + ", this file's is " + campaign.hash +
                     "): the campaign, its scenario or its robot files changed. Rerun with --fresh to start afresh, or use another --out");
  }
  if (!has_margins_) AddMargins(campaign);
  if (hash.empty()) {
    SQLite::Transaction t(*db_);
    SetManifest("campaign_name", campaign.name);
    SetManifest("campaign_source", campaign.source);
    SetManifest("campaign_text", campaign.text);
    SetManifest("campaign_hash", campaign.hash);
    SetManifest("seed", std::to_string(campaign.seed));
    SetManifest("trials", std::to_string(campaign.trials));
    SetManifest("program_version", kProgramVersion);
    SetManifest("start_time", NowUtc());
    SetManifest("host", Host());
    t.commit();
  }
}

Ledger::Ledger(const std::string& dir, Access access) {
  path_ = (std::filesystem::path(dir) / kFileName).string();
  if (!std::filesystem::exists(path_)) throw InputError(dir + ": no campaign database (" + kFileName + ") here");
  const auto open = [&](const std::string& name, int flags) {
    db_ = std::make_unique<SQLite::Database>(name, flags);
    db_->setBusyTimeout(10000);
    CheckSchema();  // the first read: where a read-only WAL database fails
  };
  try {
    open(path_, access == Access::kUpdate ? SQLite::OPEN_READWRITE : SQLite::OPEN_READONLY);
  } catch (const SQLite::Exception& e) {
    // Reading a WAL database needs its -shm file, which SQLite cannot create in a folder this process
    // cannot write. With no -wal file there either, no writer is active and the database file holds
    // every committed row: it is read as immutable.
    std::error_code ec;
    if (access == Access::kUpdate || Writable(dir) || std::filesystem::exists(path_ + "-wal", ec)) {
      throw InputError(path_ + ": cannot open the campaign database (" + e.what() + ")");
    }
    try {
      open("file:" + UriPath(std::filesystem::absolute(path_).string()) + "?immutable=1", SQLite::OPEN_READONLY | SQLite::OPEN_URI);
    } catch (const SQLite::Exception& again) {
      throw InputError(path_ + ": cannot open the campaign database (" + again.what() + ")");
    }
  }
}

bool Ledger::Writable(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kFileName).string();
  return access(dir.c_str(), W_OK) == 0 && (access(path.c_str(), W_OK) == 0 || access(path.c_str(), F_OK) != 0);
}

void Ledger::CheckSchema() {
  std::set<std::string> columns;
  SQLite::Statement q(*db_, "PRAGMA table_info(trials)");
  while (q.executeStep()) columns.insert(q.getColumn(1).getString());
  has_margins_ = columns.count("margins") == 1;
  if (columns.count("u") == 0) {
    throw InputError(path_ + ": written by an older dasr, before trials were points u of the input space (no column u); "
                     "its rows would not be this version's: rerun its campaign with --fresh");
  }
  std::vector<std::string> expected;
  for (const MetricDef& m : NumericMetrics()) expected.push_back(m.name);
  for (const TextMetricDef& m : TextMetrics()) expected.push_back(m.name);
  for (const std::string& name : expected) {
    if (columns.count(name) == 0) {
      throw InputError(path_ + ": written by another version of dasr (no column " + name + "); rerun its campaign with --fresh");
    }
  }
}

namespace {

// ", name1, name2, ..." of every metric column, numeric then text: the order of Row's metrics and texts.
std::string MetricColumnList() {
  std::string names;
  for (const MetricDef& m : NumericMetrics()) names += std::string(", ") + m.name;
  for (const TextMetricDef& m : TextMetrics()) names += std::string(", ") + m.name;
  return names;
}

}  // namespace

Ledger::~Ledger() = default;

std::vector<double> Ledger::MarginsOf(const Campaign& campaign, const Row& row) {
  TrialOutcome outcome = TrialOutcome::kNumericalFailure;  // or timed out: either did not finish
  for (TrialOutcome o : {TrialOutcome::kPass, TrialOutcome::kRequirementViolated}) {
    if (row.outcome == ToString(o)) outcome = o;
  }
  // A requirement over time's margin exists only as stored (its robustness is not a metric).
  std::vector<double> stored(campaign.requirements.size(), 0.0);
  if (!row.margins.empty()) {
    const nlohmann::json margins = nlohmann::json::parse(row.margins);
    for (std::size_t k = 0; k < stored.size() && k < margins.size(); ++k) {
      stored[k] = margins[k].is_number() ? margins[k].get<double>() : -std::numeric_limits<double>::infinity();
    }
  }
  return Margins(campaign, outcome, row.metrics, stored);
}

void Ledger::AddMargins(const Campaign& campaign) {
  const std::vector<Row> rows = SelectRows("1");
  SQLite::Transaction t(*db_);
  db_->exec("ALTER TABLE trials ADD COLUMN margins TEXT NOT NULL DEFAULT ''");
  SQLite::Statement update(*db_, "UPDATE trials SET margins = ? WHERE trial = ?");
  for (const Row& r : rows) {
    update.reset();
    update.bind(1, MarginsJson(MarginsOf(campaign, r)));
    update.bind(2, static_cast<int64_t>(r.trial));
    update.exec();
  }
  t.commit();
  has_margins_ = true;
}

void Ledger::CreateSchema() {
  db_->exec("CREATE TABLE IF NOT EXISTS manifest (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  std::string columns;
  for (const MetricDef& m : NumericMetrics()) columns += fmt::format(", {} REAL", m.name);
  for (const TextMetricDef& m : TextMetrics()) columns += fmt::format(", {} TEXT", m.name);
  db_->exec("CREATE TABLE IF NOT EXISTS trials (trial INTEGER PRIMARY KEY, outcome TEXT NOT NULL, detail TEXT NOT NULL, "
            "inputs TEXT NOT NULL, u TEXT NOT NULL" + columns + ", margins TEXT NOT NULL DEFAULT '')");
  db_->exec("CREATE TABLE IF NOT EXISTS series (trial INTEGER PRIMARY KEY, csv TEXT NOT NULL)");
  db_->exec("CREATE TABLE IF NOT EXISTS estimator_points (trial INTEGER PRIMARY KEY, level INTEGER NOT NULL, "
            "chain INTEGER NOT NULL, step INTEGER NOT NULL, parent INTEGER)");
}

void Ledger::SetManifest(const std::string& key, const std::string& value) {
  SQLite::Statement q(*db_, "INSERT OR REPLACE INTO manifest (key, value) VALUES (?, ?)");
  q.bind(1, key);
  q.bind(2, value);
  q.exec();
}

void Ledger::RecordRunTime(double seconds) {
  const std::string before = Manifest("run_seconds");
  SQLite::Transaction t(*db_);
  SetManifest("run_seconds", fmt::format("{:.3f}", (before.empty() ? 0.0 : std::stod(before)) + seconds));
  SetManifest("finish_time", NowUtc());
  t.commit();
}

std::string Ledger::Manifest(const std::string& key) const {
  SQLite::Statement q(*db_, "SELECT value FROM manifest WHERE key = ?");
  q.bind(1, key);
  return q.executeStep() ? q.getColumn(0).getString() : "";
}

std::vector<std::int64_t> Ledger::TrialList(const std::string& sql, int limit) const {
  std::vector<std::int64_t> out;
  SQLite::Statement q(*db_, sql);
  if (limit >= 0) q.bind(1, limit);
  while (q.executeStep()) out.push_back(q.getColumn(0).getInt64());
  return out;
}

std::vector<std::int64_t> Ledger::DoneTrials() const { return TrialList("SELECT trial FROM trials ORDER BY trial"); }

Ledger::Row Ledger::RowOf(const TrialRecord& r) {
  Row row{r.index, ToString(r.outcome), r.detail, r.inputs_json, UJson(r.u), {}, {}, MarginsJson(r.margins)};
  for (const MetricDef& m : NumericMetrics()) row.metrics.push_back(m.get(r.metrics));
  for (const TextMetricDef& m : TextMetrics()) row.texts.push_back(m.get(r.metrics));
  return row;
}

void Ledger::InsertRow(const Row& r) {
  if (insert_row_ == nullptr) {
    std::string marks;
    for (std::size_t i = 0; i < NumericMetrics().size() + TextMetrics().size(); ++i) marks += ", ?";
    insert_row_ = std::make_unique<SQLite::Statement>(*db_, "INSERT OR REPLACE INTO trials (trial, outcome, detail, inputs, u" +
                                                                MetricColumnList() + ", margins) VALUES (?, ?, ?, ?, ?" + marks + ", ?)");
  }
  SQLite::Statement& q = *insert_row_;
  q.reset();
  int k = 1;
  q.bind(k++, static_cast<int64_t>(r.trial));
  q.bind(k++, r.outcome);
  q.bind(k++, r.detail);
  q.bind(k++, r.inputs);
  q.bind(k++, r.u);
  for (const double x : r.metrics) {
    if (std::isfinite(x)) q.bind(k++, x);
    else q.bind(k++);  // NULL: no such value (no singular interval, or a failed trial)
  }
  for (const std::string& text : r.texts) q.bind(k++, text);
  q.bind(k++, r.margins);
  q.exec();
}

void Ledger::InsertSubsetRow(const Row& row, const SubsetPoint& point) {
  SQLite::Transaction t(*db_);
  InsertRow(row);
  SQLite::Statement q(*db_, "INSERT OR REPLACE INTO estimator_points (trial, level, chain, step, parent) VALUES (?, ?, ?, ?, ?)");
  q.bind(1, static_cast<int64_t>(point.index));
  q.bind(2, point.level);
  q.bind(3, point.chain);
  q.bind(4, point.step);
  if (point.parent >= 0) q.bind(5, static_cast<int64_t>(point.parent)); else q.bind(5);
  q.exec();
  t.commit();
}

std::vector<SubsetPoint> Ledger::SubsetPoints() const {
  std::vector<SubsetPoint> points;
  if (!db_->tableExists("estimator_points")) return points;
  SQLite::Statement q(*db_, "SELECT trial, level, chain, step, parent FROM estimator_points ORDER BY trial");
  while (q.executeStep()) {
    SubsetPoint p;
    p.index = q.getColumn(0).getInt64();
    p.level = q.getColumn(1).getInt();
    p.chain = q.getColumn(2).getInt();
    p.step = q.getColumn(3).getInt();
    p.parent = q.getColumn(4).isNull() ? -1 : q.getColumn(4).getInt64();
    points.push_back(std::move(p));
  }
  return points;
}

std::map<std::int64_t, SubsetPoint> Ledger::SubsetPlaces() const {
  std::map<std::int64_t, SubsetPoint> places;
  for (SubsetPoint& p : SubsetPoints()) places[p.index] = std::move(p);
  return places;
}

std::string Ledger::PlaceHeader(const std::map<std::int64_t, SubsetPoint>& places) {
  return places.empty() ? "" : ",level,chain,step,parent";
}

std::string Ledger::PlaceCells(const std::map<std::int64_t, SubsetPoint>& places, std::int64_t trial) {
  if (places.empty()) return "";
  const auto at = places.find(trial);
  if (at == places.end()) return ",,,,";
  const SubsetPoint& p = at->second;
  return fmt::format(",{},{},{},{}", p.level, p.chain, p.step, p.parent >= 0 ? std::to_string(p.parent) : std::string());
}

void Ledger::InsertSeries(std::int64_t trial, const std::string& csv) {
  SQLite::Statement q(*db_, "INSERT OR REPLACE INTO series (trial, csv) VALUES (?, ?)");
  q.bind(1, static_cast<int64_t>(trial));
  q.bind(2, csv);
  q.exec();
}

bool Ledger::HasSeries(std::int64_t trial) const {
  SQLite::Statement q(*db_, "SELECT 1 FROM series WHERE trial = ?");
  q.bind(1, static_cast<int64_t>(trial));
  return q.executeStep();
}

std::vector<std::int64_t> Ledger::Worst(const std::string& metric, int count) const {
  if (FindMetric(metric) == nullptr) return {};
  return TrialList("SELECT trial FROM trials WHERE " + metric + " IS NOT NULL ORDER BY " + metric + " DESC, trial LIMIT ?", count);
}

std::vector<std::int64_t> Ledger::NonPassing() const {
  return TrialList("SELECT trial FROM trials WHERE outcome != 'pass' ORDER BY trial");
}

std::map<std::string, std::int64_t> Ledger::OutcomeCounts() const {
  std::map<std::string, std::int64_t> counts;
  SQLite::Statement q(*db_, "SELECT outcome, COUNT(*) FROM trials GROUP BY outcome");
  while (q.executeStep()) counts[q.getColumn(0).getString()] = q.getColumn(1).getInt64();
  return counts;
}

std::vector<std::int64_t> Ledger::SeriesTrials() const { return TrialList("SELECT trial FROM series ORDER BY trial"); }

std::int64_t Ledger::SeriesCount() const { return db_->execAndGet("SELECT COUNT(*) FROM series").getInt64(); }

std::string Ledger::ExportCsv() const {
  const std::map<std::int64_t, SubsetPoint> places = SubsetPlaces();
  std::string out = "trial,outcome,detail,inputs,u,margins";
  for (const MetricDef& m : NumericMetrics()) out += std::string(",") + m.name;
  for (const TextMetricDef& m : TextMetrics()) out += std::string(",") + m.name;
  out += PlaceHeader(places) + "\n";
  auto quote = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"') o.push_back('"');
      o.push_back(c);
    }
    o.push_back('"');
    return o;
  };
  for (const Row& r : Rows()) {
    out += fmt::format("{},{},{},{},{},{}", r.trial, r.outcome, quote(r.detail), quote(r.inputs), quote(r.u), quote(r.margins));
    for (const double x : r.metrics) out += std::isnan(x) ? "," : fmt::format(",{:.17g}", x);  // NaN: stored as NULL
    for (const std::string& text : r.texts) out += "," + text;
    out += PlaceCells(places, r.trial) + "\n";
  }
  return out;
}

std::int64_t Ledger::DeleteFrom(std::int64_t trial) {
  SQLite::Statement rows(*db_, "DELETE FROM trials WHERE trial >= ?");
  rows.bind(1, static_cast<int64_t>(trial));
  const int deleted = rows.exec();
  SQLite::Statement series(*db_, "DELETE FROM series WHERE trial >= ?");
  series.bind(1, static_cast<int64_t>(trial));
  series.exec();
  return deleted;
}

std::string Ledger::Series(std::int64_t trial) const {
  SQLite::Statement q(*db_, "SELECT csv FROM series WHERE trial = ?");
  q.bind(1, static_cast<int64_t>(trial));
  return q.executeStep() ? q.getColumn(0).getString() : "";
}

void Ledger::StoreTrialRate(std::int64_t trial, const std::string& channel, double k_hat, double se, double quality,
                            const std::string& source) {
  db_->exec("CREATE TABLE IF NOT EXISTS trial_rates (trial INTEGER, channel TEXT, k_hat REAL, k_se REAL, "
            "rms_log_residual REAL, source TEXT, PRIMARY KEY (trial, channel))");
  SQLite::Statement q(*db_, "INSERT OR REPLACE INTO trial_rates VALUES (?, ?, ?, ?, ?, ?)");
  q.bind(1, static_cast<int64_t>(trial));
  q.bind(2, channel);
  q.bind(3, k_hat);
  if (std::isfinite(se)) q.bind(4, se); else q.bind(4);
  if (std::isfinite(quality)) q.bind(5, quality); else q.bind(5);
  q.bind(6, source);
  q.exec();
}

void Ledger::InOneTransaction(const std::function<void()>& writes) {
  SQLite::Transaction t(*db_);
  writes();
  t.commit();
}

void Ledger::StoreFit(const std::string& channel, int n, double alpha, double alpha_lower, double alpha_upper, double beta,
                      double beta_lower, double beta_upper) {
  db_->exec("CREATE TABLE IF NOT EXISTS fits (channel TEXT PRIMARY KEY, trials INTEGER, alpha REAL, alpha_lower REAL, "
            "alpha_upper REAL, beta REAL, beta_lower REAL, beta_upper REAL)");
  SQLite::Statement q(*db_, "INSERT OR REPLACE INTO fits VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  q.bind(1, channel);
  q.bind(2, n);
  q.bind(3, alpha);
  q.bind(4, alpha_lower);
  q.bind(5, alpha_upper);
  q.bind(6, beta);
  q.bind(7, beta_lower);
  q.bind(8, beta_upper);
  q.exec();
}

std::vector<Ledger::Row> Ledger::SelectRows(const std::string& where, std::int64_t trial) const {
  SQLite::Statement q(*db_, "SELECT trial, outcome, detail, inputs, u" + MetricColumnList() +
                                (has_margins_ ? ", margins" : "") + " FROM trials WHERE " + where + " ORDER BY trial");
  if (trial >= 0) q.bind(1, static_cast<int64_t>(trial));
  std::vector<Row> rows;
  const int n = static_cast<int>(NumericMetrics().size());
  while (q.executeStep()) {
    Row r{q.getColumn(0).getInt64(), q.getColumn(1).getString(), q.getColumn(2).getString(), q.getColumn(3).getString(),
          q.getColumn(4).getString(), {}, {}, {}};
    for (int i = 0; i < n; ++i) {
      const SQLite::Column c = q.getColumn(5 + i);
      r.metrics.push_back(c.isNull() ? std::numeric_limits<double>::quiet_NaN() : c.getDouble());
    }
    const int texts = static_cast<int>(TextMetrics().size());
    for (int i = 0; i < texts; ++i) r.texts.push_back(q.getColumn(5 + n + i).getString());
    if (has_margins_) r.margins = q.getColumn(5 + n + texts).getString();
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<Ledger::Row> Ledger::Rows() const { return SelectRows("1"); }

std::optional<Ledger::Row> Ledger::StoredRow(std::int64_t trial) const {
  std::vector<Row> rows = SelectRows("trial = ?", trial);
  if (rows.empty()) return std::nullopt;
  return std::move(rows.front());
}

std::int64_t Ledger::MergeFrom(const std::string& dir) {
  const std::string other = (std::filesystem::path(dir) / kFileName).string();
  std::string hash;
  {
    const Ledger source(dir);
    hash = source.Manifest("campaign_hash");
  }
  if (hash != Manifest("campaign_hash")) {
    throw InputError(other + ": a shard of another campaign (hash " + hash + ", expected " + Manifest("campaign_hash") + ")");
  }
  SQLite::Statement attach(*db_, "ATTACH DATABASE ? AS shard");
  attach.bind(1, other);
  attach.exec();
  const int disagreeing = db_->execAndGet(
      "SELECT COUNT(*) FROM trials t JOIN shard.trials s ON t.trial = s.trial "
      "WHERE t.outcome != s.outcome OR t.inputs != s.inputs OR t.u != s.u OR t.detail != s.detail").getInt();
  std::int64_t added = 0;
  if (disagreeing == 0) {
    SQLite::Transaction t(*db_);
    added = db_->exec("INSERT OR IGNORE INTO trials SELECT * FROM shard.trials");
    db_->exec("INSERT OR IGNORE INTO series SELECT * FROM shard.series");
    t.commit();
  }
  db_->exec("DETACH DATABASE shard");
  if (disagreeing != 0) {
    throw InputError(other + ": " + std::to_string(disagreeing) + " trials disagree with rows already merged");
  }
  return added;
}

Campaign StoredCampaign(const Ledger& ledger) {
  const Campaign campaign = ParseCampaign(ledger.Manifest("campaign_text"), ledger.Manifest("campaign_source"));
  if (campaign.hash != ledger.Manifest("campaign_hash")) {
    throw InputError(ledger.path() + ": the campaign's scenario (" + campaign.scenario_source +
                     ") or its robot files have changed since it ran; its statistics and replays would differ");
  }
  return campaign;
}

}  // namespace dasr
