#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/metrics.h"

namespace dasr::stl {

/// A signal a requirement over time may name: one per-period field of MetricSamples (scenario/metrics.h),
/// sampled at the end of every control period, as the scalar metrics fold it.
struct Signal {
  const char* name;
  const char* unit;
  double MetricSamples::*field;
};
/// Every signal, in a fixed order.
const std::vector<Signal>& Signals();

/// A time bound of a window [s]: anchor + offset, the anchor one of the scenario's events.
struct TimeBound {
  enum class Anchor { kZero, kPulse, kPulseEnd, kPathEnd, kEnd };
  Anchor anchor = Anchor::kZero;
  double offset = 0.0;  ///< [s]
};

/// The scenario's events the anchors name [s]: t_pulse (the first pulse's start), t_pulse_end (the
/// last pulse's end), t_path_end (the path's duration) and t_end (the horizon).
struct Anchors {
  bool has_pulse = false;
  double pulse = 0.0, pulse_end = 0.0, path_end = 0.0, end = 0.0;
  double Resolve(const TimeBound& b) const;
};

/// One node of a formula of signal temporal logic (Donze and Maler 2010, space robustness).
struct Node {
  enum class Kind { kAtom, kNot, kAnd, kOr, kImplies, kAlways, kEventually, kUntil };
  Kind kind = Kind::kAtom;
  // kAtom: `signal < threshold` (or >), optionally on log10 of the signal (in decades).
  int signal = -1;     ///< index into Signals()
  bool below = true;   ///< '<' or '<=' (true), '>' or '>=' (false)
  bool log = false;    ///< log10(signal), the signal floored at the smallest normal double
  double threshold = 0.0;
  // kAlways, kEventually, kUntil: the window [a, b] relative to the evaluation time.
  TimeBound a, b;
  std::vector<std::unique_ptr<Node>> children;  ///< 1 (not, always, eventually) or 2 (and, or, ->, until)
};

/// A parse error: what is wrong and the 0-based character position in the text.
class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& what, std::size_t position) : std::runtime_error(what), position_(position) {}
  std::size_t position() const { return position_; }

 private:
  std::size_t position_;
};

/// A parsed requirement over time; immutable and shareable between threads.
///
/// Grammar (words are keywords; `->` binds weakest and to the right, then `or`, `and`, `until`, and the
/// prefix operators `not`, `always[a, b]` and `eventually[a, b]` strongest):
///   formula := or ('->' formula)?      or := and ('or' and)*      and := until ('and' until)*
///   until   := unary ('until' window unary)?
///   unary   := 'not' unary | ('always' | 'eventually') window unary | '(' formula ')' | atom
///   atom    := signal op number | 'log' '(' signal ')' op number        op := < | <= | > | >=
///   window  := '[' time ',' time ']'   time := number | anchor (('+' | '-') number)?
/// with anchors t_pulse, t_pulse_end, t_path_end and t_end; times in seconds.
class Formula {
 public:
  /// Throws ParseError naming the position, and listing the known signals for an unknown one.
  static Formula Parse(const std::string& text);
  const Node& root() const { return *root_; }
  const std::string& text() const { return text_; }
  /// Whether any atom reads the signal called `name`.
  bool Reads(const std::string& name) const;
  /// Whether any window uses t_pulse or t_pulse_end.
  bool UsesPulse() const;

 private:
  std::shared_ptr<const Node> root_;
  std::string text_;
};

}  // namespace dasr::stl
