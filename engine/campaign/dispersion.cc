#include "campaign/dispersion.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numbers>

#include <algorithm>
#include <boost/math/special_functions/gamma.hpp>

#include "common/input_error.h"
#include "common/toml_reader.h"

namespace dasr {
namespace {

const boost::math::normal kStandardNormal(0.0, 1.0);

// Units a dispersion may be written in, by dimension: name -> factor to SI.
const std::map<std::string, std::map<std::string, double>>& Units() {
  static const std::map<std::string, std::map<std::string, double>> units = {
      {"length", {{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}}},
      {"angle", {{"rad", 1.0}, {"mrad", 1e-3}, {"deg", std::numbers::pi / 180.0}}},
      {"time", {{"s", 1.0}, {"ms", 1e-3}}},
      {"mass", {{"kg", 1.0}, {"g", 1e-3}}},
      {"inertia", {{"kgm2", 1.0}}},
      {"rate", {{"1/s", 1.0}}},
      {"angular_rate", {{"rad/s", 1.0}, {"deg/s", std::numbers::pi / 180.0}}},
      {"momentum", {{"Ns", 1.0}}},
      {"angular_momentum", {{"Nms", 1.0}}},
      {"servo_gain", {{"Nms/rad", 1.0}}},
      {"torque", {{"Nm", 1.0}, {"mNm", 1e-3}}},
      {"1", {{"1", 1.0}}},
  };
  return units;
}

double Phi(double u) { return boost::math::cdf(kStandardNormal, u); }

// Phi^-1 of p, clamped into the open interval so that the tails stay finite.
double PhiInverse(double p) {
  constexpr double kTiny = 1e-300;
  return boost::math::quantile(kStandardNormal, std::clamp(p, kTiny, 1.0 - 1e-16));
}

// The standard normal truncated to [a, b], at the quantile Phi(u): Phi^-1(Phi(a) + Phi(u) (Phi(b) -
// Phi(a))), worked in the lower tail (by symmetry) so that a far upper interval keeps its digits.
double TruncatedNormal(double a, double b, double u) {
  if (a > 0) return -TruncatedNormal(-b, -a, -u);
  const double pa = Phi(a), pb = Phi(b);
  return std::clamp(PhiInverse(pa + Phi(u) * (pb - pa)), a, b);
}

// A unit vector in the frame whose z axis is `axis`, within `cone` of it: the direction of the
// Gaussian g (uniform on the sphere) with its polar cosine mapped linearly from [-1, 1] onto
// [cos cone, 1] and its azimuth kept, which is uniform over the cap. The identity for cone = pi.
Eigen::Vector3d DirectionInCone(const Eigen::Vector3d& axis, double cone, const Eigen::Vector3d& g) {
  const double n = g.norm();
  if (n == 0.0) return axis;
  const Eigen::Vector3d s = g / n;
  const double cos_theta = 1.0 - 0.5 * (1.0 - s.z()) * (1.0 - std::cos(cone));
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  const double rho = std::hypot(s.x(), s.y());
  const double c = rho > 0 ? s.x() / rho : 1.0, sn = rho > 0 ? s.y() / rho : 0.0;
  const Eigen::Vector3d local(sin_theta * c, sin_theta * sn, cos_theta);
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis) * local;
}

// A rotation from standard normals: with max_angle >= pi, the normalised 4-D Gaussian u[0..3] as a
// quaternion (uniform, Haar, on SO(3)); below, a rotation vector uniform in the ball of radius
// max_angle: direction g/|g| and radius max_angle cbrt(F_chi2(3)(|g|^2)), g = u[0..2].
Eigen::Matrix3d RotationOf(double max_angle, const double* u) {
  if (max_angle >= std::numbers::pi) {
    const Eigen::Vector4d g(u[0], u[1], u[2], u[3]);
    if (g.norm() == 0.0) return Eigen::Matrix3d::Identity();
    return Eigen::Quaterniond(g[0], g[1], g[2], g[3]).normalized().toRotationMatrix();
  }
  const Eigen::Vector3d g(u[0], u[1], u[2]);
  const double r2 = g.squaredNorm();
  if (r2 == 0.0) return Eigen::Matrix3d::Identity();
  const double angle = max_angle * std::cbrt(boost::math::gamma_p(1.5, 0.5 * r2));
  return Eigen::AngleAxisd(angle, g / std::sqrt(r2)).toRotationMatrix();
}

// The rotation whose rotation vector is r (the identity for r = 0): smooth in r.
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

// An inertia tensor (flat, column by column) dispersed physically for every u[0..5]: the body's
// second moments of mass about its principal axes (s_x = (I_y + I_z - I_x) / 2, ...; all >= 0 for
// a real body) each scaled by 1 + sigma T(u_j), T standard normal truncated at +-3 and sigma < 1/3,
// so they stay >= 0 and the principal moments s_y + s_z, ... keep the triangle inequality; then the
// principal axes turned by the rotation vector rotation_sigma u[3..5].
Eigen::VectorXd DispersedInertia(const Eigen::VectorXd& nominal, double moments_sigma, double rotation_sigma, const double* u) {
  const Eigen::Matrix3d I = Eigen::Map<const Eigen::Matrix3d>(nominal.data());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const Eigen::Vector3d m = eig.eigenvalues();
  Eigen::Vector3d s = (Eigen::Vector3d(m[1] + m[2] - m[0], m[0] + m[2] - m[1], m[0] + m[1] - m[2]) * 0.5).cwiseMax(0.0);
  for (int j = 0; j < 3; ++j) s[j] *= 1.0 + moments_sigma * TruncatedNormal(-3.0, 3.0, u[j]);
  const Eigen::Vector3d moments(s[1] + s[2], s[0] + s[2], s[0] + s[1]);
  const Eigen::Matrix3d V = RotationFromVector(rotation_sigma * Eigen::Vector3d(u[3], u[4], u[5])) * eig.eigenvectors();
  Eigen::Matrix3d out = V * moments.asDiagonal() * V.transpose();
  out = 0.5 * (out + out.transpose());
  return Eigen::Map<const Eigen::VectorXd>(out.data(), 9);
}

}  // namespace

