// URDF robots: the paper robot exported and read back (its parameters bit for bit; a random robot's
// to a stated bound; both robots' kinematics and momentum maps), a hand-written URDF against
// transforms composed here from the numbers written into it, the shipped paper.urdf, and malformed
// files rejected with a message that names the file and the element.
#include "robot/urdf_file.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include "common/builtin_files.h"
#include "common/input_error.h"
#include "robot/kinematics.h"
#include "robot/momentum.h"
#include "robot/robot_file.h"
#include "support/agreement.h"
#include "support/input_error_matcher.h"
#include "support/random_state.h"

namespace dasr {
namespace {

using testing::Regime;

constexpr double kTolKinematics = 1e-12;  // relative: the brief's bound for a round trip and for the hand-written URDF
constexpr int kStates = 20;
// A random robot's parameters after export and import, in units in the last place of each entry's
// own scale (the largest magnitude of its vector or matrix): b_i is read back as (a_i + b_i) - a_i,
// the mount angle through URDF's rpy -> quaternion, the base inertia as (I - sum J u u^T) + sum J u u^T
// and the initial attitude through Euler angles in degrees.
constexpr double kTolRandomRoundTripUlps = 16.0;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---------------------------------------------------------------------------------------------------
// Comparing parameters: every double, in ulps of the scale of the vector or matrix it belongs to.

class ParamsDistance {
 public:
  void Scalar(const std::string& what, double a, double b) { Add(what, a, b, std::abs(b)); }
  template <typename M>
  void Block(const std::string& what, const M& a, const M& b) {
    ASSERT_EQ(a.size(), b.size()) << what;
    const double scale = b.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < a.size(); ++i) Add(fmt::format("{}[{}]", what, i), a.data()[i], b.data()[i], scale);
  }
  double worst_ulps() const { return worst_; }
  int differing() const { return differing_; }
  const std::string& where() const { return where_; }

 private:
  void Add(const std::string& what, double a, double b, double scale) {
    if (a == b) return;
    ++differing_;
    const double ulp = scale > 0.0 ? std::nextafter(scale, std::numeric_limits<double>::infinity()) - scale
                                   : std::numeric_limits<double>::denorm_min();
    const double ulps = std::abs(a - b) / ulp;
    if (!(ulps <= worst_)) {
      worst_ = ulps;
      where_ = fmt::format("{}: {} vs {}", what, a, b);
    }
  }
  double worst_ = 0.0;
  int differing_ = 0;
  std::string where_;
};

ParamsDistance Distance(const RobotParams& a, const RobotParams& b) {
  ParamsDistance d;
  EXPECT_EQ(a.name, b.name);
  d.Scalar("base_mass", a.base_mass, b.base_mass);
  d.Block("base_inertia", a.base_inertia, b.base_inertia);
  for (const auto& [arm, x, y] : {std::tuple{"mission_arm", &a.mission_arm, &b.mission_arm},
                                  std::tuple{"balance_arm", &a.balance_arm, &b.balance_arm}}) {
    d.Scalar(fmt::format("{}.mount_angle", arm), x->mount_angle, y->mount_angle);
    d.Block(fmt::format("{}.b0", arm), x->b0, y->b0);
    EXPECT_EQ(x->links.size(), y->links.size()) << arm;
    for (std::size_t i = 0; i < std::min(x->links.size(), y->links.size()); ++i) {
      const LinkParams &l = x->links[i], &m = y->links[i];
      const std::string name = fmt::format("{}.links[{}]", arm, i);
      d.Scalar(name + ".mass", l.mass, m.mass);
      d.Block(name + ".inertia", l.inertia, m.inertia);
      d.Block(name + ".axis", l.axis, m.axis);
      d.Block(name + ".a", l.a, m.a);
      d.Block(name + ".b", l.b, m.b);
    }
  }
  EXPECT_EQ(a.wheels.size(), b.wheels.size());
  for (std::size_t k = 0; k < std::min(a.wheels.size(), b.wheels.size()); ++k) {
    d.Block(fmt::format("wheels[{}].axis", k), a.wheels[k].axis, b.wheels[k].axis);
    d.Scalar(fmt::format("wheels[{}].spin_inertia", k), a.wheels[k].spin_inertia, b.wheels[k].spin_inertia);
  }
  const InitialStateParams &s = a.initial_state, &t = b.initial_state;
  d.Block("initial_state.p_NC0", s.p_NC0, t.p_NC0);
  // q and -q are the same attitude: compare with the sign that makes them nearest.
  const Eigen::Vector4d q = s.q_NB.coeffs().dot(t.q_NB.coeffs()) < 0.0 ? Eigen::Vector4d(-s.q_NB.coeffs()) : s.q_NB.coeffs();
  d.Block("initial_state.q_NB", q, Eigen::Vector4d(t.q_NB.coeffs()));
  d.Block("initial_state.theta_a", s.theta_a, t.theta_a);
  d.Block("initial_state.theta_b", s.theta_b, t.theta_b);
  return d;
}

Robot RoundTrip(const Robot& robot) {
  return ParseUrdfRobot(RobotUrdf(robot), RobotUrdfSidecar(robot, "robot.urdf"), "robot.urdf", "robot.dasr.toml");
}

double RelativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).norm() / std::max(1.0, expected.norm());
}

