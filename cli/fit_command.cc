#include "cli/fit_command.h"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/campaign_rates.h"
#include "analysis/campaign_statistics.h"
#include "cli/json_interval.h"

namespace dasr {
namespace {

constexpr double kFollowsInput = 0.8;  // |Spearman| of a rate with an input that should not set it

// A campaign's identified rates, stored in its ledger (tables trial_rates and fits): what both forms print.
struct Fits {
  std::string campaign;
  std::size_t trials = 0;       // rows the rates were identified from
  double control_period_s = 0;  // of the ZOH the gains are realised by
  std::vector<analysis::ChannelRates> channels;
  bool stored = false;          // false in a folder this process cannot write: printed only
};

Fits IdentifyAndStore(const std::string& dir, double confidence) {
  const bool store = Ledger::Writable(dir);
  Ledger ledger(dir, store ? Ledger::Access::kUpdate : Ledger::Access::kRead);
  const Campaign campaign = StoredCampaign(ledger);
  const std::vector<Ledger::Row> rows = ledger.Rows();
  Fits fits{campaign.name, rows.size(), campaign.base.control_period,
            analysis::IdentifyCampaignRates(ledger, rows, campaign, confidence), store};
  if (!store) return fits;
  for (const analysis::ChannelRates& c : fits.channels) {
    ledger.InOneTransaction([&] {
      for (const analysis::TrialRate& r : c.trials) ledger.StoreTrialRate(r.trial, c.channel, r.k_hat, r.se, r.quality, r.source);
    });
    const analysis::LineFit& fit = c.fit;
    if (c.kind == analysis::ChannelRates::Kind::kLine) {
      ledger.StoreFit(c.channel, fit.n, fit.alpha, fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper);
    }
  }
  return fits;
}

const char* KindName(analysis::ChannelRates::Kind kind) {
  switch (kind) {
    case analysis::ChannelRates::Kind::kNoWindows: return "no_windows";
    case analysis::ChannelRates::Kind::kOneGain: return "one_gain";
    case analysis::ChannelRates::Kind::kLine: return "line";
  }
  return "?";
}

}  // namespace

std::string FitCampaignText(const std::string& dir, double confidence) {
  const Fits fits = IdentifyAndStore(dir, confidence);
  std::string out = fmt::format("campaign {}: rates identified from {} trials; gains as realised by a ZOH of {:g} s; "
                                "confidence {:.0f}%\n\n", fits.campaign, fits.trials, fits.control_period_s, 100 * confidence);
  out += fmt::format("{:<24} {:>6} {:>28} {:>28} {:>10}\n", "channel", "trials", "alpha [interval]", "beta [interval] 1/s",
                     "series fits");
  std::string channel_notes;
  for (const analysis::ChannelRates& c : fits.channels) {
    channel_notes += fmt::format("  {}: decay window in {} of {} trials", c.channel, c.windows, fits.trials);
    std::string why;
    for (const auto& [reason, count] : c.no_window) why += fmt::format("{}{} {}", why.empty() ? "" : ", ", count, reason);
    channel_notes += why.empty() ? "\n" : fmt::format("; none in {}\n", why);
    for (const auto& [input, rho] : c.unrelated) {
      if (std::abs(rho) > kFollowsInput) {
        channel_notes += fmt::format("  warning: {}: the rate follows {} (Spearman {:+.3f}), which should not set it: "
                                     "the window measures the input, not the decay\n", c.channel, input, rho);
      }
    }
    const analysis::LineFit& fit = c.fit;
    switch (c.kind) {
      case analysis::ChannelRates::Kind::kNoWindows:
        out += fmt::format("{:<24} {:>6} {:>28}\n", c.channel, c.k.size(), "no decay windows");
        break;
      case analysis::ChannelRates::Kind::kOneGain:  // alpha = mean k_hat / k, beta undefined
        out += fmt::format("{:<24} {:>6}   {:.4f} [{:.4f}, {:.4f}]   (one gain, k = {:g}: alpha = mean k_hat / k) {:>4}\n",
                           c.channel, c.k.size(), c.ratio, c.ratio_lower, c.ratio_upper, c.k[0], c.from_series);
        break;
      case analysis::ChannelRates::Kind::kLine:
        out += fmt::format("{:<24} {:>6}   {:.4f} [{:.4f}, {:.4f}]   {:+.4f} [{:+.4f}, {:+.4f}] {:>10}\n", c.channel, fit.n,
                           fit.alpha, fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper, c.from_series);
        break;
    }
  }
  if (!fits.stored) out += fmt::format("\n(not stored: {} is read-only)\n", dir);
  out += "\ndecay windows (each row's rate_*_window_start_s, _end_s; why a trial has none: rate_*_window)\n" + channel_notes;
  return out;
}

std::string FitCampaignJson(const std::string& dir, double confidence) {
  using Json = nlohmann::ordered_json;
  const Fits fits = IdentifyAndStore(dir, confidence);
  Json j;
  j["campaign"] = fits.campaign;
  j["trials"] = fits.trials;
  j["control_period_s"] = fits.control_period_s;
  j["confidence"] = confidence;
  j["stored"] = fits.stored;
  j["channels"] = Json::array();
  for (const analysis::ChannelRates& c : fits.channels) {
    Json channel = {{"channel", c.channel}, {"kind", KindName(c.kind)}, {"trials", c.k.size()}, {"series_fits", c.from_series},
                    {"windows", c.windows}, {"no_window", c.no_window}};
    Json alpha = nullptr, beta = nullptr;
    if (c.kind == analysis::ChannelRates::Kind::kOneGain) {
      alpha = IntervalJson(c.ratio, c.ratio_lower, c.ratio_upper);
      channel["gain_per_s"] = c.k[0];
    } else if (c.kind == analysis::ChannelRates::Kind::kLine) {
      alpha = IntervalJson(c.fit.alpha, c.fit.alpha_lower, c.fit.alpha_upper);
      beta = IntervalJson(c.fit.beta, c.fit.beta_lower, c.fit.beta_upper);
      channel["residual_sd_per_s"] = c.fit.residual_sd;
    }
    channel["alpha"] = alpha;
    channel["beta_per_s"] = beta;
    channel["unrelated_inputs"] = Json::array();
    for (const auto& [input, rho] : c.unrelated) {
      channel["unrelated_inputs"].push_back({{"input", input}, {"rho", rho}, {"follows", std::abs(rho) > kFollowsInput}});
    }
    j["channels"].push_back(std::move(channel));
  }
  return j.dump(2) + "\n";
}

}  // namespace dasr
