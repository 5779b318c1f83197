#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/counter_rng.h"

namespace dasr {

class TomlReader;

/// One dispersion of a campaign file: which parameter, which distribution, how it applies.
struct Dispersion {
  enum class Kind { kUniform, kNormal, kTruncatedNormal, kLogNormal, kDirection, kRotation, kChoice, kInertia };
  enum class Mode { kScale, kOffset, kSet };  ///< nominal (1 + x), nominal + x, x

  std::string name;       ///< the random stream's name (default: the parameter)
  std::string parameter;  ///< bound at load time (parameters.h)
  Kind kind = Kind::kNormal;
  Mode mode = Mode::kScale;
  // Scalar distributions, in SI (or as a fraction for kScale), converted once from `unit`.
  double mean = 0.0, sigma = 0.0, low = 0.0, high = 0.0;
  std::vector<double> choices;
  double cone = 0.0;             ///< kDirection: half-angle [rad] around the nominal (pi: the whole sphere)
  double max_angle = 0.0;        ///< kRotation: largest angle [rad]
  double moments_sigma = 0.0;    ///< kInertia: relative std. dev. of each principal moment
  double rotation_sigma = 0.0;   ///< kInertia: std. dev. [rad] of the principal axes' turn
  bool per_component = false;    ///< scalar distributions: one draw per entry instead of one for all

  /// The value for trial `trial` from `nominal` (flat, as parameters.h reads it): a pure function of
  /// (seed, name, trial). Scalar distributions act on every entry with one draw.
  Eigen::VectorXd Sample(std::uint64_t seed, std::uint64_t trial, const Eigen::VectorXd& nominal) const;

  /// The distribution and how it applies, in SI units (angles in degrees), for people:
  /// "normal(mean 0, sd 0.05) as a fraction: nominal x (1 + x)".
  std::string Describe() const;
};

/// Reads one [[dispersions]] table; `dimension` is the bound parameter's (parameters.h), `size` its
/// flat size (1 scalar, 3 vector, 6 gains, 9 inertia). Throws InputError naming the key and value.
Dispersion ReadDispersion(TomlReader& table, const std::string& dimension, int size);

}  // namespace dasr