// Both robots' kinematics, momentum maps and momenta at random states and velocities agree.
void ExpectSameKinematics(const Robot& a, const Robot& b, const std::string& what, std::uint64_t seed) {
  testing::Agreement agreement(what + ": kinematics and momentum after the round trip", kTolKinematics);
  std::mt19937_64 rng(seed);
  Kinematics ka(a), kb(b);
  for (int trial = 0; trial < kStates; ++trial) {
    const RobotState state = testing::RandomState(a, Regime::kRandom, rng);
    ComputeKinematics(a, state, &ka);
    ComputeKinematics(b, state, &kb);
    const std::vector<std::pair<const char*, std::pair<Eigen::MatrixXd, Eigen::MatrixXd>>> pairs = {
        {"p_NE", {ka.p_NE, kb.p_NE}}, {"R_NE", {ka.R_NE, kb.R_NE}}, {"Jm", {ka.Jm, kb.Jm}}, {"J0", {ka.J0, kb.J0}},
        {"H0", {ka.H0, kb.H0}},       {"Ha", {ka.Ha, kb.Ha}},       {"Hb", {ka.Hb, kb.Hb}}, {"Hw", {ka.Hw, kb.Hw}}};
    for (const auto& [name, ab] : pairs) {
      EXPECT_LE(agreement(RelativeError(ab.first, ab.second)), kTolKinematics) << name << " at state " << trial << "\n"
                                                                             << ab.first << "\nvs\n" << ab.second;
    }
    const RobotVelocity velocity = testing::RandomVelocity(a, rng);
    const Vector6d F = MomentumFromMap(ka, velocity);
    EXPECT_LE(agreement(RelativeError(F, MomentumFromMap(kb, velocity))), kTolKinematics) << trial;
    EXPECT_LE(agreement(RelativeError(F, MomentumBodyByBody(b, kb, velocity))), kTolKinematics) << trial;
  }
}

// ---------------------------------------------------------------------------------------------------
// Round trips.

TEST(UrdfRoundTrip, PaperRobotComesBackBitForBit) {
  const Robot paper = DefaultRobot();
  const Robot back = RoundTrip(paper);
  const ParamsDistance d = Distance(back.params(), paper.params());
  EXPECT_EQ(d.differing(), 0) << "worst " << d.worst_ulps() << " ulps at " << d.where();
  EXPECT_EQ(back.total_mass(), paper.total_mass());
  ExpectSameKinematics(back, paper, "paper robot", 11);
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

// An inertia about its centre of mass: principal moments in [0.5, 1] * scale (the triangle holds),
// turned at random.
Eigen::Matrix3d RandomInertia(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> half(0.5, 1.0), angle(-std::numbers::pi, std::numbers::pi);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle(rng), RandomUnit(rng)).toRotationMatrix();
  const Eigen::Matrix3d I = R * Eigen::Vector3d(half(rng), half(rng), half(rng)).asDiagonal() * R.transpose() * scale;
  return 0.5 * (I + I.transpose());
}

// The paper robot with every geometric and inertial parameter drawn at random.
Robot RandomRobot(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(1.0, 10.0);
  RobotParams p = DefaultRobot().params();
  p.name = "random & <odd> \"name\"";
  for (ArmParams* arm : {&p.mission_arm, &p.balance_arm}) {
    arm->mount_angle = std::numbers::pi * unit(rng);
    arm->b0 = 0.5 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    for (LinkParams& link : arm->links) {
      link.mass = positive(rng);
      link.inertia = RandomInertia(rng, 0.1);
      link.axis = RandomUnit(rng);
      link.a = 0.3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      link.b = 0.3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    }
  }
  if (std::uniform_int_distribution<int>(0, 2)(rng) == 0) p.wheels.clear();  // wheels = []
  for (WheelParams& wheel : p.wheels) {
    wheel.axis = RandomUnit(rng);
    wheel.spin_inertia = 0.5 + std::abs(unit(rng));
  }
  p.base_inertia = RandomInertia(rng, 30.0);
  p.initial_state.q_NB = Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized());
  p.initial_state.p_NC0 = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  for (Eigen::Index i = 0; i < p.initial_state.theta_a.size(); ++i) p.initial_state.theta_a[i] = 3.0 * unit(rng);
  return Robot(std::move(p));
}

TEST(UrdfRoundTrip, RandomRobotComesBackWithinAFewUlps) {
  std::mt19937_64 rng(2024);
  double worst = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Robot robot = RandomRobot(rng);
    const Robot back = RoundTrip(robot);
    const ParamsDistance d = Distance(back.params(), robot.params());
    EXPECT_LE(d.worst_ulps(), kTolRandomRoundTripUlps) << "at " << d.where();
    worst = std::max(worst, d.worst_ulps());
    ExpectSameKinematics(back, robot, fmt::format("random robot {}", trial), 100 + trial);
  }
  std::printf("random robots' parameters after the round trip: worst %.1f ulps (bound %.0f)\n", worst, kTolRandomRoundTripUlps);
}

