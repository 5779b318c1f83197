#include "cli/fit_command.h"

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/linear_fit.h"
#include "analysis/rate_fit.h"
#include "analysis/statistics.h"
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
analysis::RateFit SeriesRate(const std::string& csv, int column, double window_start, bool with_floor) {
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
  analysis::RateFitOptions options;
  options.with_floor = with_floor;
  return analysis::FitDecayRate(t, e, options);
}

// Measurement noise sets a floor under the error: the plant's noise, as dispersed in this trial.
bool Noisy(const Campaign& campaign, const nlohmann::json& inputs) {
  const PlantOptions& p = campaign.base.plant;
  if (p.base_position_noise > 0 || p.base_attitude_noise > 0 || p.ee_position_noise > 0 || p.ee_attitude_noise > 0) return true;
  for (const auto& [name, value] : inputs.items()) {
    if (name.rfind("plant.", 0) == 0 && name.find("noise") != std::string::npos && value.is_number() && value.get<double>() > 0) {
      return true;
    }
  }
  return false;
}

// When the trial's last disturbance ended: the base scenario's pulses with the trial's dispersed
// start and duration; -1 without disturbances.
double LastPulseEnd(const Campaign& campaign, const nlohmann::json& inputs) {
  double end = -1.0;
  const auto& pulses = campaign.base.plant.disturbances;
  for (std::size_t k = 0; k < pulses.size(); ++k) {
    const std::string key = "disturbances[" + std::to_string(k) + "].";
    const double start = inputs.contains(key + "start_s") ? inputs[key + "start_s"].get<double>() : pulses[k].start;
    const double duration = inputs.contains(key + "duration_s") ? inputs[key + "duration_s"].get<double>() : pulses[k].duration;
    end = std::max(end, start + duration);
  }
  return end;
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
  const int singular_end = MetricIndex("singular_end_s");
  for (const Channel& c : kChannels) {
    const int column = MetricIndex(c.metric);
    const Vector6d& nominal = c.end_effector ? campaign.base.planner.k_e : campaign.base.planner.k_0;
    std::vector<double> k, k_hat;
    int from_series = 0;
    for (const Ledger::Row& r : rows) {
      const nlohmann::json inputs = nlohmann::json::parse(r.inputs);
      double rate = r.metrics[column], se = std::nan(""), quality = std::nan("");
      std::string source = "running estimate";
      const double pulse_end = LastPulseEnd(campaign, inputs);
      const double start = c.end_effector ? (std::isfinite(r.metrics[singular_end]) ? r.metrics[singular_end] : 0.0) + 0.1
                                          : pulse_end + 0.1;
      if ((c.end_effector || pulse_end >= 0) && ledger.HasSeries(r.trial)) {
        const analysis::RateFit fitted = SeriesRate(ledger.Series(r.trial), c.csv_column, start, Noisy(campaign, inputs));
        if (fitted.converged && fitted.samples >= 10) {
          rate = fitted.k, se = fitted.k_se, quality = fitted.rms_log_residual, source = "ceres";
          ++from_series;
        }
      }
      if (!std::isfinite(rate)) continue;
      ledger.StoreTrialRate(r.trial, c.name, rate, se, quality, source);
      if (rate * h >= 1.0) continue;
      double gain = nominal[c.gain_axis];
      if (inputs.contains(c.gain_key)) gain = inputs[c.gain_key][c.gain_axis].get<double>();
      k.push_back(gain);
      k_hat.push_back(analysis::GainForRate(rate, h));
    }
    const analysis::LineFit fit = analysis::FitLine(k, k_hat, confidence);
    if (!fit.valid) {
      if (k.size() < 3) {
        out += fmt::format("{:<24} {:>6} {:>28}\n", c.name, k.size(), "no decay windows");
      } else {  // one gain: the ratio alpha = mean k_hat / k, beta undefined
        const analysis::MeanInterval mean = analysis::StudentT(k_hat, confidence);
        out += fmt::format("{:<24} {:>6}   {:.4f} [{:.4f}, {:.4f}]   (one gain, k = {:g}: alpha = mean k_hat / k) {:>4}\n",
                           c.name, k.size(), mean.mean / k[0], mean.lower / k[0], mean.upper / k[0], k[0], from_series);
      }
      continue;
    }
    out += fmt::format("{:<24} {:>6}   {:.4f} [{:.4f}, {:.4f}]   {:+.4f} [{:+.4f}, {:+.4f}] {:>10}\n", c.name, fit.n, fit.alpha,
                       fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper, from_series);
    ledger.StoreFit(c.name, fit.n, fit.alpha, fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper);
  }
  return out;
}

}  // namespace dasr
