#include "stl/monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scenario/scenario.h"

namespace dasr::stl {

Anchors AnchorsOf(const Scenario& scenario) {
  Anchors a;
  a.has_pulse = !scenario.plant.disturbances.empty();
  a.pulse = std::numeric_limits<double>::infinity();
  for (const Disturbance& d : scenario.plant.disturbances) {
    a.pulse = std::min(a.pulse, d.start);
    a.pulse_end = std::max(a.pulse_end, d.start + d.duration);
  }
  if (!a.has_pulse) a.pulse = 0.0;
  a.path_end = scenario.path_duration;
  a.end = scenario.horizon;
  return a;
}

Monitor::Monitor(const Formula& formula, const Anchors& anchors, double h) {
  Compile(formula.root(), anchors, h);
  // Each slot keeps as many outputs as its parent reads behind its latest one (the root: one).
  std::vector<long long> keep(slots_.size(), 0);
  for (std::size_t i = slots_.size(); i-- > 0;) {
    const Slot& s = slots_[i];
    auto need = [&](int child, long long behind) { keep[child] = std::max(keep[child], behind); };
    switch (s.kind) {
      case Node::Kind::kAtom: break;
      case Node::Kind::kNot: need(s.left, 0); break;
      case Node::Kind::kAlways:
      case Node::Kind::kEventually: need(s.left, 0); break;
      case Node::Kind::kUntil:
        need(s.left, s.delay - slots_[s.left].delay);
        need(s.right, s.delay - slots_[s.right].delay - s.lo);
        break;
      default:
        need(s.left, s.delay - slots_[s.left].delay);
        need(s.right, s.delay - slots_[s.right].delay);
    }
  }
  for (std::size_t i = 0; i < slots_.size(); ++i) slots_[i].out.assign(static_cast<std::size_t>(keep[i] + 1), 0.0);
}

int Monitor::Compile(const Node& n, const Anchors& anchors, double h) {
  Slot s;
  s.kind = n.kind;
  if (n.kind == Node::Kind::kAtom) {
    s.field = Signals()[n.signal].field;
    s.below = n.below;
    s.log = n.log;
    s.threshold = n.threshold;
  } else {
    s.left = Compile(*n.children[0], anchors, h);
    if (n.children.size() > 1) s.right = Compile(*n.children[1], anchors, h);
  }
  const long long child_delay =
      std::max(s.left < 0 ? 0 : slots_[s.left].delay, s.right < 0 ? 0 : slots_[s.right].delay);
  s.delay = child_delay;
  if (n.kind == Node::Kind::kAlways || n.kind == Node::Kind::kEventually || n.kind == Node::Kind::kUntil) {
    constexpr double kRound = 1e-9;  // a bound on the grid (12 s at 1 ms) stays on it despite round-off
    // Beyond the run's last sample N the trace holds it, so a window reaching past N + 1 samples is
    // the same window cut there: the cut keeps every operator's state O(N).
    const double beyond = std::ceil(anchors.end / h) + 1.0;
    const double a = std::max(0.0, anchors.Resolve(n.a)), b = std::max(a, anchors.Resolve(n.b));
    s.lo = static_cast<long long>(std::min(beyond, std::ceil(a / h - kRound)));
    s.hi = std::max(s.lo, static_cast<long long>(std::min(beyond, std::floor(b / h + kRound))));
    s.delay += s.hi;
    if (n.kind != Node::Kind::kUntil) s.deque.resize(static_cast<std::size_t>(s.hi - s.lo + 1));
  }
  slots_.push_back(std::move(s));
  return static_cast<int>(slots_.size() - 1);
}

void Monitor::Add(const MetricSamples& sample) {
  for (Slot& s : slots_) {
    if (s.kind != Node::Kind::kAtom) continue;
    const double x = sample.*s.field;
    if (s.log) {
      const double decades = std::log10(std::max(x, std::numeric_limits<double>::min()));
      s.x = s.below ? s.threshold - decades : decades - s.threshold;
    } else {
      s.x = s.below ? s.threshold - x : x - s.threshold;
    }
  }
  if (step_ == 0) Step();  // t_0 = 0 takes the first period's values
  Step();
}

double Monitor::Finish() {
  while (!done_) Step();  // the atoms hold their last values
  return rho_;
}

// Pushes child output k (value v) into an always/eventually slot's monotone deque, once what has
// left the window [k - (hi - lo), k] is dropped (so that at most hi - lo + 1 entries are held).
void Monitor::Window(Slot* s, long long k, double v) {
  const bool min = s->kind == Node::Kind::kAlways;
  const std::size_t cap = s->deque.size();
  while (s->size > 0 && s->deque[s->head].first < k - (s->hi - s->lo)) {
    s->head = (s->head + 1) % cap;
    --s->size;
  }
  while (s->size > 0) {
    const double back = s->deque[(s->head + s->size - 1) % cap].second;
    if (min ? back < v : back > v) break;
    --s->size;
  }
  s->deque[(s->head + s->size) % cap] = {k, v};
  ++s->size;
}

void Monitor::Step() {
  for (Slot& s : slots_) {
    const long long j = step_ - s.delay;  // the output this step completes, if >= 0
    double v = 0.0;
    switch (s.kind) {
      case Node::Kind::kAtom: v = s.x; break;
      case Node::Kind::kNot:
        if (j >= 0) v = -slots_[s.left].Out(j);
        break;
      case Node::Kind::kAnd:
        if (j >= 0) v = std::min(slots_[s.left].Out(j), slots_[s.right].Out(j));
        break;
      case Node::Kind::kOr:
        if (j >= 0) v = std::max(slots_[s.left].Out(j), slots_[s.right].Out(j));
        break;
      case Node::Kind::kImplies:
        if (j >= 0) v = std::max(-slots_[s.left].Out(j), slots_[s.right].Out(j));
        break;
      case Node::Kind::kAlways:
      case Node::Kind::kEventually: {
        const long long k = step_ - slots_[s.left].delay;
        if (k >= 0) Window(&s, k, slots_[s.left].Out(k));
        if (j >= 0) v = s.deque[s.head].second;
        break;
      }
      case Node::Kind::kUntil:
        if (j >= 0) {
          const Slot &f = slots_[s.left], &g = slots_[s.right];
          double f_so_far = std::numeric_limits<double>::infinity();
          v = -std::numeric_limits<double>::infinity();
          for (long long k = j; k <= j + s.hi; ++k) {
            f_so_far = std::min(f_so_far, f.Out(k));
            if (k >= j + s.lo) v = std::max(v, std::min(g.Out(k), f_so_far));
          }
        }
        break;
    }
    if (j >= 0) s.out[static_cast<std::size_t>(j) % s.out.size()] = v;
  }
  const Slot& root = slots_.back();
  if (!done_ && step_ == root.delay) {
    done_ = true;
    rho_ = root.Out(0);
  }
  ++step_;
}

}  // namespace dasr::stl
