#include "cli/fit_command.h"

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/linear_fit.h"
#include "analysis/rate_fit.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"

namespace dasr {
namespace {

struct Channel {
  const char* name;
  const char* metric;    // the running estimate's column
  const char* gain_key;  // the dispersed parameter that holds the chosen gain
  int gain_axis;         // which axis of the 6-vector
  int csv_column;        // 0-based column of the retained series CSV (position / attitude norms)
  bool end_effector;
};

const Channel kChannels[] = {
    {"end-effector position", "rate_ee_position_per_s", "planner.k_e_per_s", 0, 4, true},
    {"end-effector attitude", "rate_ee_attitude_per_s", "planner.k_e_per_s", 3, 8, true},
    {"base position", "rate_base_position_per_s", "planner.k_0_per_s", 0, 18, false},
    {"base attitude", "rate_base_attitude_per_s", "planner.k_0_per_s", 3, 22, false},
};

// The Ceres fit over the same window as the running estimate, from a retained series.
double SeriesRate(const std::string& csv, int column, double window_start) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> t, e;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    if (v[0] >= window_start && v[0] < window_start + 0.5) t.push_back(v[0]), e.push_back(v[column]);
  }
  const analysis::RateFit fit = analysis::FitDecayRate(t, e);
  return fit.converged && fit.samples >= 10 ? fit.k : std::nan("");
}

}  // namespace

std::string FitCampaignText(const std::string& dir, double confidence) {
  Ledger ledger(dir);
  const Campaign campaign = ParseCampaign(ledger.Manifest("campaign_text"), ledger.Manifest("campaign_source"));
  const double h = campaign.base.control_period;
  const std::vector<Ledger::Row> rows = ledger.Rows();
  std::string out = fmt::format("campaign {}: rates identified from {} trials; gains as realised by a ZOH of {:g} s; "
                                "confidence {:.0f}%\n\n", campaign.name, rows.size(), h, 100 * confidence);
  out += fmt::format("{:<24} {:>6} {:>28} {:>28} {:>10}\n", "channel", "trials", "alpha [interval]", "beta [interval] 1/s",
                     "series fits");
  const int singular_end = static_cast<int>(FindMetric("singular_end_s") - NumericMetrics().data());
  for (const Channel& c : kChannels) {
    const int column = static_cast<int>(FindMetric(c.metric) - NumericMetrics().data());
    const Vector6d& nominal = c.end_effector ? campaign.base.planner.k_e : campaign.base.planner.k_0;
    std::vector<double> k, k_hat;
    int from_series = 0;
    for (const Ledger::Row& r : rows) {
      double rate = r.metrics[column];
      if (c.end_effector && ledger.HasSeries(r.trial)) {
        const double start = (std::isfinite(r.metrics[singular_end]) ? r.metrics[singular_end] : 0.0) + 0.1;
        const double fitted = SeriesRate(ledger.Series(r.trial), c.csv_column, start);
        if (std::isfinite(fitted)) rate = fitted, ++from_series;
      }
      if (!std::isfinite(rate) || rate * h >= 1.0) continue;
      const nlohmann::json inputs = nlohmann::json::parse(r.inputs);
      double gain = nominal[c.gain_axis];
      if (inputs.contains(c.gain_key)) gain = inputs[c.gain_key][c.gain_axis].get<double>();
      k.push_back(gain);
      k_hat.push_back(analysis::GainForRate(rate, h));
    }
    const analysis::LineFit fit = analysis::FitLine(k, k_hat, confidence);
    if (!fit.valid) {
      out += fmt::format("{:<24} {:>6} {:>28}\n", c.name, k.size(), k.size() < 3 ? "no decay windows" : "gains not dispersed");
      continue;
    }
    out += fmt::format("{:<24} {:>6}   {:.4f} [{:.4f}, {:.4f}]   {:+.4f} [{:+.4f}, {:+.4f}] {:>10}\n", c.name, fit.n, fit.alpha,
                       fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper, from_series);
    ledger.StoreFit(c.name, fit.n, fit.alpha, fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper);
  }
  return out;
}

}  // namespace dasr
