#pragma once

#include <utility>
#include <vector>

#include "scenario/metrics.h"
#include "stl/formula.h"

namespace dasr {
struct Scenario;
}

namespace dasr::stl {

/// The space robustness rho (Donze and Maler 2010) of a formula at time 0 over a run's trace,
/// computed online: each control period's sample goes in as it is measured, and every operator keeps
/// only the samples its window still needs (a streaming min/max of Lemire's for always and
/// eventually, O(1) amortised per sample; a scan of the window for until, O(window)). Allocation-free
/// after construction. One per run; not thread-safe.
///
/// The trace: sample k at t_k = k h (k = 1..N) holds the per-period signals of the period that ends
/// there (the samples the scalar metrics fold), and t_0 = 0 takes the first period's values. Semantics,
/// for atoms x < c: rho = c - x (x > c: x - c; on log(x): in decades, c - log10 x); not: -rho; and, or:
/// min, max; a -> b: max(-rho_a, rho_b); always[a, b] f at t: the min of rho_f over the samples in
/// [t + a, t + b] (eventually: the max); f until[a, b] g at t: the max over t' in [t + a, t + b] of
/// min(rho_g(t'), min of rho_f over [t, t']). Windows are resolved to whole samples ([a, b] takes
/// ceil(a/h) .. floor(b/h)); a window start before 0 (an anchor moved by a dispersion) is clipped at
/// 0, and an end before the start at the start; beyond the run's end (anchors.end) the trace holds
/// its last sample. rho > 0: the formula holds (for a trace with no sample at a threshold exactly).
class Monitor {
 public:
  /// `h` the control period [s] (> 0); the anchors those of the run's scenario.
  Monitor(const Formula& formula, const Anchors& anchors, double h);
  /// The sample of the next period's end, in order.
  void Add(const MetricSamples& s);
  /// rho at time 0: extends the trace by its last sample until the formula's horizon is covered.
  /// Only after at least one Add.
  double Finish();

 private:
  struct Slot {
    Node::Kind kind = Node::Kind::kAtom;
    double MetricSamples::*field = nullptr;  ///< kAtom
    bool below = true, log = false;
    double threshold = 0.0;
    double x = 0.0;                ///< kAtom: its latest value
    int left = -1, right = -1;     ///< the children's slots
    long long lo = 0, hi = 0;      ///< the window [lo, hi] in samples
    long long delay = 0;           ///< output j is known at step j + delay
    std::vector<double> out;       ///< the latest outputs, output j at out[j % out.size()]
    std::vector<std::pair<long long, double>> deque;  ///< always, eventually: a ring of (index, value)
    std::size_t head = 0, size = 0;
    double Out(long long j) const { return out[static_cast<std::size_t>(j) % out.size()]; }
  };
  int Compile(const Node& n, const Anchors& anchors, double h);
  void Step();
  void Window(Slot* slot, long long k, double v);

  std::vector<Slot> slots_;  ///< children before parents; the root last
  long long step_ = 0;
  bool done_ = false;
  double rho_ = 0.0;
};

/// The anchors of a scenario's events (Anchors).
Anchors AnchorsOf(const Scenario& scenario);

}  // namespace dasr::stl
