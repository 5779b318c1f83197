#include "analysis/campaign_rates.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/rate_fit.h"
#include "campaign/metrics.h"
#include "scenario/series_csv.h"

namespace dasr::analysis {
namespace {

// The Ceres fit of a retained series over the trial's decay window [start, end] (its row's).
RateFit SeriesRate(const SeriesTable& series, int column, double start, double end, bool with_floor) {
  std::vector<double> t, e;
  for (const std::vector<double>& row : series.rows) {
    if (row[0] >= start && row[0] <= end) t.push_back(row[0]), e.push_back(row[column]);
  }
  RateFitOptions options;
  options.with_floor = with_floor;
  return FitDecayRate(t, e, options);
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

// The dispersed inputs that should not set a rate: a disturbance's start and duration.
bool SetsNoRate(const std::string& input) {
  auto ends_with = [&](const char* suffix) {
    const std::string s = suffix;
    return input.size() >= s.size() && input.compare(input.size() - s.size(), s.size(), s) == 0;
  };
  return input.rfind("disturbances[", 0) == 0 && (ends_with("].start_s") || ends_with("].duration_s"));
}

// The Spearman correlations of a channel's identified rates with the inputs that should not set them.
void CheckUnrelatedInputs(const std::vector<nlohmann::json>& inputs, ChannelRates* channel) {
  if (inputs.size() < 3) return;
  for (const auto& [name, value] : inputs.front().items()) {
    if (!SetsNoRate(name) || !value.is_number()) continue;
    std::vector<double> x;
    for (const nlohmann::json& in : inputs) x.push_back(in.contains(name) && in[name].is_number() ? in[name].get<double>() : std::nan(""));
    std::vector<double> k;
    for (const TrialRate& r : channel->trials) k.push_back(r.k_hat);
    const double rho = Spearman(x, k);
    if (std::isfinite(rho)) channel->unrelated.push_back({name, rho});
  }
}

}  // namespace

const std::vector<ErrorChannel>& ErrorChannels() {
  static const std::vector<ErrorChannel> channels = {
      {"end-effector position", "ee_position_error_m", "|e_p| [m]", "rate_ee_position_per_s", "rate_ee_position_window",
       "planner.k_e_per_s", 0, true},
      {"end-effector attitude", "ee_attitude_error_deg", "angle [deg]", "rate_ee_attitude_per_s", "rate_ee_attitude_window",
       "planner.k_e_per_s", 3, true},
      {"base position", "base_position_error_m", "|e_0p| [m]", "rate_base_position_per_s", "rate_base_position_window",
       "planner.k_0_per_s", 0, false},
      {"base attitude", "base_attitude_error_deg", "angle [deg]", "rate_base_attitude_per_s", "rate_base_attitude_window",
       "planner.k_0_per_s", 3, false},
  };
  return channels;
}

std::vector<ChannelRates> IdentifyCampaignRates(const Ledger& ledger, const std::vector<Ledger::Row>& rows,
                                                const Campaign& campaign, double confidence) {
  const double h = campaign.base.control_period;
  const std::vector<ErrorChannel>& channels = ErrorChannels();
  std::vector<ChannelRates> out(channels.size());
  std::vector<std::vector<nlohmann::json>> rated_inputs(channels.size());  // the inputs of each channel's rated trials
  for (std::size_t c = 0; c < channels.size(); ++c) out[c].channel = channels[c].name;
  const std::vector<std::int64_t> kept = ledger.SeriesTrials();  // one query, not one per row
  for (const Ledger::Row& r : rows) {  // each trial's inputs and series read once for every channel
    const nlohmann::json inputs = nlohmann::json::parse(r.inputs);
    const bool noisy = Noisy(campaign, inputs);
    const std::optional<SeriesTable> series = std::binary_search(kept.begin(), kept.end(), r.trial)
                                                  ? std::optional<SeriesTable>(ParseSeriesCsv(ledger.Series(r.trial)))
                                                  : std::nullopt;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const ErrorChannel& ch = channels[c];
      ChannelRates& channel = out[c];
      const std::string window = ch.window;
      const double start = r.metrics[MetricIndex(window + "_start_s")], end = r.metrics[MetricIndex(window + "_end_s")];
      if (!std::isfinite(start)) {  // no decay window: why, as the trial recorded it
        ++channel.no_window[r.texts[TextMetricIndex(window)]];
        continue;
      }
      ++channel.windows;
      TrialRate rate{r.trial, r.metrics[MetricIndex(ch.rate_metric)], std::nan(""), std::nan(""), "running estimate"};
      if (series) {
        const RateFit fitted = SeriesRate(*series, series->Column(ch.series_column), start, end, noisy);
        if (fitted.converged && fitted.samples >= 10) {
          rate = {r.trial, fitted.k, fitted.k_se, fitted.rms_log_residual, "ceres"};
          ++channel.from_series;
        }
      }
      if (!std::isfinite(rate.k_hat)) continue;
      channel.trials.push_back(rate);
      rated_inputs[c].push_back(inputs);
      if (rate.k_hat * h >= 1.0) continue;  // faster than a ZOH of period h can realise
      const Vector6d& nominal = ch.end_effector ? campaign.base.planner.k_e : campaign.base.planner.k_0;
      const double gain = inputs.contains(ch.gain_key) ? inputs[ch.gain_key][ch.gain_axis].get<double>() : nominal[ch.gain_axis];
      channel.k.push_back(gain);
      channel.k_hat.push_back(GainForRate(rate.k_hat, h));
    }
  }
  for (std::size_t c = 0; c < channels.size(); ++c) CheckUnrelatedInputs(rated_inputs[c], &out[c]);
  for (ChannelRates& channel : out) {
    channel.fit = FitLine(channel.k, channel.k_hat, confidence);
    if (channel.fit.valid) {
      channel.kind = ChannelRates::Kind::kLine;
    } else if (channel.k.size() >= 3) {
      channel.kind = ChannelRates::Kind::kOneGain;
      const MeanInterval mean = StudentT(channel.k_hat, confidence);
      const double k = channel.k[0];
      channel.ratio = mean.mean / k, channel.ratio_lower = mean.lower / k, channel.ratio_upper = mean.upper / k;
    }
  }
  return out;
}

}  // namespace dasr::analysis
