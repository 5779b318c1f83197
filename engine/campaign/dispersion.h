#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dasr {

class TomlReader;

/// One dispersion of a campaign file: which parameter, which distribution, how it applies; and the
/// map from its block of independent standard normals u to the as-applied value.
struct Dispersion {
  enum class Kind { kUniform, kNormal, kTruncatedNormal, kLogNormal, kDirection, kRotation, kChoice, kInertia };
  enum class Mode { kScale, kOffset, kSet };  ///< nominal (1 + x), nominal + x, x

  std::string name;       ///< the input's name, which keys its random stream (default: the parameter)
  std::string parameter;  ///< bound at load time (parameters.h)
  int size = 1;           ///< the parameter's flat size (1 scalar, 3 vector, 6 gains, 9 inertia, n joints)
  Kind kind = Kind::kNormal;
  Mode mode = Mode::kScale;
  // Scalar distributions, in SI (or as a fraction for kScale), converted once from `unit`.
  double mean = 0.0, sigma = 0.0, low = 0.0, high = 0.0;
  std::vector<double> choices;
  double cone = 0.0;             ///< kDirection: half-angle [rad] around the nominal (pi: the whole sphere)
  double max_angle = 0.0;        ///< kRotation: largest angle [rad]
  double moments_sigma = 0.0;    ///< kInertia: relative std. dev. of each second moment of mass (< 1/3)
  double rotation_sigma = 0.0;   ///< kInertia: std. dev. [rad] of each component of the axes' turn
  bool per_component = false;    ///< scalar distributions: one draw per entry instead of one for all

  /// d_i, the number of independent standard normals the map consumes: scalar laws 1 (or `size`
  /// per component), direction 3, rotation 3 (within max_angle) or 4 (uniform on SO(3)), inertia 6.
  int Dimension() const;
  /// The as-applied value for the block u[0 .. Dimension()) from `nominal` (flat, as parameters.h
  /// reads it). A deterministic map, continuous in u wherever the law allows (so that nearby u give
  /// nearby robots), and inside the law's support for every finite u: x = F^-1(Phi(u)) for scalar
  /// laws; a normalised 3-D Gaussian mapped exactly onto the cone for directions; a normalised 4-D
  /// Gaussian (a Haar-uniform quaternion), or a ball of rotation vectors, for rotations; scaled
  /// second moments of mass and a Gaussian rotation vector for inertias (physical for every u).
  Eigen::VectorXd Map(const double* u, const Eigen::VectorXd& nominal) const;
  /// The drawn x's bounds, where the law has them (uniform, truncated normal, choice), in SI.
  std::optional<std::pair<double, double>> Support() const;

  /// The distribution and how it applies, in SI units (angles in degrees), for people:
  /// "normal(mean 0, sd 0.05) as a fraction: nominal x (1 + x)".
  std::string Describe() const;
};

/// Reads one [[dispersions]] table; `dimension` is the bound parameter's (parameters.h), `size` its
/// flat size (1 scalar, 3 vector, 6 gains, 9 inertia). A parameter in a unit of its own (a planner's
/// option) gives it as `declared_unit`, the one unit its values may be written in ("" for "1").
/// Throws InputError naming the key and value.
Dispersion ReadDispersion(TomlReader& table, const std::string& dimension, int size,
                          const std::optional<std::string>& declared_unit = std::nullopt);

}  // namespace dasr