TEST(UrdfRoundTrip, SidecarNameOverridesTheUrdfRobotName) {
  const Robot paper = DefaultRobot();
  const Robot named = ParseUrdfRobot(RobotUrdf(paper), "name = \"renamed\"\n" + RobotUrdfSidecar(paper, "p.urdf"), "p.urdf",
                                     "p.dasr.toml");
  EXPECT_EQ(named.name(), "renamed");
  EXPECT_EQ(RoundTrip(paper).name(), "paper");
}

// ---------------------------------------------------------------------------------------------------
// An independent check: a hand-written URDF (turned joint origins and inertial frames, a massive
// link fixed to the base and one fixed to an arm link, a wheel off the base's centre, a turned
// balance-arm mount, a tool frame on a fixed joint), its poses and momentum composed here.

struct TestLink {
  std::string name;
  double mass = 0.0;  // 0 and no inertia: no <inertial>
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct TestJoint {
  std::string name, type, parent, child;
  Eigen::Vector3d xyz, rpy, axis = Eigen::Vector3d::UnitX();
};

// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d Rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d Sym(double xx, double yy, double zz, double xy, double xz, double yz) {
  Eigen::Matrix3d I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}

std::string V(const Eigen::Vector3d& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }

struct HandRobot {
  std::vector<TestLink> links;
  std::vector<TestJoint> joints;  // parents before children

  HandRobot() {
    using V3 = Eigen::Vector3d;
    links = {
        {"bus", 250.0, V3(0.05, -0.02, 0.03), V3(0.1, -0.2, 0.3), Sym(20, 25, 30, 0.5, -0.3, 0.2)},
        {"battery", 40.0, V3(0.02, 0.01, -0.03), V3(0.3, 0.1, 0.2), Sym(0.8, 0.6, 0.5, 0.01, 0.02, -0.01)},
        {"rotor", 3.0, V3(0, 0, 0.02), V3(0, 0, 0.9), Sym(0.01, 0.01, 0.018, 0, 0, 0)},  // symmetric about its axis z
        {"l1", 5.0, V3(0.01, 0.02, 0.1), V3(0.2, 0.1, -0.1), Sym(0.1, 0.12, 0.05, 0.001, 0.002, -0.001)},
        {"l2", 4.0, V3(0.2, 0.01, -0.02), V3(-0.1, 0.3, 0.2), Sym(0.02, 0.3, 0.3, 0.001, 0, 0.002)},
        {"payload", 2.0, V3(0, 0, 0.03), V3(0.1, 0, 0), Sym(0.01, 0.012, 0.008, 0, 0, 0)},
        {"l3", 3.0, V3(0.15, 0.02, 0.01), V3(0.2, 0.2, 0.2), Sym(0.01, 0.1, 0.1, 0, 0.001, 0)},
        {"tool", 0.0},
        {"shoulder", 0.0},
        {"m1", 4.0, V3(0.1, 0, 0), V3(0, 0, 0.3), Sym(0.02, 0.2, 0.2, 0, 0, 0)},
        {"m2", 3.0, V3(0.2, 0, 0), V3(0, 0, 0), Sym(0.01, 0.15, 0.15, 0, 0, 0)},
    };
    joints = {
        {"battery_mount", "fixed", "bus", "battery", V3(-0.3, 0.2, -0.1), V3(0.5, 0.2, -0.4)},
        {"rw", "continuous", "bus", "rotor", V3(0.1, 0.15, -0.2), V3(0.4, -0.3, 0.6), V3(0, 0, 1)},
        {"s1", "revolute", "bus", "l1", V3(0.6, 0.1, 0.4), V3(0, 0, 0.7), V3(0, 0, 1)},  // a pure turn about z: the mount angle
        {"s2", "continuous", "l1", "l2", V3(0.05, 0, 0.2), V3(0.4, -0.2, 0.1), V3(0, 1, 0)},
        {"payload_mount", "fixed", "l2", "payload", V3(0.25, 0.05, 0), V3(0, 0.5, 0)},
        {"s3", "revolute", "l2", "l3", V3(0.5, 0, 0.02), V3(-0.3, 0.5, 0.2), V3(0.6, 0.8, 0)},
        {"tool_mount", "fixed", "l3", "tool", V3(0.3, 0.05, 0.02), V3::Zero()},  // rpy below: parallel to M at zero angles
        {"k_mount", "fixed", "bus", "shoulder", V3(-0.5, 0, 0.3), V3(0.2, 0.1, 3.0)},  // not about z: C_1 carries it
        {"k1", "continuous", "shoulder", "m1", V3(0.1, 0, 0.05), V3(0, 0.3, 0), V3(1, 0, 0)},
        {"k2", "revolute", "m1", "m2", V3(0.3, 0, 0), V3(0, 0, -0.4), V3(0, 0, 1)},
    };
    // The tool frame turned back onto L_3 = M: R_tool = (R_s2 R_s3)^T, as rpy.
    const Eigen::Matrix3d back = (Rpy(Joint("s2").rpy) * Rpy(Joint("s3").rpy)).transpose();
    const Eigen::Vector3d ypr = back.eulerAngles(2, 1, 0);
    Joint("tool_mount").rpy = Eigen::Vector3d(ypr[2], ypr[1], ypr[0]);
  }

