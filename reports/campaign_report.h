#pragma once

#include <string>
#include <vector>

namespace dasr {

struct ReportOptions {
  double confidence = 0.9;       ///< of every interval, band and verdict
  std::string out_dir;           ///< default: DIR/report
  std::string program = "dasr";  ///< how the report's replay commands call dasr
  int worst_trials = 10;         ///< rows of the worst-trials table when fewer trials fail
  /// Every trial that did not pass is in the worst-trials table, up to this many (the page then says
  /// how many it shows and gives the `dasr export` command that lists them all).
  int failures_listed = 100;
};

/// What `dasr report` wrote.
struct ReportSummary {
  std::string html;                  ///< OUT/report.html: self-contained, figures inline
  std::string markdown;              ///< OUT/report.md: the same tables, figures linked
  std::vector<std::string> figures;  ///< OUT/figures/*.svg
};

/// Turns the campaign database in `dir` into a report for people deciding whether the planner is
/// safe to fly: the manifest, requirement verdicts with their confidence, every metric's
/// distribution (histogram, empirical CDF with a DKW band), time-series envelopes of the errors from
/// the retained traces with the worst trials overlaid, identified rate against chosen gain (or, with
/// one gain, the identified rates' histogram against it), the inputs that drive failures, the failures
/// by outcome with the violating trials' traces against each violated requirement, and every trial
/// that did not pass (then the worst) with the command that replays each. Figures are
/// drawn by gnuplot. The output folder is built beside OUT and moved into place whole, so a reader
/// never sees half a report. Reads the database only. Throws InputError for a missing database or
/// an unwritable OUT, std::runtime_error if gnuplot fails.
ReportSummary WriteCampaignReport(const std::string& dir, const ReportOptions& options);

}  // namespace dasr
