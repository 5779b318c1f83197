#include "campaign/dispersion.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numbers>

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
      {"1", {{"1", 1.0}}},
  };
  return units;
}

// Uniform in (0, 1) for draw `k` of this trial's stream.
struct Draws {
  CounterRng rng;
  std::uint64_t next = 0;
  double Uniform() { return rng.Uniform(next++); }
  double Normal() { return boost::math::quantile(kStandardNormal, Uniform()); }  // by inverse CDF
};

Eigen::Vector3d UniformDirection(Draws* d) {
  const double z = 2.0 * d->Uniform() - 1.0, phi = 2.0 * std::numbers::pi * d->Uniform();
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A direction within `cone` of `axis`, uniform over that cap of the sphere.
Eigen::Vector3d DirectionInCone(const Eigen::Vector3d& axis, double cone, Draws* d) {
  const double cos_theta = 1.0 - d->Uniform() * (1.0 - std::cos(cone));
  const double phi = 2.0 * std::numbers::pi * d->Uniform();
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  const Eigen::Vector3d local(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()) * local;
}

// A rotation whose rotation vector is uniform in the ball of radius max_angle (max_angle >= pi:
// uniform on SO(3) by Shoemake's method).
Eigen::Matrix3d RandomRotation(double max_angle, Draws* d) {
  if (max_angle >= std::numbers::pi) {
    const double u1 = d->Uniform(), u2 = d->Uniform(), u3 = d->Uniform();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return Eigen::Quaterniond(b * std::cos(2 * std::numbers::pi * u3), a * std::sin(2 * std::numbers::pi * u2),
                              a * std::cos(2 * std::numbers::pi * u2), b * std::sin(2 * std::numbers::pi * u3))
        .toRotationMatrix();
  }
  const Eigen::Vector3d axis = UniformDirection(d);
  const double angle = max_angle * std::cbrt(d->Uniform());
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// Truncated standard normal on [a, b] by inverse CDF (never by clamping).
double TruncatedNormal(double a, double b, Draws* d) {
  const double pa = boost::math::cdf(kStandardNormal, a), pb = boost::math::cdf(kStandardNormal, b);
  return boost::math::quantile(kStandardNormal, pa + d->Uniform() * (pb - pa));
}

}  // namespace

Eigen::VectorXd Dispersion::Sample(std::uint64_t seed, std::uint64_t trial, const Eigen::VectorXd& nominal) const {
  Draws d{CounterRng(seed, name, trial)};
  switch (kind) {
    case Kind::kDirection: {
      const double magnitude = nominal.norm();
      const Eigen::Vector3d axis = magnitude > 0 ? Eigen::Vector3d(nominal / magnitude) : Eigen::Vector3d::UnitZ();
      return magnitude * DirectionInCone(axis, cone, &d);
    }
    case Kind::kRotation: {
      const Eigen::Matrix3d R = RandomRotation(max_angle, &d);
      if (nominal.size() == 3) return R * Eigen::Vector3d(nominal);
      const Eigen::Matrix3d I = Eigen::Map<const Eigen::Matrix3d>(nominal.data());
      const Eigen::Matrix3d out = R * I * R.transpose();
      return Eigen::Map<const Eigen::VectorXd>(out.data(), 9);
    }
    case Kind::kInertia: {
      // Principal moments each scaled by (1 + s), s truncated normal at +-3 sigma, redrawn (on the
      // next counters) until they satisfy the triangle inequality; then the axes turned.
      const Eigen::Matrix3d I = Eigen::Map<const Eigen::Matrix3d>(nominal.data());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
      Eigen::Vector3d moments = eig.eigenvalues();
      for (int attempt = 0; attempt < 1000; ++attempt) {
        Eigen::Vector3d m;
        for (int i = 0; i < 3; ++i) m[i] = eig.eigenvalues()[i] * (1.0 + moments_sigma * TruncatedNormal(-3, 3, &d));
        const double sum = m.sum();
        if ((m.array() > 0).all() && (2 * m.maxCoeff() <= sum)) {
          moments = m;
          break;
        }
      }
      const double angle = rotation_sigma * d.Normal();
      const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, UniformDirection(&d)).toRotationMatrix();
      const Eigen::Matrix3d V = R * eig.eigenvectors();
      Eigen::Matrix3d out = V * moments.asDiagonal() * V.transpose();
      out = 0.5 * (out + out.transpose());
      return Eigen::Map<const Eigen::VectorXd>(out.data(), 9);
    }
    default:
      break;
  }
  auto draw = [this, &d]() {
    switch (kind) {
      case Kind::kUniform: return low + (high - low) * d.Uniform();
      case Kind::kNormal: return mean + sigma * d.Normal();
      case Kind::kTruncatedNormal: return mean + sigma * TruncatedNormal((low - mean) / sigma, (high - mean) / sigma, &d);
      case Kind::kLogNormal: return std::exp(mean + sigma * d.Normal());
      case Kind::kChoice:
        return choices[std::min<std::size_t>(choices.size() - 1, static_cast<std::size_t>(d.Uniform() * choices.size()))];
      default: return 0.0;
    }
  };
  Eigen::VectorXd out = nominal;
  const double shared = per_component ? 0.0 : draw();
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    const double x = per_component ? draw() : shared;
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
    case Kind::kRotation: return fmt::format("rotation by a uniform random turn of up to {:g} deg", max_angle * deg);
    case Kind::kInertia:
      return fmt::format("inertia: principal moments x (1 + N(0, {:g})), principal axes turned by N(0, {:g} deg)", moments_sigma,
                         rotation_sigma * deg);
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

Dispersion ReadDispersion(TomlReader& t, const std::string& dimension, int size) {
  Dispersion d;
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
    const auto& allowed = Units().at(dimension);
    if (unit.empty()) t.Fail("unit", "missing: say the unit of the " + dimension + " values (one of: " +
                                         [&] { std::string s; for (auto& [k, v] : allowed) s += (s.empty() ? "" : ", ") + k; return s; }() + ")");
    const auto it = allowed.find(unit);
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
