#pragma once

#include <cstdint>
#include <string_view>

namespace dasr {

/// A counter-based random number generator: every draw is a pure function of (seed, stream name,
/// index, counter), so results never depend on thread count, order or which subset runs.
/// The mixing is SplitMix64's finaliser applied to a running combination of the inputs.
class CounterRng {
 public:
  CounterRng(std::uint64_t seed, std::string_view stream, std::uint64_t index = 0);

  /// 64 random bits for `counter`.
  std::uint64_t Bits(std::uint64_t counter) const;
  /// Uniform in the open interval (0, 1).
  double Uniform(std::uint64_t counter) const;
  /// Standard normal (Box-Muller on two uniforms drawn at 2 counter and 2 counter + 1).
  double Normal(std::uint64_t counter) const;

  static std::uint64_t Mix(std::uint64_t x);

 private:
  std::uint64_t key_;
};

}  // namespace dasr
