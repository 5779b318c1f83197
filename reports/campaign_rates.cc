#include "reports/campaign_rates.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/rate_fit.h"
#include "campaign/metrics.h"
#include "scenario/series_csv.h"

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
  std::vector<double> t, e;
  for (const std::vector<double>& row : ParseSeriesCsv(csv).rows) {
    if (row[0] >= window_start && row[0] < window_start + 0.5) t.push_back(row[0]), e.push_back(row[column]);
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

std::vector<ChannelRates> IdentifyCampaignRates(const Ledger& ledger, const Campaign& campaign, double confidence) {
  const double h = campaign.base.control_period;
  const std::vector<Ledger::Row> rows = ledger.Rows();
  const int singular_end = MetricIndex("singular_end_s");
  std::vector<ChannelRates> out;
  for (const Channel& c : kChannels) {
    ChannelRates channel;
    channel.channel = c.name;
    const int column = MetricIndex(c.metric);
    const Vector6d& nominal = c.end_effector ? campaign.base.planner.k_e : campaign.base.planner.k_0;
    for (const Ledger::Row& r : rows) {
      const nlohmann::json inputs = nlohmann::json::parse(r.inputs);
      TrialRate rate{r.trial, r.metrics[column], std::nan(""), std::nan(""), "running estimate"};
      const double pulse_end = LastPulseEnd(campaign, inputs);
      const double start = c.end_effector ? (std::isfinite(r.metrics[singular_end]) ? r.metrics[singular_end] : 0.0) + 0.1
                                          : pulse_end + 0.1;
      if ((c.end_effector || pulse_end >= 0) && ledger.HasSeries(r.trial)) {
        const analysis::RateFit fitted = SeriesRate(ledger.Series(r.trial), c.csv_column, start, Noisy(campaign, inputs));
        if (fitted.converged && fitted.samples >= 10) {
          rate = {r.trial, fitted.k, fitted.k_se, fitted.rms_log_residual, "ceres"};
          ++channel.from_series;
        }
      }
      if (!std::isfinite(rate.k_hat)) continue;
      channel.trials.push_back(rate);
      if (rate.k_hat * h >= 1.0) continue;  // faster than a ZOH of period h can realise
      double gain = nominal[c.gain_axis];
      if (inputs.contains(c.gain_key)) gain = inputs[c.gain_key][c.gain_axis].get<double>();
      channel.k.push_back(gain);
      channel.k_hat.push_back(analysis::GainForRate(rate.k_hat, h));
      channel.k_trials.push_back(r.trial);
    }
    channel.fit = analysis::FitLine(channel.k, channel.k_hat, confidence);
    if (!channel.fit.valid && channel.k.size() >= 3) channel.k_hat_mean = analysis::StudentT(channel.k_hat, confidence);
    out.push_back(std::move(channel));
  }
  return out;
}

}  // namespace dasr
