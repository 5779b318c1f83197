#pragma once

// The campaign report's content, gathered once and written as HTML and as Markdown
// (reports/report_pages.cc). Internal to reports/.

#include <map>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "analysis/campaign_rates.h"
#include "analysis/campaign_statistics.h"
#include "reports/campaign_report.h"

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
  std::vector<WorstTrial> worst;
  std::vector<ReportFigure> figures;
};

/// The HTML page; `svg` maps a figure's file name to its SVG text (embedded as data: URIs).
std::string ReportHtml(const ReportContent& content, const std::map<std::string, std::string>& svg);
std::string ReportMarkdown(const ReportContent& content);

}  // namespace dasr
