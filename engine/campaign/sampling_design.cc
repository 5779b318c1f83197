#include "campaign/sampling_design.h"

#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>
#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

namespace dasr {
namespace {

const boost::math::normal kStandardNormal(0.0, 1.0);

static_assert(SamplingDesign::kMaxSobolDimension == BOOST_RANDOM_SOBOL_MAX_DIMENSION);
constexpr int kSobolDigits = 32;   // scrambled digits taken from the sequence
constexpr int kRandomDigits = 20;  // digits after them, random (Owen's scrambling below the points' precision)
constexpr int kFeistelRounds = 4;

}  // namespace

DesignKind DesignFromName(const std::string& name) {
  if (name == "random") return DesignKind::kRandom;
  if (name == "sobol") return DesignKind::kSobol;
  if (name == "lhs") return DesignKind::kLatinHypercube;
  if (name == "saltelli") return DesignKind::kSaltelli;
  throw std::invalid_argument("sampling.design: unknown design \"" + name + "\" (expected \"random\", \"sobol\", \"lhs\" or \"saltelli\")");
}

const char* ToString(DesignKind kind) {
  switch (kind) {
    case DesignKind::kRandom: return "random";
    case DesignKind::kSobol: return "sobol";
    case DesignKind::kLatinHypercube: return "lhs";
    case DesignKind::kSaltelli: return "saltelli";
  }
  return "?";
}

SamplingDesign::SamplingDesign(DesignKind kind, std::uint64_t seed, std::vector<InputBlock> blocks, std::int64_t trials)
    : kind_(kind), seed_(seed), blocks_(std::move(blocks)), trials_(trials) {
  if (trials_ < 1) throw std::invalid_argument("sampling design: trials = " + std::to_string(trials_) + ", expected >= 1");
  std::int64_t d = 0;
  for (const InputBlock& b : blocks_) {
    if (b.size < 0) throw std::invalid_argument("sampling design: input \"" + b.name + "\" has size " + std::to_string(b.size));
    d += b.size;
  }
  if (d > (std::int64_t{1} << 30)) throw std::invalid_argument("sampling design: " + std::to_string(d) + " dimensions");
  dimension_ = static_cast<int>(d);

  if (kind_ == DesignKind::kSobol) {
    if (dimension_ > kMaxSobolDimension)
      throw std::invalid_argument("sampling.design = \"sobol\": " + std::to_string(dimension_) +
                                  " dimensions, but Boost's Sobol' table has at most " + std::to_string(kMaxSobolDimension));
    if (trials_ > kMaxSobolTrials)
      throw std::invalid_argument("sampling.design = \"sobol\": " + std::to_string(trials_) + " trials, at most 2^32 = " +
                                  std::to_string(kMaxSobolTrials));
    // Boost's engine after seed(2^(r+1) - 2) holds the point whose Gray code is 2^r: direction number r.
    if (dimension_ > 0) {
      boost::random::sobol engine(dimension_);
      sobol_directions_.assign(static_cast<std::size_t>(dimension_) * kSobolDigits, 0);
      for (int r = 0; r < kSobolDigits; ++r) {
        engine.seed((std::uint64_t{2} << r) - 2);
        for (int j = 0; j < dimension_; ++j) sobol_directions_[j * kSobolDigits + r] = static_cast<std::uint32_t>(engine() >> 32);
      }
    }
    scramble_.reserve(dimension_);
    for (int j = 0; j < dimension_; ++j) scramble_.emplace_back(seed_, "sampling.sobol", j);
  } else if (kind_ == DesignKind::kSaltelli) {
    const std::int64_t matrices = static_cast<std::int64_t>(blocks_.size()) + 2;
    if (trials_ % matrices != 0) {
      throw std::invalid_argument("sampling.design = \"saltelli\": trials = " + std::to_string(trials_) + " must be a multiple of m + 2 = " +
                                  std::to_string(matrices) + " (N rows of A, B and one matrix per input)");
    }
    if (2 * static_cast<std::int64_t>(dimension_) > kMaxSobolDimension) {
      throw std::invalid_argument("sampling.design = \"saltelli\": " + std::to_string(dimension_) + " dimensions, at most " +
                                  std::to_string(kMaxSobolDimension / 2));
    }
    std::vector<InputBlock> both = blocks_;
    for (const InputBlock& b : blocks_) both.push_back({b.name + ".B", b.size});
    saltelli_ = std::make_shared<const SamplingDesign>(DesignKind::kSobol, seed_, std::move(both), trials_ / matrices);
  } else if (kind_ == DesignKind::kLatinHypercube) {
    if (trials_ > (std::int64_t{1} << 62))
      throw std::invalid_argument("sampling.design = \"lhs\": " + std::to_string(trials_) + " trials, at most 2^62");
    const int bits = std::max(2, static_cast<int>(std::bit_width(static_cast<std::uint64_t>(trials_ - 1))));
    lhs_half_bits_ = (bits + 1) / 2;
    lhs_keys_.resize(dimension_);
    for (int j = 0; j < dimension_; ++j) {
      const CounterRng rng(seed_, "sampling.lhs", j);
      for (int r = 0; r < kFeistelRounds; ++r) lhs_keys_[j][r] = rng.Bits(r);
    }
  }
}

// Coordinate j of the Sobol' point with this Gray code, Owen-scrambled: output digit b is input digit b
// XOR a random bit of the tree node (b, first b digits), node id 2^b + prefix.
double SamplingDesign::SobolCoordinate(int j, std::uint64_t gray_index) const {
  std::uint32_t v = 0;
  const std::uint32_t* dir = &sobol_directions_[static_cast<std::size_t>(j) * kSobolDigits];
  for (int r = 0; gray_index != 0; ++r, gray_index >>= 1)
    if (gray_index & 1) v ^= dir[r];
  const CounterRng& rng = scramble_[j];
  std::uint32_t out = v;
  for (int b = 0; b < kSobolDigits; ++b) {
    const std::uint64_t node = (std::uint64_t{1} << b) | (static_cast<std::uint64_t>(v) >> (kSobolDigits - b));
    out ^= static_cast<std::uint32_t>(rng.Bits(node) >> 63) << (kSobolDigits - 1 - b);
  }
  const std::uint64_t tail = rng.Bits((std::uint64_t{1} << kSobolDigits) | v) >> (64 - kRandomDigits);
  // (k + 0.5) / 2^52 with k < 2^52: exact, never 0 or 1.
  return (static_cast<double>((static_cast<std::uint64_t>(out) << kRandomDigits) | tail) + 0.5) * 0x1.0p-52;
}

// pi_j(trial): a Feistel permutation of [0, 2^(2h)), walked along its cycle until it lands below trials.
std::uint64_t SamplingDesign::LatinStratum(int j, std::uint64_t trial) const {
  const int h = lhs_half_bits_;
  const std::uint64_t mask = (std::uint64_t{1} << h) - 1;
  const std::uint64_t n = static_cast<std::uint64_t>(trials_);
  std::uint64_t y = trial;
  do {
    std::uint64_t left = y >> h, right = y & mask;
    for (int r = 0; r < kFeistelRounds; ++r) {
      const std::uint64_t next = left ^ (CounterRng::Mix(lhs_keys_[j][r] ^ right) & mask);
      left = right;
      right = next;
    }
    y = (left << h) | right;
  } while (y >= n);
  return y;
}

void SamplingDesign::UniformPoint(std::int64_t trial, Eigen::VectorXd* x) const {
  if (trial < 0 || trial >= trials_)
    throw std::out_of_range("sampling design: trial " + std::to_string(trial) + " outside [0, " + std::to_string(trials_) + ")");
  if (x->size() != dimension_) x->resize(dimension_);
  const auto i = static_cast<std::uint64_t>(trial);
  switch (kind_) {
    case DesignKind::kRandom: {
      int j = 0;
      for (const InputBlock& b : blocks_) {
        const CounterRng rng(seed_, b.name, i);
        for (int k = 0; k < b.size; ++k) (*x)[j++] = rng.Uniform(k);
      }
      break;
    }
    case DesignKind::kSobol: {
      const std::uint64_t gray = i ^ (i >> 1);
      for (int j = 0; j < dimension_; ++j) (*x)[j] = SobolCoordinate(j, gray);
      break;
    }
    case DesignKind::kSaltelli: {
      const std::int64_t rows = saltelli_->trials(), matrix = trial / rows;
      Eigen::VectorXd both;
      saltelli_->UniformPoint(trial % rows, &both);
      *x = matrix == 1 ? both.tail(dimension_) : both.head(dimension_);
      if (matrix >= 2) {  // A with input (matrix - 2) from B
        int offset = 0;
        for (std::int64_t j = 0; j < matrix - 2; ++j) offset += blocks_[static_cast<std::size_t>(j)].size;
        const int size = blocks_[static_cast<std::size_t>(matrix - 2)].size;
        x->segment(offset, size) = both.segment(dimension_ + offset, size);
      }
      break;
    }
    case DesignKind::kLatinHypercube: {
      const CounterRng jitter(seed_, "sampling.lhs.jitter", i);
      const double n = static_cast<double>(trials_);
      for (int j = 0; j < dimension_; ++j) {
        const double xj = (static_cast<double>(LatinStratum(j, i)) + jitter.Uniform(j)) / n;
        (*x)[j] = std::min(xj, 1.0 - 0x1.0p-53);  // pi + U may round up to trials when trials is large
      }
      break;
    }
  }
}

void SamplingDesign::Point(std::int64_t trial, Eigen::VectorXd* u) const {
  UniformPoint(trial, u);
  for (int j = 0; j < dimension_; ++j) (*u)[j] = boost::math::quantile(kStandardNormal, (*u)[j]);
}

}  // namespace dasr
