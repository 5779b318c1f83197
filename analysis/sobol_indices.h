#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/ledger.h"

namespace dasr::analysis {

/// First-order and total Sobol' indices of one input on one output, with bootstrap percentile
/// intervals.
struct SobolIndex {
  std::string input;
  double first = 0.0, first_lower = 0.0, first_upper = 0.0;  ///< S_i (Saltelli et al. 2010, eq. (b) of Table 2)
  double total = 0.0, total_lower = 0.0, total_upper = 0.0;  ///< S_Ti (Jansen 1999)
};

/// The indices of every input on one output.
struct SobolIndices {
  std::string output;  ///< a requirement's text (its margin), or a name given by the caller
  std::int64_t rows = 0;  ///< N, the rows of each matrix (the output was evaluated N (m + 2) times)
  double variance = 0.0;  ///< of the output over A and B
  std::vector<SobolIndex> inputs;
  std::string undefined;  ///< why there are no indices (a non-finite value, zero variance), or ""
};

/// Sobol' indices from a pick-freeze sample: f_a, f_b (N values each) and f_ab[j] (N values: A with
/// input j's columns from B). First order by Saltelli et al. (2010): S_j = mean((f_b - m) (f_ab[j] - f_a)) / V,
/// centred by m, the mean of f_a and f_b (the same expectation; without it the estimator's variance
/// grows with the output's mean squared);
/// total by Jansen (1999): S_Tj = mean((f_a - f_ab[j])^2) / (2 V); V the variance of f_a and f_b
/// together. Intervals: `bootstrap` resamples of the N rows (drawn by CounterRng(seed,
/// "sobol.bootstrap", b)), percentiles at `confidence`. Indices are undefined (`undefined` says why)
/// for a non-finite value or V = 0.
SobolIndices EstimateSobolIndices(const std::vector<double>& f_a, const std::vector<double>& f_b,
                                  const std::vector<std::vector<double>>& f_ab, const std::vector<std::string>& inputs,
                                  double confidence, int bootstrap = 1000, std::uint64_t seed = 0);

/// The indices of every input of a campaign with `[sampling] design = "saltelli"` on each
/// requirement's margin (Requirement::Margin; a trial that did not finish makes them undefined), from
/// its complete rows. Empty for another design or when a row is missing.
std::vector<SobolIndices> CampaignSobolIndices(const Campaign& campaign, const std::vector<Ledger::Row>& rows, double confidence);

}  // namespace dasr::analysis