int Dispersion::Dimension() const {
  switch (kind) {
    case Kind::kDirection: return 3;
    case Kind::kRotation: return max_angle >= std::numbers::pi ? 4 : 3;
    case Kind::kInertia: return 6;
    default: return per_component ? size : 1;
  }
}

std::optional<std::pair<double, double>> Dispersion::Support() const {
  switch (kind) {
    case Kind::kUniform:
    case Kind::kTruncatedNormal: return std::pair{low, high};
    case Kind::kChoice: return std::pair{*std::min_element(choices.begin(), choices.end()), *std::max_element(choices.begin(), choices.end())};
    default: return std::nullopt;
  }
}

Eigen::VectorXd Dispersion::Map(const double* u, const Eigen::VectorXd& nominal) const {
  switch (kind) {
    case Kind::kDirection: {
      const double magnitude = nominal.norm();
      const Eigen::Vector3d axis = magnitude > 0 ? Eigen::Vector3d(nominal / magnitude) : Eigen::Vector3d::UnitZ();
      return magnitude * DirectionInCone(axis, cone, Eigen::Vector3d(u[0], u[1], u[2]));
    }
    case Kind::kRotation: {
      const Eigen::Matrix3d R = RotationOf(max_angle, u);
      if (nominal.size() == 3) return R * Eigen::Vector3d(nominal);
      const Eigen::Matrix3d I = Eigen::Map<const Eigen::Matrix3d>(nominal.data());
      const Eigen::Matrix3d out = R * I * R.transpose();
      return Eigen::Map<const Eigen::VectorXd>(out.data(), 9);
    }
    case Kind::kInertia: return DispersedInertia(nominal, moments_sigma, rotation_sigma, u);
    default: break;
  }
  // Scalar laws: x = F^-1(Phi(u)).
  auto draw = [this](double z) {
    switch (kind) {
      case Kind::kUniform: return low + (high - low) * Phi(z);
      case Kind::kNormal: return mean + sigma * z;
      case Kind::kTruncatedNormal: return mean + sigma * TruncatedNormal((low - mean) / sigma, (high - mean) / sigma, z);
      case Kind::kLogNormal: return std::exp(mean + sigma * z);
      case Kind::kChoice:
        return choices[std::min<std::size_t>(choices.size() - 1, static_cast<std::size_t>(Phi(z) * static_cast<double>(choices.size())))];
      default: return 0.0;
    }
  };
  Eigen::VectorXd out = nominal;
  const double shared = draw(u[0]);
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    const double x = per_component ? draw(u[i]) : shared;
    if (kind == Kind::kLogNormal) out[i] = nominal[i] * x;  // a factor e^N(mean, sigma)
    else if (mode == Mode::kScale) out[i] = nominal[i] * (1.0 + x);
    else if (mode == Mode::kOffset) out[i] = nominal[i] + x;
    else out[i] = x;
  }
  return out;
}

