#include "cli/fit_command.h"

#include <cmath>
#include <fmt/format.h>

#include "analysis/campaign_rates.h"
#include "analysis/campaign_statistics.h"

namespace dasr {

std::string FitCampaignText(const std::string& dir, double confidence) {
  // The rates and fits are stored beside the rows when the folder may be written; printed either way.
  const bool store = Ledger::Writable(dir);
  Ledger ledger(dir, store ? Ledger::Access::kUpdate : Ledger::Access::kRead);
  const Campaign campaign = StoredCampaign(ledger);
  const std::vector<Ledger::Row> rows = ledger.Rows();
  const std::vector<analysis::ChannelRates> channels = analysis::IdentifyCampaignRates(ledger, rows, campaign, confidence);
  std::string out = fmt::format("campaign {}: rates identified from {} trials; gains as realised by a ZOH of {:g} s; "
                                "confidence {:.0f}%\n\n", campaign.name, rows.size(), campaign.base.control_period,
                                100 * confidence);
  out += fmt::format("{:<24} {:>6} {:>28} {:>28} {:>10}\n", "channel", "trials", "alpha [interval]", "beta [interval] 1/s",
                     "series fits");
  std::string channel_notes;
  for (const analysis::ChannelRates& c : channels) {
    if (store) ledger.InOneTransaction([&] {
      for (const analysis::TrialRate& r : c.trials) ledger.StoreTrialRate(r.trial, c.channel, r.k_hat, r.se, r.quality, r.source);
    });
    channel_notes += fmt::format("  {}: decay window in {} of {} trials", c.channel, c.windows, rows.size());
    std::string why;
    for (const auto& [reason, count] : c.no_window) why += fmt::format("{}{} {}", why.empty() ? "" : ", ", count, reason);
    channel_notes += why.empty() ? "\n" : fmt::format("; none in {}\n", why);
    for (const auto& [input, rho] : c.unrelated) {
      if (std::abs(rho) > 0.8) {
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
        if (store) ledger.StoreFit(c.channel, fit.n, fit.alpha, fit.alpha_lower, fit.alpha_upper, fit.beta, fit.beta_lower, fit.beta_upper);
        break;
    }
  }
  if (!store) out += fmt::format("\n(not stored: {} is read-only)\n", dir);
  out += "\ndecay windows (each row's rate_*_window_start_s, _end_s; why a trial has none: rate_*_window)\n" + channel_notes;
  return out;
}

}  // namespace dasr