  TestJoint& Joint(const std::string& name) {
    for (TestJoint& j : joints) {
      if (j.name == name) return j;
    }
    throw std::logic_error(name);
  }
  const TestLink& Link(const std::string& name) const {
    for (const TestLink& l : links) {
      if (l.name == name) return l;
    }
    throw std::logic_error(name);
  }

  std::string Urdf() const {
    std::string text = "<?xml version=\"1.0\"?>\n<robot name=\"hand\">\n";
    for (const TestLink& l : links) {
      if (l.mass == 0.0) {
        text += fmt::format("  <link name=\"{}\"/>\n", l.name);
        continue;
      }
      const Eigen::Matrix3d& I = l.inertia;
      text += fmt::format(
          "  <link name=\"{}\">\n    <inertial>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      <mass value=\"{:.17g}\"/>\n"
          "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n  </link>\n",
          l.name, V(l.xyz), V(l.rpy), l.mass, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2));
    }
    for (const TestJoint& j : joints) {
      text += fmt::format("  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n"
                          "    <origin xyz=\"{}\" rpy=\"{}\"/>\n",
                          j.name, j.type, j.parent, j.child, V(j.xyz), V(j.rpy));
      if (j.type != "fixed") text += fmt::format("    <axis xyz=\"{}\"/>\n", V(j.axis));
      if (j.type == "revolute") text += "    <limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"1\"/>\n";
      text += "  </joint>\n";
    }
    return text + "</robot>\n";
  }

  static std::string Sidecar() {
    return "base_link = \"bus\"\nwheels = [\"rw\"]\n[mission_arm]\nend_link = \"tool\"\n[balance_arm]\nend_link = \"m2\"\n"
           "[initial_state]\nbase_position_m = [0.0, 0.0, 0.0]\nbase_attitude_euler_deg = [0.0, 0.0, 0.0]\n"
           "mission_arm_joints_rad = [0.0, 0.0, 0.0]\nbalance_arm_joints_rad = [0.0, 0.0]\n";
  }

  // World poses of every link frame with the root link at `root`, and each moving joint's world axis
  // and point, for joint angles `q`.
  struct Poses {
    std::map<std::string, Eigen::Isometry3d> link;
    std::map<std::string, std::pair<Eigen::Vector3d, Eigen::Vector3d>> joint;  // axis, point
    std::map<std::string, std::vector<std::string>> moving_ancestors;            // link -> joints
  };
  Poses Compose(const Eigen::Isometry3d& root, const std::map<std::string, double>& q) const {
    Poses out;
    out.link["bus"] = root;
    for (const TestJoint& j : joints) {
      Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
      origin.translation() = j.xyz;
      origin.linear() = Rpy(j.rpy);
      Eigen::Isometry3d T = out.link.at(j.parent) * origin;
      out.moving_ancestors[j.child] = out.moving_ancestors[j.parent];
      if (j.type != "fixed") {
        const Eigen::Vector3d u = j.axis.normalized();
        T.linear() = T.linear() * Eigen::AngleAxisd(q.at(j.name), u).toRotationMatrix();
        out.joint[j.name] = {T.linear() * u, T.translation()};
        out.moving_ancestors[j.child].push_back(j.name);
      }
      out.link[j.child] = T;
    }
    return out;
  }
  Eigen::Vector3d Com(const Poses& poses, const std::vector<std::string>& names) const {
    double m = 0.0;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    for (const std::string& name : names) {
      const TestLink& l = Link(name);
      m += l.mass;
      h += l.mass * (poses.link.at(name) * l.xyz);
    }
    return h / m;
  }
};

