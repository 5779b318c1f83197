#include "rare/subset_simulation.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "common/counter_rng.h"

namespace dasr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A chain state (or a first-level sample): the point, its margin and the index of its row.
struct State {
  std::int64_t index = 0;
  double g = 0.0;
  Eigen::VectorXd u;
};

// The chain correlation factor gamma of Au & Beck eqs. 29-30 for Nc chains of Ns states each
// (states chain-major, hit[c Ns + s] = I(g <= b)), p the level's fraction of hits.
double CorrelationFactor(const std::vector<char>& hit, int chains, int length, double p) {
  const double r0 = p * (1.0 - p);
  if (r0 <= 0.0) return 0.0;
  const double n = static_cast<double>(chains) * length;
  double gamma = 0.0;
  for (int k = 1; k < length; ++k) {
    double sum = 0.0;
    for (int c = 0; c < chains; ++c) {
      for (int s = 0; s + k < length; ++s) sum += hit[c * length + s] * hit[c * length + s + k];
    }
    const double r_k = sum / (n - static_cast<double>(k) * chains) - p * p;
    gamma += 2.0 * (1.0 - static_cast<double>(k) * chains / n) * r_k / r0;
  }
  return gamma;
}

// The modified Metropolis candidate from `x` (Au & Beck sec. 4), drawn by `rng`: component j moves
// by w_j uniform in [-a, a] and keeps the move with probability min(1, phi(x_j + w_j) / phi(x_j)).
Eigen::VectorXd MetropolisCandidate(const Eigen::VectorXd& x, double a, const CounterRng& rng) {
  const int d = static_cast<int>(x.size());
  Eigen::VectorXd xi = x;
  for (int j = 0; j < d; ++j) {
    const double moved = x[j] + a * (2.0 * rng.Uniform(static_cast<std::uint64_t>(j)) - 1.0);
    const double ratio = std::exp(0.5 * (x[j] * x[j] - moved * moved));
    if (rng.Uniform(static_cast<std::uint64_t>(d + j)) < ratio) xi[j] = moved;
  }
  return xi;
}

// The adaptive conditional sampling candidate from `x` (Papaioannou et al. 2015, Algorithm 5):
// v_j = rho_j x_j + sigma_j w_j, w standard normal drawn by `rng`.
Eigen::VectorXd ConditionalCandidate(const Eigen::VectorXd& x, const Eigen::VectorXd& sigma, const CounterRng& rng) {
  Eigen::VectorXd v(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    v[j] = std::sqrt(1.0 - sigma[j] * sigma[j]) * x[j] + sigma[j] * rng.Normal(static_cast<std::uint64_t>(j));
  }
  return v;
}

// Each component's sample standard deviation over the chains' seeds (1 for a single chain).
Eigen::VectorXd SeedSpread(const std::vector<State>& next, int chains, int length, int dimension) {
  if (chains < 2) return Eigen::VectorXd::Ones(dimension);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(dimension), square = Eigen::VectorXd::Zero(dimension);
  for (int c = 0; c < chains; ++c) mean += next[static_cast<std::size_t>(c * length)].u / chains;
  for (int c = 0; c < chains; ++c) square += (next[static_cast<std::size_t>(c * length)].u - mean).cwiseAbs2() / (chains - 1);
  return square.cwiseSqrt();
}

constexpr double kTargetAcceptance = 0.44;  // Papaioannou et al. 2015, after Gelman, Roberts & Gilks

}  // namespace

void CheckSubsetOptions(const SubsetOptions& o, int dimension) {
  const auto whole = [](double x) { return std::abs(x - std::round(x)) < 1e-9 * std::max(1.0, x); };
  if (dimension < 1) throw std::invalid_argument(fmt::format("subset simulation needs at least one input (got {})", dimension));
  if (!(o.p0 > 0.0 && o.p0 < 1.0) || !whole(1.0 / o.p0)) {
    throw std::invalid_argument(fmt::format("p0 = {} must lie in (0, 1) with 1 / p0 a whole number", o.p0));
  }
  if (o.samples_per_level < 2 || !whole(o.p0 * o.samples_per_level)) {
    throw std::invalid_argument(fmt::format("samples_per_level = {} must be at least 2 and p0 samples_per_level "
                                            "(p0 = {}) a whole number of chains",
                                            o.samples_per_level, o.p0));
  }
  if (o.max_levels < 1) throw std::invalid_argument(fmt::format("max_levels = {} must be at least 1", o.max_levels));
  if (!(o.proposal_half_width > 0.0)) throw std::invalid_argument("the proposal's half-width must be positive");
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) throw std::invalid_argument("the confidence must lie in (0, 1)");
}