std::string Dispersion::Describe() const {
  const double deg = 180.0 / std::numbers::pi;
  auto g = [](double x) { return fmt::format("{:g}", x); };
  switch (kind) {
    case Kind::kDirection: return fmt::format("direction turned uniformly within a cone of {:g} deg", cone * deg);
    case Kind::kRotation:
      return max_angle >= std::numbers::pi ? std::string("rotation uniform on SO(3)")
                                           : fmt::format("rotation by a turn uniform in the ball of {:g} deg", max_angle * deg);
    case Kind::kInertia:
      return fmt::format("inertia: second moments of mass x (1 + N(0, {:g}) truncated at 3 sd), principal axes turned by a "
                         "rotation vector of N(0, {:g} deg) components", moments_sigma, rotation_sigma * deg);
    case Kind::kLogNormal: return fmt::format("nominal x exp(N({}, {}))", g(mean), g(sigma));
    default: break;
  }
  std::string law;
  if (kind == Kind::kUniform) law = fmt::format("uniform [{}, {}]", g(low), g(high));
  if (kind == Kind::kNormal) law = fmt::format("normal(mean {}, sd {})", g(mean), g(sigma));
  if (kind == Kind::kTruncatedNormal) law = fmt::format("normal(mean {}, sd {}) truncated to [{}, {}]", g(mean), g(sigma), g(low), g(high));
  if (kind == Kind::kChoice) {
    law = "one of {";
    for (std::size_t i = 0; i < choices.size(); ++i) law += (i ? ", " : "") + g(choices[i]);
    law += "}";
  }
  const char* how = mode == Mode::kScale ? " as a fraction: nominal x (1 + x)" : mode == Mode::kOffset ? ": nominal + x (SI)" : ": set to x (SI)";
  return law + how + (per_component ? ", one draw per component" : "");
}