TEST(UrdfIndependent, PosesCentresOfMassAndMomentumMatchTransformsComposedFromTheFile) {
  const HandRobot hand;
  const std::string urdf = hand.Urdf();
  const Robot robot = ParseUrdfRobot(urdf, HandRobot::Sidecar(), "hand.urdf", "hand.dasr.toml");
  ASSERT_EQ(robot.num_joints(ArmId::kMission), 3);
  ASSERT_EQ(robot.num_joints(ArmId::kBalance), 2);
  ASSERT_EQ(robot.num_wheels(), 1);
  // The two ways a mount is read: a turn about z_B is the mount angle; any other turn is in C_1.
  EXPECT_NEAR(robot.params().mission_arm.mount_angle, 0.7, 1e-15);
  EXPECT_EQ(robot.params().balance_arm.mount_angle, 0.0);
  double total = 0.0;
  for (const TestLink& l : hand.links) total += l.mass;
  EXPECT_NEAR(robot.total_mass(), total, 1e-12 * total);

  // The base frame's origin C0 is the centre of mass of the bus, the battery and the rotor, found
  // with the bus at N's origin: bus = C0 - R_NB c0.
  std::map<std::string, double> q_zero = {{"rw", 0.0}, {"s1", 0.0}, {"s2", 0.0}, {"s3", 0.0}, {"k1", 0.0}, {"k2", 0.0}};
  const Eigen::Vector3d c0 = hand.Com(hand.Compose(Eigen::Isometry3d::Identity(), q_zero), {"bus", "battery", "rotor"});

  testing::Agreement pose_agreement("hand URDF: p_NE, R_NE, centres of mass", kTolKinematics);
  testing::Agreement momentum_agreement("hand URDF: momentum for random rates", kTolKinematics);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Kinematics kin(robot);
  for (int trial = 0; trial < kStates; ++trial) {
    const RobotState state = testing::RandomState(robot, Regime::kRandom, rng);
    std::map<std::string, double> q = {{"rw", 3.0 * unit(rng)},   {"s1", state.theta_a[0]}, {"s2", state.theta_a[1]},
                                       {"s3", state.theta_a[2]}, {"k1", state.theta_b[0]}, {"k2", state.theta_b[1]}};
    const Eigen::Matrix3d R_NB = state.q_NB.normalized().toRotationMatrix();
    Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
    root.linear() = R_NB;
    root.translation() = state.p_NC0 - R_NB * c0;
    const HandRobot::Poses poses = hand.Compose(root, q);
    ComputeKinematics(robot, state, &kin);

    const double scale = 1.0 + state.p_NC0.norm();
    EXPECT_LE(pose_agreement((kin.p_NE - poses.link.at("tool").translation()).norm() / scale), kTolKinematics) << trial;
    EXPECT_LE(pose_agreement((kin.R_NE - poses.link.at("tool").linear()).norm()), kTolKinematics) << trial;
    const std::vector<std::pair<int, std::vector<std::string>>> bodies = {
        {0, {"bus", "battery", "rotor"}},
        {robot.body_index(ArmId::kMission, 0), {"l1"}},
        {robot.body_index(ArmId::kMission, 1), {"l2", "payload"}},
        {robot.body_index(ArmId::kMission, 2), {"l3"}},
        {robot.body_index(ArmId::kBalance, 0), {"m1"}},
        {robot.body_index(ArmId::kBalance, 1), {"m2"}}};
    for (const auto& [body, names] : bodies) {
      EXPECT_LE(pose_agreement((kin.p_NCm[body] - hand.Com(poses, names)).norm() / scale), kTolKinematics)
          << names[0] << " at state " << trial;
    }

    // Momentum body by body from the composed poses: each link moves with the base twist (v0 at C0,
    // w0) plus its moving ancestors' joint rates.
    const RobotVelocity velocity = testing::RandomVelocity(robot, rng);
    const std::map<std::string, double> rate = {
        {"rw", velocity.wheel_speeds[0]},  {"s1", velocity.theta_dot_a[0]}, {"s2", velocity.theta_dot_a[1]},
        {"s3", velocity.theta_dot_a[2]},   {"k1", velocity.theta_dot_b[0]}, {"k2", velocity.theta_dot_b[1]}};
    const Eigen::Vector3d v0 = velocity.V0.head<3>(), w0 = velocity.V0.tail<3>();
    Eigen::Vector3d P = Eigen::Vector3d::Zero(), L = Eigen::Vector3d::Zero();
    for (const TestLink& l : hand.links) {
      if (l.mass == 0.0) continue;
      const Eigen::Isometry3d& T = poses.link.at(l.name);
      const Eigen::Vector3d c = T * l.xyz;
      const Eigen::Matrix3d R = T.linear() * Rpy(l.rpy);
      Eigen::Vector3d w = w0, v = v0 + w0.cross(c - state.p_NC0);
      for (const std::string& joint : poses.moving_ancestors.at(l.name)) {
        const auto& [z, p] = poses.joint.at(joint);
        w += rate.at(joint) * z;
        v += rate.at(joint) * z.cross(c - p);
      }
      P += l.mass * v;
      L += R * l.inertia * R.transpose() * w + l.mass * c.cross(v);
    }
    Vector6d F;
    F << P, L;
    EXPECT_LE(momentum_agreement(RelativeError(MomentumFromMap(kin, velocity), F)), kTolKinematics)
        << trial << "\n" << MomentumFromMap(kin, velocity).transpose() << "\nvs\n" << F.transpose();
  }
}

TEST(UrdfIndependent, ExportOfTheHandRobotReadsBackToTheSameKinematics) {
  const HandRobot hand;
  const Robot robot = ParseUrdfRobot(hand.Urdf(), HandRobot::Sidecar(), "hand.urdf", "hand.dasr.toml");
  const Robot back = RoundTrip(robot);
  const ParamsDistance d = Distance(back.params(), robot.params());
  EXPECT_LE(d.worst_ulps(), kTolRandomRoundTripUlps) << "at " << d.where();
  ExpectSameKinematics(back, robot, "hand robot", 3);
}

