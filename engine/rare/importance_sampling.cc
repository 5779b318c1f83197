#include "rare/importance_sampling.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/counter_rng.h"

namespace dasr {

double ImportanceDensity::LogRatio(const Eigen::VectorXd& u) const {
  // log sum_c w_c phi(u - m_c) - log phi(u) = log sum_c w_c exp(m_c . u - |m_c|^2 / 2), summed stably.
  double top = -std::numeric_limits<double>::infinity();
  std::vector<double> terms(centres.size());
  for (std::size_t c = 0; c < centres.size(); ++c) {
    terms[c] = std::log(weights[c]) + centres[c].dot(u) - 0.5 * centres[c].squaredNorm();
    top = std::max(top, terms[c]);
  }
  double sum = 0.0;
  for (const double t : terms) sum += std::exp(t - top);
  return top + std::log(sum);
}

ImportanceDensity FitImportanceDensity(const std::vector<Eigen::VectorXd>& failures, int components) {
  if (failures.empty()) throw std::invalid_argument("importance sampling needs failure points to fit its density: there are none");
  if (components < 1) throw std::invalid_argument("importance sampling needs at least one component");
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(components), failures.size());
  // Farthest-point start: the point nearest the origin, then each point farthest from the centres so far.
  std::vector<Eigen::VectorXd> centres;
  const auto nearest = std::min_element(failures.begin(), failures.end(),
                                        [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return a.squaredNorm() < b.squaredNorm(); });
  centres.push_back(*nearest);
  const auto distance = [&](const Eigen::VectorXd& x) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& c : centres) best = std::min(best, (x - c).squaredNorm());
    return best;
  };
  while (centres.size() < k) {
    centres.push_back(*std::max_element(failures.begin(), failures.end(),
                                        [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return distance(a) < distance(b); }));
  }
  std::vector<std::size_t> label(failures.size(), 0);
  for (int iteration = 0; iteration < 100; ++iteration) {
    bool moved = false;
    for (std::size_t i = 0; i < failures.size(); ++i) {
      std::size_t best = 0;
      for (std::size_t c = 1; c < k; ++c) {
        if ((failures[i] - centres[c]).squaredNorm() < (failures[i] - centres[best]).squaredNorm()) best = c;
      }
      moved = moved || best != label[i] || iteration == 0;
      label[i] = best;
    }
    if (!moved) break;
    for (std::size_t c = 0; c < k; ++c) {
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(failures.front().size());
      std::size_t n = 0;
      for (std::size_t i = 0; i < failures.size(); ++i) {
        if (label[i] == c) sum += failures[i], ++n;
      }
      if (n > 0) centres[c] = sum / static_cast<double>(n);
    }
  }
  ImportanceDensity density;
  for (std::size_t c = 0; c < k; ++c) {
    const double share = static_cast<double>(std::count(label.begin(), label.end(), c)) / static_cast<double>(failures.size());
    if (share > 0.0) {
      density.centres.push_back(centres[c]);
      density.weights.push_back(share);
    }
  }
  return density;
}

namespace {

// Draws `count` points of `h` from index `first` on, asks for their margins, and hands each
// evaluated point to `each` (u, g); false if the evaluator stopped short.
template <typename Each>
bool Draw(int dimension, const ImportanceDensity& h, std::int64_t first, std::int64_t count, const ImportanceOptions& o,
          const SubsetEvaluator& evaluate, std::int64_t* evaluations, Each each) {
  std::vector<double> cumulative;
  for (const double w : h.weights) cumulative.push_back((cumulative.empty() ? 0.0 : cumulative.back()) + w);
  for (std::int64_t done = 0; done < count;) {
    const std::int64_t n = std::min<std::int64_t>(o.batch, count - done);
    std::vector<SubsetPoint> batch(static_cast<std::size_t>(n));
    for (std::int64_t j = 0; j < n; ++j) {
      SubsetPoint& p = batch[static_cast<std::size_t>(j)];
      p.index = first + done + j;
      p.level = -1;  // an importance sample
      p.step = static_cast<int>(p.index - o.first_index);
      const CounterRng rng(o.seed, "importance", static_cast<std::uint64_t>(p.index));
      const std::size_t c = std::min<std::size_t>(
          static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), rng.Uniform(0) * cumulative.back()) -
                                   cumulative.begin()),
          h.centres.size() - 1);
      p.chain = static_cast<int>(c);
      p.u = h.centres[c];
      for (int d = 0; d < dimension; ++d) p.u[d] += rng.Normal(static_cast<std::uint64_t>(d + 1));
    }
    const std::vector<double> g = evaluate(batch);
    for (std::size_t j = 0; j < g.size() && j < batch.size(); ++j) {
      ++*evaluations;
      each(batch[j].u, g[j]);
    }
    if (g.size() < batch.size()) return false;
    done += n;
  }
  return true;
}

// `fitted` with the standard normal as its last component, weight `defensive`.
ImportanceDensity Defended(ImportanceDensity fitted, int dimension, double defensive) {
  for (double& w : fitted.weights) w *= 1.0 - defensive;
  fitted.centres.push_back(Eigen::VectorXd::Zero(dimension));
  fitted.weights.push_back(defensive);
  return fitted;
}

bool Failed(double g) { return g <= 0.0 || std::isnan(g); }

}  // namespace

ImportanceSummary RunImportanceSampling(int dimension, const ImportanceDensity& density, const ImportanceOptions& o,
                                        const SubsetEvaluator& evaluate) {
  ImportanceSummary out;
  out.status = "incomplete";
  out.density = o.defensive > 0.0 ? Defended(density, dimension, o.defensive) : density;
  const ImportanceDensity& h = out.density;
  double sum = 0.0, sum2 = 0.0;
  if (!Draw(dimension, h, o.first_index, o.samples, o, evaluate, &out.evaluations, [&](const Eigen::VectorXd& u, double g) {
        if (!Failed(g)) return;
        const double w = std::exp(-h.LogRatio(u));
        ++out.failures;
        sum += w;
        sum2 += w * w;
      })) {
    return out;
  }
  const double m = static_cast<double>(o.samples);
  out.probability = sum / m;
  if (out.failures == 0) {
    out.status = "no_failures";
    out.cov = out.lower = out.upper = out.monte_carlo_equivalent = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.status = "done";
  const double se = std::sqrt(std::max(0.0, sum2 / m - out.probability * out.probability) / (m - 1));
  out.cov = se / out.probability;
  const double z = boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * o.confidence);
  out.lower = std::max(0.0, out.probability - z * se);
  out.upper = out.probability + z * se;
  out.effective_sample_size = sum * sum / sum2;
  out.monte_carlo_equivalent = (1.0 - out.probability) / (out.probability * out.cov * out.cov);
  return out;
}

}  // namespace dasr
