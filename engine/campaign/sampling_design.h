#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/counter_rng.h"

namespace dasr {

/// Which points a campaign's trials take in the input space (`[sampling] design = ...`).
enum class DesignKind { kRandom, kSobol, kLatinHypercube, kSaltelli };

/// "random", "sobol", "lhs" or "saltelli"; throws std::invalid_argument naming the value otherwise.
DesignKind DesignFromName(const std::string& name);
/// The campaign-file name of `kind` ("random", "sobol", "lhs").
const char* ToString(DesignKind kind);

/// One input of the campaign: its random-stream name and the number of standard normals it consumes.
struct InputBlock {
  std::string name;
  int size = 0;
};

/// A design over d = sum of block sizes dimensions (ordered block by block) for `trials` trials.
/// Point(i) is a pure function of (kind, seed, blocks, trials, i), so rows do not depend on threads,
/// ranks, order or subsets; all members are const and thread-safe; the state is O(d), never O(trials).
///  - kRandom: u_k of block `name` = Phi^-1(CounterRng(seed, name, i).Uniform(k)), what the harness
///    draws per input today (by inverse CDF, so x and u correspond one to one).
///  - kSobol: Boost.Random's Sobol' sequence (Joe-Kuo direction numbers, Gray-code order, point i = 0 is
///    the origin before scrambling), first 32 digits with Owen's nested uniform scrambling (one random
///    bit per node of the digit tree, hashed by CounterRng(seed, "sampling.sobol", j)), then 20 more
///    random digits; the scrambling keeps every (t, m, s)-net, so each coordinate of the first 2^m
///    points is stratified into 2^m intervals. At most kMaxSobolDimension dimensions, 2^32 trials.
///  - kLatinHypercube: dimension j of trial i lies in stratum pi_j(i) of [0, 1) cut into `trials`
///    equal strata, pi_j a keyed permutation of [0, trials) (a 4-round Feistel network with
///    cycle-walking, keys from CounterRng(seed, "sampling.lhs", j)), jittered by
///    CounterRng(seed, "sampling.lhs.jitter", i).Uniform(j). At most 2^62 trials.
///  - kSaltelli: the pick-freeze design of Saltelli (2002, 2010) for Sobol' indices of the m inputs
///    (blocks): trials = N (m + 2), trial i is row k = i mod N of matrix i / N: 0 = A, 1 = B, 2 + j =
///    A with input j's block taken from B (A_B^(j)); A and B are the two halves of the scrambled
///    Sobol' design above in 2d dimensions (blocks, then the blocks again as "<name>.B"), N points.
///    At most kMaxSobolDimension / 2 dimensions.
/// Uniform points lie in the open cube (0, 1)^d, so u = Phi^-1(x) is always finite.
class SamplingDesign {
 public:
  static constexpr int kMaxSobolDimension = 3667;  // boost::random::sobol's table
  static constexpr std::int64_t kMaxSobolTrials = std::int64_t{1} << 32;

  /// Throws std::invalid_argument for trials < 1, a negative block size, or a Sobol' design beyond
  /// kMaxSobolDimension dimensions or kMaxSobolTrials trials (the message names the numbers).
  SamplingDesign(DesignKind kind, std::uint64_t seed, std::vector<InputBlock> blocks, std::int64_t trials);

  DesignKind kind() const { return kind_; }
  int dimension() const { return dimension_; }
  std::int64_t trials() const { return trials_; }
  const std::vector<InputBlock>& blocks() const { return blocks_; }

  /// Writes trial i's standard-normal vector u (size d) into *u, resized only if its size differs.
  /// Throws std::out_of_range unless 0 <= trial < trials().
  void Point(std::int64_t trial, Eigen::VectorXd* u) const;
  /// The same point in (0, 1)^d before Phi^-1: u = Phi^-1(x) component-wise.
  void UniformPoint(std::int64_t trial, Eigen::VectorXd* x) const;
  /// kSaltelli: N, the rows of each matrix (trials / (m + 2)); 0 for the other designs.
  std::int64_t saltelli_rows() const { return saltelli_ ? saltelli_->trials() : 0; }

 private:
  double SobolCoordinate(int j, std::uint64_t gray_index) const;
  std::uint64_t LatinStratum(int j, std::uint64_t trial) const;

  DesignKind kind_;
  std::uint64_t seed_;
  std::vector<InputBlock> blocks_;
  std::int64_t trials_;
  int dimension_ = 0;
  std::vector<std::uint32_t> sobol_directions_;  // 32 direction numbers per dimension, d x 32
  std::vector<CounterRng> scramble_;             // per dimension: Owen's node bits (Sobol')
  std::vector<std::array<std::uint64_t, 4>> lhs_keys_;  // per dimension: Feistel round keys
  int lhs_half_bits_ = 1;                                // the Feistel domain is 2^(2 half_bits)
  std::shared_ptr<const SamplingDesign> saltelli_;       // kSaltelli: the Sobol' design of A and B, side by side
};

}  // namespace dasr