Dispersion ReadDispersion(TomlReader& t, const std::string& dimension, int size, const std::optional<std::string>& declared_unit) {
  Dispersion d;
  d.size = size;
  d.parameter = t.String("parameter");
  d.name = t.Has("name") ? t.String("name") : d.parameter;
  const std::string kind = t.Choice("distribution", {"uniform", "normal", "truncated_normal", "log_normal", "direction",
                                                     "rotation", "choice", "inertia"});
  using K = Dispersion::Kind;
  d.kind = kind == "uniform" ? K::kUniform : kind == "normal" ? K::kNormal : kind == "truncated_normal" ? K::kTruncatedNormal
         : kind == "log_normal" ? K::kLogNormal : kind == "direction" ? K::kDirection : kind == "rotation" ? K::kRotation
         : kind == "choice" ? K::kChoice : K::kInertia;
  const double deg = std::numbers::pi / 180.0;
  if (d.kind == K::kDirection) {
    if (size != 3) t.Fail("distribution", "direction applies to a 3-vector parameter, not " + d.parameter);
    d.cone = t.Has("cone_deg") ? t.PositiveNumber("cone_deg") * deg : std::numbers::pi;
    t.Finish();
    return d;
  }
  if (d.kind == K::kRotation) {
    if (size != 3 && size != 9) t.Fail("distribution", "rotation applies to a 3-vector or an inertia, not " + d.parameter);
    d.max_angle = t.Has("max_angle_deg") ? t.PositiveNumber("max_angle_deg") * deg : std::numbers::pi;
    t.Finish();
    return d;
  }
  if (d.kind == K::kInertia) {
    if (size != 9) t.Fail("distribution", "inertia applies to an inertia tensor parameter, not " + d.parameter);
    d.moments_sigma = t.NonNegativeNumber("moments_sigma_percent") / 100.0;
    if (d.moments_sigma * 3.0 >= 1.0) t.Fail("moments_sigma_percent", "must be below 33.3 (1 + s, s within 3 sd, stays positive)");
    d.rotation_sigma = t.Has("rotation_sigma_deg") ? t.NonNegativeNumber("rotation_sigma_deg") * deg : 0.0;
    t.Finish();
    return d;
  }
  if (size == 9) t.Fail("distribution", "an inertia is dispersed with 'inertia' or 'rotation', to stay physically valid");
  if (t.Has("per_component")) d.per_component = t.Boolean("per_component");
  const std::string mode = t.Has("mode") ? t.Choice("mode", {"scale", "offset", "set"}) : "scale";
  d.mode = mode == "scale" ? Dispersion::Mode::kScale : mode == "offset" ? Dispersion::Mode::kOffset : Dispersion::Mode::kSet;
  if (d.kind == K::kLogNormal && d.mode != Dispersion::Mode::kScale) t.Fail("mode", "log_normal scales: use mode = \"scale\"");
  // Units: a scale is in percent (or "1" for a fraction); an offset or a value in the parameter's dimension.
  double factor = 1.0;
  const std::string unit = t.Has("unit") ? t.String("unit") : (d.mode == Dispersion::Mode::kScale ? "percent" : "");
  if (d.kind == K::kLogNormal) {
    if (t.Has("unit") && unit != "1") t.Fail("unit", "log_normal's mean and sigma are of ln(factor): unit = \"1\"");
  } else if (d.mode == Dispersion::Mode::kScale) {
    if (unit == "percent") factor = 0.01;
    else if (unit != "1") t.Fail("unit", "a scale is written in \"percent\" or \"1\"");
  } else {
    const std::map<std::string, double> declared = {{declared_unit && !declared_unit->empty() ? *declared_unit : "1", 1.0}};
    const auto& allowed = declared_unit ? declared : Units().at(dimension);
    if (unit.empty()) t.Fail("unit", "missing: say the unit of the " + dimension + " values (one of: " +
                                         [&] { std::string s; for (auto& [k, v] : allowed) s += (s.empty() ? "" : ", ") + k; return s; }() + ")");
    const auto it = allowed.find(unit);
    if (it == allowed.end() && declared_unit) {
      t.Fail("unit", "parameter " + d.parameter + " is in " + allowed.begin()->first + ", the unit its planner declares");
    }
    if (it == allowed.end()) t.Fail("unit", "not a unit of " + dimension + " (parameter " + d.parameter + ")");
    factor = it->second;
  }
  switch (d.kind) {
    case K::kUniform:
      d.low = t.Number("low") * factor;
      d.high = t.Number("high") * factor;
      if (!(d.low < d.high)) t.Fail("high", "must exceed low");
      break;
    case K::kNormal:
    case K::kLogNormal:
      d.mean = t.Has("mean") ? t.Number("mean") * factor : 0.0;
      d.sigma = t.PositiveNumber("sigma") * factor;
      break;
    case K::kTruncatedNormal:
      d.mean = t.Has("mean") ? t.Number("mean") * factor : 0.0;
      d.sigma = t.PositiveNumber("sigma") * factor;
      d.low = t.Number("low") * factor;
      d.high = t.Number("high") * factor;
      if (!(d.low < d.high)) t.Fail("high", "must exceed low");
      break;
    case K::kChoice: {
      const Eigen::VectorXd v = t.Vector("values");
      if (v.size() == 0) t.Fail("values", "needs at least one value");
      for (Eigen::Index i = 0; i < v.size(); ++i) d.choices.push_back(v[i] * factor);
      break;
    }
    default:
      break;
  }
  t.Finish();
  return d;
}

}  // namespace dasr