// ---------------------------------------------------------------------------------------------------
// The shipped files.

TEST(UrdfShipped, PaperUrdfIsTheExportOfPaperTomlAndLoadsToTheSameRobot) {
  const Robot paper = DefaultRobot();
  const std::string folder = std::string(DASR_SOURCE_DIR) + "/campaigns/robots/";
  // Regenerate after a change of paper.toml or of the exporter: DASR_WRITE_SHIPPED_URDF=1 urdf_file_test.
  if (std::getenv("DASR_WRITE_SHIPPED_URDF") != nullptr) WriteRobotUrdf(paper, folder + "paper.urdf");
  const std::string hint = " (regenerate with DASR_WRITE_SHIPPED_URDF=1 urdf_file_test, then rebuild)";
  EXPECT_EQ(ReadAll(folder + "paper.urdf"), RobotUrdf(paper)) << hint;
  EXPECT_EQ(ReadAll(folder + "paper.dasr.toml"), RobotUrdfSidecar(paper, "paper.urdf")) << hint;
  EXPECT_EQ(ReadSource("builtin:campaigns/robots/paper.urdf"), RobotUrdf(paper)) << hint;
  EXPECT_EQ(ReadSource("builtin:campaigns/robots/paper.dasr.toml"), RobotUrdfSidecar(paper, "paper.urdf")) << hint;

  std::vector<std::string> texts = {"earlier"};
  const Robot shipped = LoadRobotSource("builtin:campaigns/robots/paper.urdf", &texts);
  ASSERT_EQ(texts.size(), 3u);
  EXPECT_EQ(texts[1], ReadSource("builtin:campaigns/robots/paper.urdf"));
  EXPECT_EQ(texts[2], ReadSource("builtin:campaigns/robots/paper.dasr.toml"));
  const ParamsDistance d = Distance(shipped.params(), paper.params());
  EXPECT_EQ(d.differing(), 0) << d.where();
  for (const std::string& source : {folder + "paper.urdf", std::string("builtin:campaigns/robots/paper.urdf")}) {
    EXPECT_EQ(Distance(LoadRobotFile(source).params(), paper.params()).differing(), 0) << source;
  }
  // A TOML robot's text is what LoadRobotSource appends for it.
  texts.clear();
  LoadRobotSource(kDefaultRobotSource, &texts);
  EXPECT_EQ(texts, std::vector<std::string>{DefaultRobotText()});
}

TEST(UrdfShipped, SidecarPathOf) {
  EXPECT_EQ(SidecarPathOf("robots/model.urdf"), "robots/model.dasr.toml");
  EXPECT_EQ(SidecarPathOf("builtin:campaigns/robots/paper.urdf"), "builtin:campaigns/robots/paper.dasr.toml");
}

TEST(UrdfWrite, WritesBothFilesWholeAndReadsBack) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "dasr_urdf_write_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const std::string path = (folder / "robot.urdf").string();
  const Robot paper = DefaultRobot();
  WriteRobotUrdf(paper, path);
  WriteRobotUrdf(paper, path);  // over existing files
  EXPECT_EQ(ReadAll(path), RobotUrdf(paper));
  EXPECT_EQ(ReadAll((folder / "robot.dasr.toml").string()), RobotUrdfSidecar(paper, "robot.urdf"));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) files += entry.is_regular_file();
  EXPECT_EQ(files, 2) << "a temporary file was left behind";
  EXPECT_EQ(Distance(LoadRobotFile(path).params(), paper.params()).differing(), 0);
  std::filesystem::remove_all(folder);
}

TEST(UrdfWrite, AnUnwritableFolderOrANameWithoutUrdfIsAnInputError) {
  const Robot paper = DefaultRobot();
  testing::ExpectInputError([&] { WriteRobotUrdf(paper, "/nonexistent_dasr_folder/robot.urdf"); }, "unwritable",
                            "/nonexistent_dasr_folder/robot.urdf", {"cannot write"});
  const std::string toml = (std::filesystem::temp_directory_path() / "dasr_robot.toml").string();
  testing::ExpectInputError([&] { WriteRobotUrdf(paper, toml); }, "not .urdf", toml, {".urdf"});
  EXPECT_FALSE(std::filesystem::exists(toml));
}

// ---------------------------------------------------------------------------------------------------
// Malformed files: the paper robot's export with one edit, to the URDF or to the sidecar, written
// to disk and loaded through LoadRobotFile as a user's files would be.

struct BadUrdfCase {
  std::string name;
  bool edit_sidecar;  // the edit is to the sidecar (else to the URDF)
  std::string from, to;
  bool names_sidecar;  // the message names the sidecar (else the URDF)
  std::vector<std::string> expected;
};
void PrintTo(const BadUrdfCase& c, std::ostream* os) { *os << c.name; }

class BadUrdfTest : public ::testing::TestWithParam<BadUrdfCase> {};

