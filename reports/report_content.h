#pragma once

// The campaign report's content, gathered once and written as HTML and as Markdown
// (reports/report_pages.cc). Internal to reports/.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "analysis/campaign_rates.h"
#include "analysis/campaign_statistics.h"
#include "analysis/sobol_indices.h"
#include "reports/campaign_report.h"
#include "campaign/run_falsify.h"
#include "reports/report_data.h"
#include "reports/report_figures.h"
#include "scenario/series_csv.h"

namespace dasr {

struct ReportFigure {
  std::string file;     ///< name inside OUT/figures
  std::string title;    ///< heading
  std::string caption;  ///< what it shows and how to read it
  std::string section;  ///< "metrics", "other_metrics", "envelopes", "rates", "drivers"
};

/// One row of the worst-trials table.
struct WorstTrial {
  std::int64_t trial = 0;
  std::string outcome, detail, inputs;  ///< inputs: name = value, ...
  std::vector<std::pair<std::string, double>> metrics;  ///< the key metric first, then the requirements'
  std::string replay;                                   ///< the shell command that reproduces it
};

/// Trials that did not pass with one outcome, detail and base_hold_end.
struct FailureGroup {
  std::string outcome, detail, base_hold_end;
  std::vector<std::int64_t> trials;  ///< in trial order
};

/// One requirement that some trials violate, and what the report draws of them.
struct RequirementFailures {
  Requirement requirement;
  std::vector<std::int64_t> trials;  ///< the violating trials, in trial order
  double worst = 0.0;                ///< the violating value farthest past the requirement's value
  std::string signal;                ///< the series column its metric summarises, or "" if none does
  std::vector<std::int64_t> drawn;   ///< the violating trials whose retained trace of `signal` is drawn
};

/// A subset campaign's estimate, from its rows (campaign/run_subset.h), and the trials it names.
struct SubsetContent {
  SubsetSummary estimate;
  std::optional<ImportanceSummary> importance;  ///< method = "importance": the estimate after it
  WorstTrial most_probable;        ///< the failed point nearest the origin (trial -1: none failed)
  std::vector<WorstTrial> failures;  ///< the last level's failure samples, the first kFailuresShown
  static constexpr std::size_t kFailuresShown = 20;
};

/// A search's ledger (campaign/run_falsify.h): what its rows found, replayed from them, and the
/// counterexample's signals (the trial run again with its series).
struct SearchContent {
  Falsify falsify;
  FalsifySummary found;
  std::vector<double> robustness;                  ///< each evaluation's, in trial order
  std::vector<std::vector<std::string>> inputs;    ///< parameter, at u = 0 (nominal), at the counterexample
  std::string replay;                              ///< the shell command that replays the counterexample
  std::vector<TracePanel> panels;                  ///< its signals against the requirement's thresholds and windows
};

struct ReportContent {
  ReportOptions options;
  std::string dir;  ///< the campaign folder as given
  Campaign campaign;
  std::map<std::string, std::string> manifest;
  analysis::CampaignStatistics stats;
  std::vector<analysis::ChannelRates> rates;
  std::string key_metric;  ///< what "worst" means: retention.worst_metric, else the first requirement's
  std::vector<std::string> findings;  ///< plain sentences, most important first
  std::vector<analysis::InputLink> drivers;     ///< the rank correlations shown, strongest first
  std::string drivers_target;         ///< "failure", or the metric they are correlated with
  std::vector<WorstTrial> worst;  ///< every trial that did not pass (up to options.failures_listed), then the worst passing
  std::int64_t failures = 0;      ///< trials that did not pass
  std::int64_t failures_listed = 0;  ///< how many of them `worst` lists
  std::string export_command;        ///< the shell command that writes every trial, with its outcome, as CSV
  std::vector<FailureGroup> failure_groups;    ///< most trials first
  std::vector<RequirementFailures> violated;   ///< the requirements violated at least once, most violations first
  std::vector<ReportFigure> figures;
  std::optional<SubsetContent> subset;  ///< a subset campaign's ([estimator] method = "subset")
  std::optional<SearchContent> search;  ///< a search's ledger (dasr falsify)
  std::vector<analysis::SobolIndices> sobol;  ///< a design = "saltelli" campaign's, on each requirement's margin
};

/// The report's figures as they are added: their entries in the content, one gnuplot script for all.
struct FigureScript {
  std::string folder;  ///< OUT.partial/figures
  std::string script;
  /// Where figure `name` is drawn; absolute, so that gnuplot cannot read an output name as "|command".
  std::string Svg(const std::string& name) const;
  /// Appends `figure` to the content's list and its gnuplot text to the script.
  void Add(ReportContent* c, ReportFigure figure, const std::string& figure_script);
};

/// Traces of one series column for the given trials (each in `series`), non-finite samples left out.
std::vector<Trace> Traces(const std::map<std::int64_t, SeriesTable>& series, const std::vector<std::int64_t>& trials,
                          const std::string& column);

/// The HTML page; `svg` maps a figure's file name to its SVG text (embedded as data: URIs).
std::string ReportHtml(const ReportContent& content, const std::map<std::string, std::string>& svg);
std::string ReportMarkdown(const ReportContent& content);

}  // namespace dasr