std::int64_t SubsetMaxEvaluations(const SubsetOptions& o) {
  const std::int64_t n = o.samples_per_level, chains = std::llround(o.p0 * n);
  return n + static_cast<std::int64_t>(o.max_levels - 1) * (n - chains);
}

SubsetSummary RunSubsetSimulation(int dimension, const SubsetOptions& o, const SubsetEvaluator& evaluate) {
  CheckSubsetOptions(o, dimension);
  const int n = o.samples_per_level;
  const int chains = static_cast<int>(std::llround(o.p0 * n));
  const int length = n / chains;  // states per chain, the seed included
  SubsetSummary out;
  out.status = "incomplete";
  out.probability = out.cov = out.lower = out.upper = out.monte_carlo_equivalent = std::numeric_limits<double>::quiet_NaN();
  double best_norm = kInf;
  // Evaluates `batch`, keeps the nearest failed point; false if the evaluator stopped short.
  std::vector<double> g;
  const auto run = [&](const std::vector<SubsetPoint>& batch) {
    if (batch.empty()) return true;
    g = evaluate(batch);
    const std::size_t got = std::min(g.size(), batch.size());
    out.evaluations += static_cast<std::int64_t>(got);
    for (std::size_t i = 0; i < got; ++i) {
      if (std::isnan(g[i])) g[i] = -kInf;
      const double norm = batch[i].u.norm();
      if (g[i] <= 0.0 && norm < best_norm) {
        best_norm = norm;
        out.most_probable_failure = batch[i].index;
        out.most_probable_failure_norm = norm;
      }
    }
    return got == batch.size();
  };

  // Level 0: N independent points.
  std::vector<State> states(static_cast<std::size_t>(n));
  {
    std::vector<SubsetPoint> batch(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      SubsetPoint& p = batch[static_cast<std::size_t>(k)];
      p.index = k;
      p.chain = k;
      if (o.first_level_point) {
        o.first_level_point(k, &p.u);
      } else {
        const CounterRng rng(o.seed, "subset.level0", static_cast<std::uint64_t>(k));
        p.u.resize(dimension);
        for (int j = 0; j < dimension; ++j) p.u[j] = rng.Normal(static_cast<std::uint64_t>(j));
      }
    }
    if (!run(batch)) return out;
    for (int k = 0; k < n; ++k) states[static_cast<std::size_t>(k)] = {k, g[static_cast<std::size_t>(k)], batch[static_cast<std::size_t>(k)].u};
  }

  const double z = boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * o.confidence);
  double product = 1.0, variance = 0.0;
  double acceptance = std::numeric_limits<double>::quiet_NaN();  // of the moves that built the current level
  double lambda = 0.6;  // the conditional sampler's scaling, adapted step by step, carried over levels
  for (int level = 0;; ++level) {
    // The level's p0-quantile: the Nc lowest states (ties by index, then position) seed the next.
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const State &x = states[static_cast<std::size_t>(a)], &y = states[static_cast<std::size_t>(b)];
      return x.g < y.g || (x.g == y.g && x.index < y.index);
    });
    const auto margin_at = [&](int rank) { return states[static_cast<std::size_t>(order[static_cast<std::size_t>(rank)])].g; };
    const std::int64_t failed = std::count_if(states.begin(), states.end(), [](const State& s) { return s.g <= 0.0; });
    const bool last = failed >= chains || level + 1 == o.max_levels;
    SubsetLevel L;
    L.threshold = last ? 0.0 : 0.5 * (margin_at(chains - 1) + margin_at(chains));
    std::vector<char> hit(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) hit[static_cast<std::size_t>(k)] = states[static_cast<std::size_t>(k)].g <= L.threshold;
    L.probability = last ? static_cast<double>(failed) / n : o.p0;
    L.gamma = level == 0 ? 0.0 : CorrelationFactor(hit, chains, length, static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / n);
    L.cov = std::sqrt((1.0 - L.probability) / (n * L.probability) * (1.0 + L.gamma));
    L.evaluations = out.evaluations;
    L.acceptance = acceptance;
    out.levels.push_back(L);
    product *= L.probability;
    variance += L.cov * L.cov;
    if (last) {
      out.status = failed >= chains ? "converged" : "max_levels";
      out.probability = product;
      out.cov = std::sqrt(variance);
      const double s = std::sqrt(std::log1p(variance));
      out.lower = product * std::exp(-z * s);
      out.upper = product * std::exp(z * s);
      out.monte_carlo_equivalent = (1.0 - product) / (product * variance);
      std::vector<const State*> failed_states;
      for (const State& st : states) {
        if (st.g <= 0.0) failed_states.push_back(&st);
      }
      std::sort(failed_states.begin(), failed_states.end(), [](const State* a, const State* b) { return a->index < b->index; });
      for (const State* st : failed_states) {
        if (!out.failures.empty() && out.failures.back() == st->index) continue;  // a state repeated by a rejected move
        out.failures.push_back(st->index);
        out.failure_points.push_back(st->u);
      }
      return out;
    }

    // The next level: chain c starts at the c-th lowest state and makes length - 1 moves.
    std::vector<State> next(static_cast<std::size_t>(n));
    for (int c = 0; c < chains; ++c) next[static_cast<std::size_t>(c * length)] = states[static_cast<std::size_t>(order[static_cast<std::size_t>(c)])];
    const std::int64_t base = n + static_cast<std::int64_t>(level) * (n - chains);
    std::int64_t moves = 0, accepted = 0;
    const Eigen::VectorXd spread = SeedSpread(next, chains, length, dimension);
    int adaptations = 0;
    for (int step = 1; step < length; ++step) {
      const Eigen::VectorXd sigma = (lambda * spread).cwiseMin(1.0);
      std::vector<SubsetPoint> batch;
      for (int c = 0; c < chains; ++c) {
        const State& at = next[static_cast<std::size_t>(c * length + step - 1)];
        SubsetPoint p;
        p.index = base + static_cast<std::int64_t>(step - 1) * chains + c;
        p.level = level + 1;
        p.chain = c;
        p.step = step;
        p.parent = at.index;
        const CounterRng rng(o.seed, "subset.mcmc", static_cast<std::uint64_t>(p.index));
        p.u = o.sampler == SubsetOptions::Sampler::kAdaptiveConditional ? ConditionalCandidate(at.u, sigma, rng)
                                                                        : MetropolisCandidate(at.u, o.proposal_half_width, rng);
        next[static_cast<std::size_t>(c * length + step)] = at;  // the state stays unless the move is accepted
        if (p.u == at.u) continue;  // every component kept: nothing new to evaluate
        batch.push_back(std::move(p));
      }
      if (!run(batch)) return out;
      std::int64_t step_accepted = 0;
      for (std::size_t i = 0; i < batch.size(); ++i) {
        if (g[i] <= L.threshold) {
          ++step_accepted;
          next[static_cast<std::size_t>(batch[i].chain * length + step)] = {batch[i].index, g[i], batch[i].u};
        }
      }
      moves += static_cast<std::int64_t>(batch.size());
      accepted += step_accepted;
      if (!batch.empty()) {
        const double rate = static_cast<double>(step_accepted) / static_cast<double>(batch.size());
        lambda = std::exp(std::log(lambda) + (rate - kTargetAcceptance) / std::sqrt(static_cast<double>(++adaptations)));
      }
    }
    states = std::move(next);
    acceptance = moves > 0 ? static_cast<double>(accepted) / moves : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace dasr
