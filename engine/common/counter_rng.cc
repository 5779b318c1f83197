#include "common/counter_rng.h"

#include <cmath>
#include <numbers>

namespace dasr {

std::uint64_t CounterRng::Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

CounterRng::CounterRng(std::uint64_t seed, std::string_view stream, std::uint64_t index) {
  std::uint64_t h = Mix(seed);
  for (const char c : stream) h = Mix(h ^ static_cast<unsigned char>(c));
  key_ = Mix(h ^ Mix(index + 0x632be59bd9b4e019ULL));
}

std::uint64_t CounterRng::Bits(std::uint64_t counter) const { return Mix(key_ ^ Mix(counter)); }

double CounterRng::Uniform(std::uint64_t counter) const {
  return (static_cast<double>(Bits(counter) >> 11) + 0.5) * 0x1.0p-53;
}

double CounterRng::Normal(std::uint64_t counter) const {
  const double u1 = Uniform(2 * counter), u2 = Uniform(2 * counter + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace dasr