TEST_P(BadUrdfTest, IsRejectedNamingTheFileAndTheElement) {
  const BadUrdfCase& c = GetParam();
  const std::string urdf_path = (std::filesystem::temp_directory_path() / ("dasr_bad_urdf_" + c.name + ".urdf")).string();
  const std::string sidecar_path = SidecarPathOf(urdf_path);
  const Robot paper = DefaultRobot();
  std::string urdf = RobotUrdf(paper), sidecar = RobotUrdfSidecar(paper, "robot.urdf");
  const testing::MalformedCase edit{c.name, c.from, c.to, c.expected};
  (c.edit_sidecar ? sidecar : urdf) = testing::EditOnce(c.edit_sidecar ? sidecar : urdf, edit);
  std::ofstream(urdf_path) << urdf;
  std::ofstream(sidecar_path) << sidecar;
  testing::ExpectInputError([&] { LoadRobotFile(urdf_path); }, c.name, c.names_sidecar ? sidecar_path : urdf_path, c.expected);
  std::filesystem::remove(urdf_path);
  std::filesystem::remove(sidecar_path);
}

const char kA4Inertia[] = "<inertia ixx=\"0.24979999999999999\"";
const char kA2Joint[] = "<child link=\"a2\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>";
const char kEndJoint[] = "<child link=\"a_ee\"/>\n    <origin xyz=\"0 0 0.10000000000000001\" rpy=\"0 0 0\"/>";
const char kW1Joint[] = "<parent link=\"base\"/>\n    <child link=\"w1\"/>";

