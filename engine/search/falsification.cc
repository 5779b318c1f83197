#include "search/falsification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>

#include "common/counter_rng.h"

namespace dasr {

int FalsifyOptions::PopulationFor(int dimension) {
  return std::max(8, 4 + static_cast<int>(std::floor(3.0 * std::log(std::max(dimension, 1)))));
}

const char* ToString(FalsifyOptions::Method method) {
  switch (method) {
    case FalsifyOptions::Method::kCmaes: return "cmaes";
    case FalsifyOptions::Method::kDe: return "de";
    case FalsifyOptions::Method::kRandom: return "random";
  }
  return "?";
}

FalsifyOptions::Method MethodNamed(const std::string& name) {
  for (const auto m : {FalsifyOptions::Method::kCmaes, FalsifyOptions::Method::kDe, FalsifyOptions::Method::kRandom}) {
    if (name == ToString(m)) return m;
  }
  throw std::invalid_argument("falsification: no method '" + name + "' (cmaes, de, random)");
}

namespace {

// The values pagmo reads. While `recording` (the announcing copy's pass), every point asked is noted
// in order and answered 0: only the copy's own update reads that answer, and the copy is then
// dropped. Otherwise every point asked must be one of the generation just evaluated.
struct Values {
  std::map<std::vector<double>, double> known;
  std::vector<std::vector<double>> asked;
  bool recording = false;
};

// The pagmo problem: minimise the robustness over [0, 1]^d.
struct BoxProblem {
  std::shared_ptr<Values> values;
  int dimension = 0;
  pagmo::vector_double fitness(const pagmo::vector_double& z) const {
    if (values->recording) {  // every point asked, also one seen before: each is an evaluation
      values->asked.push_back(z);
      return {0.0};
    }
    const auto it = values->known.find(z);
    if (it == values->known.end()) throw std::logic_error("falsification: the optimiser asked for a point its copy did not announce");
    return {it->second};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(static_cast<std::size_t>(dimension), 0.0), pagmo::vector_double(static_cast<std::size_t>(dimension), 1.0)};
  }
};

pagmo::algorithm Optimiser(const FalsifyOptions& o) {
  const unsigned seed = static_cast<unsigned>(o.seed);
  if (o.method == FalsifyOptions::Method::kCmaes) {
    // One generation per evolve; adapted state kept between calls; never stopped by a tolerance.
    return pagmo::algorithm{pagmo::cmaes(1, -1, -1, -1, -1, o.sigma0, 0.0, 0.0, /*memory=*/true, /*force_bounds=*/true, seed)};
  }
  return pagmo::algorithm{pagmo::de(1, 0.8, 0.9, /*variant rand/1/exp=*/2, 0.0, 0.0, seed)};
}

// pagmo's fitness of a robustness: the lowest finite double for a trial that did not finish.
double Fitness(double robustness) {
  return std::isnan(robustness) || robustness == -std::numeric_limits<double>::infinity() ? std::numeric_limits<double>::lowest() : robustness;
}

}  // namespace

SearchSummary RunFalsification(int dimension, const FalsifyOptions& o, const SearchEvaluator& evaluate) {
  if (dimension < 1) throw std::invalid_argument("falsification: the campaign has no dispersions to search over");
  const int lambda = o.population > 0 ? o.population : FalsifyOptions::PopulationFor(dimension);
  if (lambda < 5) throw std::invalid_argument("falsification: a generation needs at least 5 points");
  SearchSummary s;
  auto values = std::make_shared<Values>();
  pagmo::population pop{BoxProblem{values, dimension}};
  pagmo::algorithm optimiser = o.method == FalsifyOptions::Method::kRandom ? pagmo::algorithm{} : Optimiser(o);

  for (int generation = 0; s.evaluations < o.budget; ++generation) {
    std::vector<SearchPoint> batch;
    const auto add = [&](Eigen::VectorXd z) {
      batch.push_back({s.evaluations + static_cast<std::int64_t>(batch.size()), generation, static_cast<int>(batch.size()), std::move(z)});
    };
    if (o.method == FalsifyOptions::Method::kRandom) {
      for (int i = 0; i < lambda; ++i) add(Eigen::VectorXd());
    } else if (generation == 0) {
      add(Eigen::VectorXd::Constant(dimension, 0.5));  // the nominal inputs
      for (int i = 1; i < lambda; ++i) {
        const CounterRng rng(o.seed, "falsify.start", static_cast<std::uint64_t>(i));
        Eigen::VectorXd z(dimension);
        for (int j = 0; j < dimension; ++j) z[j] = rng.Uniform(static_cast<std::uint64_t>(j));
        add(std::move(z));
      }
    } else {
      pagmo::algorithm copy = optimiser;  // its state and random engine: the points the optimiser will ask for
      values->asked.clear();
      values->recording = true;
      copy.evolve(pop);
      values->recording = false;
      for (const std::vector<double>& z : values->asked) add(Eigen::Map<const Eigen::VectorXd>(z.data(), dimension));
    }
    const bool cut = s.evaluations + static_cast<std::int64_t>(batch.size()) > o.budget;
    if (cut) batch.resize(static_cast<std::size_t>(o.budget - s.evaluations));
    const std::vector<double> g = evaluate(batch);
    const std::size_t n = std::min(g.size(), batch.size());
    if (n == 0) return s;  // incomplete
    GenerationStats stats{generation, batch.front().index, static_cast<std::int64_t>(n), 0.0, 0.0, 0.0, 0.0};
    std::vector<double> sorted(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(n));
    std::sort(sorted.begin(), sorted.end(), [](double a, double b) { return Fitness(a) < Fitness(b); });
    stats.lowest = sorted.front();
    stats.highest = sorted.back();
    stats.median = sorted[(n - 1) / 2];
    for (std::size_t i = 0; i < n; ++i) {
      if (Fitness(g[i]) < Fitness(s.best) || s.best_index < 0) {
        s.best = g[i];
        s.best_index = batch[i].index;
      }
      if (s.first_violation < 0 && !(g[i] > 0.0)) s.first_violation = batch[i].index;
    }
    stats.best_so_far = s.best;
    s.generations.push_back(stats);
    s.evaluations += static_cast<std::int64_t>(n);
    if (n < batch.size()) return s;  // the evaluator stopped short: incomplete
    if ((o.stop_at_violation && s.first_violation >= 0) || cut || s.evaluations >= o.budget) break;
    if (o.method == FalsifyOptions::Method::kRandom) continue;
    values->known.clear();
    for (std::size_t i = 0; i < n; ++i) values->known[std::vector<double>(batch[i].z.data(), batch[i].z.data() + dimension)] = Fitness(g[i]);
    if (generation == 0) {
      for (std::size_t i = 0; i < n; ++i) pop.push_back(std::vector<double>(batch[i].z.data(), batch[i].z.data() + dimension), {Fitness(g[i])});
    } else {
      pop = optimiser.evolve(pop);
    }
  }
  s.status = s.first_violation >= 0 ? "violated" : "budget";
  return s;
}

}  // namespace dasr