INSTANTIATE_TEST_SUITE_P(
    Malformed, BadUrdfTest,
    ::testing::Values(
        // The sidecar.
        BadUrdfCase{"unknown_sidecar_key", true, "base_link = \"base\"\n", "base_link = \"base\"\ncolour = \"red\"\n", true,
                    {"colour", "unknown key", "red"}},
        BadUrdfCase{"unknown_arm_key", true, "end_link = \"b_ee\"\n", "end_link = \"b_ee\"\nreach_m = 2.0\n", true,
                    {"balance_arm.reach_m", "unknown key"}},
        BadUrdfCase{"missing_sidecar_key", true, "wheels = [\"w1\", \"w2\", \"w3\"]\n", "", true, {"wheels", "missing required key"}},
        BadUrdfCase{"sidecar_not_toml", true, "base_link = \"base\"", "base_link = \"base", true, {"not valid TOML"}},
        BadUrdfCase{"end_link_not_found", true, "end_link = \"a_ee\"", "end_link = \"a_tool\"", true,
                    {"mission_arm.end_link", "no link", "a_tool"}},
        BadUrdfCase{"base_link_not_found", true, "base_link = \"base\"", "base_link = \"bus\"", true, {"base_link", "no link", "bus"}},
        BadUrdfCase{"base_link_not_root", true, "base_link = \"base\"", "base_link = \"a_mount\"", true,
                    {"base_link", "root", "'base'", "a_mount"}},
        BadUrdfCase{"arm_without_joints", true, "end_link = \"b_ee\"", "end_link = \"b_mount\"", true,
                    {"balance_arm.end_link", "no revolute or continuous joint", "b_mount"}},
        BadUrdfCase{"wheel_not_found", true, "\"w3\"]", "\"w4\"]", true, {"wheels", "no joint 'w4'"}},
        BadUrdfCase{"wheel_on_an_arm", true, "\"w3\"]", "\"a6\"]", true, {"wheels", "'a6'", "arm's chain"}},
        BadUrdfCase{"joint_count_mismatch", true, "balance_arm_joints_rad = [0.0, 0.8, -1.6]", "balance_arm_joints_rad = [0.0, 0.8]",
                    true, {"initial_state.balance_arm_joints_rad", "expected 3 numbers"}},
        // The tree.
        BadUrdfCase{"arms_share_joints", true, "end_link = \"b_ee\"", "end_link = \"a3\"", false, {"joint 'a1'", "both arms"}},
        BadUrdfCase{"moving_joint_neither_arm_nor_wheel", true, "wheels = [\"w1\", \"w2\", \"w3\"]", "wheels = [\"w1\", \"w2\"]",
                    false, {"joint 'w3'", "continuous", "neither arm", "wheels"}},
        BadUrdfCase{"floating_joint_off_the_arms", false, "</robot>",
                    "  <link name=\"debris\"/>\n  <joint name=\"tether\" type=\"floating\">\n    <parent link=\"a_mount\"/>\n"
                    "    <child link=\"debris\"/>\n  </joint>\n</robot>",
                    false, {"joint 'tether'", "floating", "neither arm"}},
        BadUrdfCase{"link_with_two_parents", false, "</robot>",
                    "  <joint name=\"brace\" type=\"fixed\">\n    <parent link=\"base\"/>\n    <child link=\"a2\"/>\n  </joint>\n</robot>",
                    false, {"joint '", "also the child of joint", "a URDF is a tree"}},
        BadUrdfCase{"loop_of_links", false, "</robot>",
                    "  <link name=\"x\"/>\n  <link name=\"y\"/>\n  <joint name=\"xy\" type=\"fixed\">\n    <parent link=\"x\"/>\n"
                    "    <child link=\"y\"/>\n  </joint>\n  <joint name=\"yx\" type=\"fixed\">\n    <parent link=\"y\"/>\n"
                    "    <child link=\"x\"/>\n  </joint>\n</robot>",
                    false, {"link '", "not reached from the root link 'base'", "a URDF is a tree"}},
        BadUrdfCase{"prismatic_joint_in_an_arm", false, "<joint name=\"a3\" type=\"continuous\">",
                    "<joint name=\"a3\" type=\"prismatic\">\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>", false,
                    {"joint 'a3'", "prismatic", "mission arm", "revolute or continuous"}},
        BadUrdfCase{"wheel_off_the_base", false, kW1Joint, "<parent link=\"a1\"/>\n    <child link=\"w1\"/>", false,
                    {"joint 'w1'", "hang on the base", "'a1'"}},
        BadUrdfCase{"rotated_end_effector", false, kEndJoint,
                    "<child link=\"a_ee\"/>\n    <origin xyz=\"0 0 0.10000000000000001\" rpy=\"0 0 0.5\"/>", false,
                    {"link 'a_ee'", "turned 0.5", "end_link", "L_n"}},
        BadUrdfCase{"not_urdf", false, "<robot name=", "<robt name=", false, {"not a valid URDF", "urdfdom: "}},
        BadUrdfCase{"not_xml", false, "<link name=\"a_mount\"/>", "<link name=\"a_mount\">", false, {"not a valid URDF"}},
        // The numbers.
        BadUrdfCase{"not_positive_definite", false, kA4Inertia, "<inertia ixx=\"-0.2498\"", false,
                    {"link 'a4' <inertial>", "not positive definite", "principal moments", "-0.2498"}},
        BadUrdfCase{"triangle_inequality", false, "<inertia ixx=\"0.033000000000000002\"", "<inertia ixx=\"0.053\"", false,
                    {"link 'a5' <inertial>", "triangle inequality", "0.053"}},
        BadUrdfCase{"negative_mass", false, "<mass value=\"3\"/>", "<mass value=\"-3\"/>", false,
                    {"link 'a5' <inertial>", "mass", ">= 0", "-3"}},
        BadUrdfCase{"zero_link_mass", false, "<mass value=\"2\"/>", "<mass value=\"0\"/>", false,
                    {"link 'a6' <inertial>", "mass must be > 0", "got 0"}},
        BadUrdfCase{"huge_mass", false, "<mass value=\"400\"/>", "<mass value=\"4e12\"/>", false,
                    {"link 'base' <inertial>", "at most 1000000000 kg"}},
        // urdfdom logs a bad number in a link but returns the model, the link part-read: still rejected.
        BadUrdfCase{"nan_inertia", false, "<inertia ixx=\"0.051499999999999997\"", "<inertia ixx=\"nan\"", false,
                    {"not a valid URDF", "ixx", "[a6]"}},
        BadUrdfCase{"unreadable_mass", false, "<mass value=\"400\"/>", "<mass value=\"4OO\"/>", false,
                    {"not a valid URDF", "mass", "[base]"}},
        BadUrdfCase{"zero_length_axis", false, kA2Joint,
                    "<child link=\"a2\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 0\"/>", false,
                    {"joint 'a2'", "<axis>", "non-zero length"}},
        BadUrdfCase{"unbalanced_wheel", false, "<link name=\"w2\">\n    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"0\"/>",
                    "<link name=\"w2\">\n    <inertial>\n      <origin xyz=\"0.01 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"5\"/>", false,
                    {"joint 'w2'", "0.01 m off its axis", "balanced"}},
        BadUrdfCase{"wheel_without_spin_inertia", false, "<inertia ixx=\"1.5\"", "<inertia ixx=\"0\"", false,
                    {"joint 'w1'", "spin inertia", "must be > 0"}},
        BadUrdfCase{"length_in_millimetres", false, "<origin xyz=\"0.40000000000000002 0 0.40000000000000002\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n  </joint>\n  <link name=\"a1\">",
                    "<origin xyz=\"4000 0 400\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n  </joint>\n  <link name=\"a1\">", false,
                    {"joint 'a1'", "at most 1000 m", "4000"}}),
    [](const ::testing::TestParamInfo<BadUrdfCase>& info) { return info.param.name; });

TEST(UrdfMalformed, MissingSidecarNamesBothFiles) {
  const std::string urdf_path = (std::filesystem::temp_directory_path() / "dasr_urdf_without_sidecar.urdf").string();
  std::ofstream(urdf_path) << RobotUrdf(DefaultRobot());
  std::filesystem::remove(SidecarPathOf(urdf_path));
  testing::ExpectInputError([&] { LoadRobotFile(urdf_path); }, "missing_sidecar", urdf_path,
                            {SidecarPathOf(urdf_path), "sidecar", "cannot open"});
  std::filesystem::remove(urdf_path);
}

TEST(UrdfMalformed, MissingUrdfIsAnInputError) {
  EXPECT_THROW(LoadRobotFile("/nonexistent/robot.urdf"), InputError);
}

}  // namespace
}  // namespace dasr
