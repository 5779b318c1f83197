#include "robot/urdf_file.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <vector>

#include "common/input_error.h"
#include "common/write_file.h"
#include "common/toml_reader.h"
#include "math/small_matrix.h"
#include "math/inertia.h"
#include "math/so3.h"
#include "robot/robot_file.h"

namespace dasr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxEndLinkTurn = 1e-12;  // [rad]: how far the mission end link may be turned from L_n
constexpr double kMaxWheelOffAxis = 1e-9;  // [m]: how far a wheel's centre of mass may be from its axis

// ---------------------------------------------------------------------------------------------------
// Frames. A rotation remembers whether it is exactly the identity (a URDF rpy of 0 0 0), so that
// products with it are skipped and numbers pass through unrounded: the paper robot round-trips
// bit for bit.

struct Turn {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  bool turned = false;  ///< R is not exactly the identity

  Eigen::Vector3d operator*(const Eigen::Vector3d& v) const { return turned ? Eigen::Vector3d(R * v) : v; }
  Turn operator*(const Turn& other) const {
    if (!turned) return other;
    if (!other.turned) return *this;
    return {R * other.R, true};
  }
  Turn Inverse() const { return {R.transpose(), turned}; }
  /// A tensor given in the turned frame, in the frame R maps into: R I R^T.
  Eigen::Matrix3d Of(const Eigen::Matrix3d& I) const { return turned ? Eigen::Matrix3d(R * I * R.transpose()) : I; }
};

// A child frame's pose in its parent frame: x_parent = R x_child + p.
struct Pose {
  Turn R;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  Eigen::Vector3d ToParent(const Eigen::Vector3d& x) const { return p + R * x; }
  Eigen::Vector3d ToChild(const Eigen::Vector3d& x) const { return R.Inverse() * (x - p); }
  /// The pose of `child` (given in this pose's child frame) in this pose's parent frame.
  Pose Then(const Pose& child) const { return {R * child.R, ToParent(child.p)}; }
};

Eigen::Vector3d FromUrdf(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Pose FromUrdf(const urdf::Pose& pose) {
  const urdf::Rotation& q = pose.rotation;  // unit quaternion (urdfdom normalises it)
  Pose out;
  out.p = FromUrdf(pose.position);
  out.R.turned = !(q.x == 0.0 && q.y == 0.0 && q.z == 0.0);
  if (out.R.turned) out.R.R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Mass properties and their checks.

// Mass [kg], centre of mass [m] and inertia about it [kg m^2] of a set of links, all in one frame.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// The parts as one rigid body (parallel axes). A body with one part of non-zero mass keeps that
// part's centre of mass exactly.
MassProperties Lump(const std::vector<MassProperties>& parts) {
  MassProperties out;
  int massive = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (const MassProperties& part : parts) {
    out.mass += part.mass;
    if (part.mass > 0.0) {
      if (massive++ == 0) out.com = part.com;
      first_moment += part.mass * part.com;
    }
  }
  if (massive > 1) out.com = first_moment / out.mass;
  for (const MassProperties& part : parts) {
    out.inertia += part.inertia;
    const Eigen::Vector3d r = part.com - out.com;
    if (part.mass > 0.0 && !r.isZero(0.0)) {
      out.inertia += part.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
  }
  return out;
}

std::string Show(double x) { return fmt::format("{}", x); }
std::string Show(const Eigen::Vector3d& v) { return fmt::format("({}, {}, {})", v.x(), v.y(), v.z()); }

std::string Quoted(const std::string& name) { return "'" + name + "'"; }
std::string LinkElement(const std::string& name) { return "link " + Quoted(name); }
std::string InertialElement(const std::string& name) { return "link " + Quoted(name) + " <inertial>"; }
std::string JointElement(const std::string& name) { return "joint " + Quoted(name); }

[[noreturn]] void Fail(const std::string& source, const std::string& element, const std::string& problem) {
  throw InputError(source + ": " + element + ": " + problem);
}

void CheckLength(const std::string& source, const std::string& element, const std::string& what, const Eigen::Vector3d& v) {
  if (!v.allFinite()) Fail(source, element, what + " must be finite (got " + Show(v) + ")");
  if (!(v.cwiseAbs().maxCoeff() <= kMaxRobotLength)) {
    Fail(source, element, what + " must be at most " + Show(kMaxRobotLength) + " m in every component (got " + Show(v) + ")");
  }
}

// The checks of TomlReader::Inertia and robot_file.cc on a body's inertia: bounded, then
// math/inertia.h's CheckInertia. `what` names it in messages.
void CheckBodyInertia(const std::string& source, const std::string& element, const std::string& what, const Eigen::Matrix3d& I) {
  if (!I.allFinite()) Fail(source, element, what + " must be finite");
  if (!(I.cwiseAbs().maxCoeff() <= kMaxRobotInertia)) {
    Fail(source, element, what + " must be at most " + Show(kMaxRobotInertia) + " kg m^2 in every entry");
  }
  Eigen::Vector3d l;
  const InertiaProblem problem = CheckInertia(I, &l);
  const std::string moments = "principal moments " + Show(l[0]) + ", " + Show(l[1]) + ", " + Show(l[2]);
  if (problem == InertiaProblem::kNotPositiveDefinite) Fail(source, element, what + " not positive definite (" + moments + ")");
  if (problem == InertiaProblem::kTriangleInequality) {
    Fail(source, element,
         what + " breaks the triangle inequality (" + moments + ": " + Show(l[0]) + " + " + Show(l[1]) + " < " + Show(l[2]) + ")");
  }
}

void CheckBodyMass(const std::string& source, const std::string& element, const std::string& what, double mass) {
  if (!(mass > 0.0)) Fail(source, element, what + " must be > 0 (got " + Show(mass) + ")");
  if (!(mass <= kMaxRobotMass)) Fail(source, element, what + " must be at most " + Show(kMaxRobotMass) + " kg (got " + Show(mass) + ")");
}

// One link's <inertial> in the frame of the body it belongs to (`in_body`: the link's pose there).
MassProperties LinkMass(const std::string& source, const urdf::Link& link, const Pose& in_body) {
  if (!link.inertial) return {};
  const urdf::Inertial& in = *link.inertial;
  const std::string element = InertialElement(link.name);
  if (!std::isfinite(in.mass) || in.mass < 0.0) Fail(source, element, "mass must be finite and >= 0 (got " + Show(in.mass) + ")");
  if (!(in.mass <= kMaxRobotMass)) Fail(source, element, "mass must be at most " + Show(kMaxRobotMass) + " kg (got " + Show(in.mass) + ")");
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) Fail(source, element, "inertia must be finite");
  if (!(I.cwiseAbs().maxCoeff() <= kMaxRobotInertia)) {
    Fail(source, element, "inertia must be at most " + Show(kMaxRobotInertia) + " kg m^2 in every entry");
  }
  const Pose origin = FromUrdf(in.origin);
  CheckLength(source, element, "<origin> xyz", origin.p);
  return {in.mass, in_body.ToParent(origin.p), (in_body.R * origin.R).Of(I)};
}

const char* TypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

bool Turns(const urdf::Joint& joint) { return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS; }

// A joint's axis, unit length.
Eigen::Vector3d Axis(const std::string& source, const urdf::Joint& joint) {
  const Eigen::Vector3d v = FromUrdf(joint.axis);
  if (!v.allFinite() || !(v.norm() > 1e-9)) Fail(source, JointElement(joint.name), "<axis> must have non-zero length (got " + Show(v) + ")");
  return v.norm() == 1.0 ? v : Eigen::Vector3d(v.normalized());
}

// ---------------------------------------------------------------------------------------------------
// The conversion.

// The body each link belongs to (0 the base, then the mission links, the balance links, the wheels)
// and its pose in that body's frame (the frame of the link its moving joint carries).
struct Member {
  int body = 0;
  Pose in_body;
};

class Converter {
 public:
  Converter(const urdf::ModelInterface& model, const std::string& urdf_source) : model_(model), source_(urdf_source) {}

  RobotParams Convert(TomlReader& sidecar) {
    CheckTree();
    TomlReader mission = sidecar.Table("mission_arm");
    TomlReader balance = sidecar.Table("balance_arm");
    RobotParams p;
    p.name = sidecar.Has("name") ? sidecar.String("name") : model_.getName();
    base_ = &RequireLink(sidecar, "base_link");
    if (model_.getRoot().get() != base_) {
      sidecar.Fail("base_link", "must be the root link of " + source_ + ", whose root is " + Quoted(model_.getRoot()->name));
    }
    const urdf::Link& mission_end = RequireLink(mission, "end_link");
    const urdf::Link& balance_end = RequireLink(balance, "end_link");
    mission.Finish();
    balance.Finish();
    const std::vector<const urdf::Joint*> mission_joints = Chain(mission, "the mission arm", mission_end);
    const std::vector<const urdf::Joint*> balance_joints = Chain(balance, "the balance arm", balance_end);
    const int na = static_cast<int>(mission_joints.size()), nb = static_cast<int>(balance_joints.size());
    for (int i = 0; i < na; ++i) body_of_joint_[mission_joints[i]->name] = 1 + i;
    for (int i = 0; i < nb; ++i) {
      const urdf::Joint& joint = *balance_joints[i];
      if (body_of_joint_.count(joint.name) != 0) {
        Fail(source_, JointElement(joint.name),
             "is on both arms' chains (end links " + Quoted(mission_end.name) + " and " + Quoted(balance_end.name) +
                 "); the arms must branch apart on the base");
      }
      body_of_joint_[joint.name] = 1 + na + i;
    }
    first_wheel_body_ = 1 + na + nb;
    const std::vector<const urdf::Joint*> wheel_joints = Wheels(sidecar);
    body_joint_.assign(1 + na + nb + wheel_joints.size(), nullptr);
    for (const urdf::Joint* joint : mission_joints) body_joint_[body_of_joint_[joint->name]] = joint;
    for (const urdf::Joint* joint : balance_joints) body_joint_[body_of_joint_[joint->name]] = joint;
    for (const urdf::Joint* joint : wheel_joints) body_joint_[body_of_joint_[joint->name]] = joint;
    AssignBodies();

    // The wheels, locked, are part of the base (ERRATA G6); spin adds only their spin inertia.
    std::vector<MassProperties> base_parts = parts_[0];
    for (std::size_t k = 0; k < wheel_joints.size(); ++k) {
      const urdf::Joint& joint = *wheel_joints[k];
      const Pose in_base = members_.at(joint.parent_link_name).in_body.Then(FromUrdf(joint.parent_to_joint_origin_transform));
      const MassProperties wheel = Lump(parts_[1 + na + nb + k]);
      const MassProperties wheel_B{wheel.mass, in_base.ToParent(wheel.com), in_base.R.Of(wheel.inertia)};
      const Eigen::Vector3d axis_J = Axis(source_, joint);
      const double off_axis = (wheel.com - wheel.com.dot(axis_J) * axis_J).norm();  // [m], in the joint frame
      if (wheel.mass > 0.0 && off_axis > kMaxWheelOffAxis) {
        Fail(source_, JointElement(joint.name), "the wheel's centre of mass (link " + Quoted(joint.child_link_name) + ") is " +
                                                    Show(off_axis) + " m off its axis; dasr's wheels are balanced (ERRATA G6)");
      }
      WheelParams w;
      w.axis = in_base.R * axis_J;
      w.spin_inertia = w.axis.dot(wheel_B.inertia * w.axis);
      const std::string what = "the wheel's spin inertia u^T I u (link " + Quoted(joint.child_link_name) + LumpedNote(1 + na + nb + k) + ")";
      if (!(w.spin_inertia > 0.0)) Fail(source_, JointElement(joint.name), what + " must be > 0 (got " + Show(w.spin_inertia) + ")");
      if (!(w.spin_inertia <= kMaxRobotInertia)) {
        Fail(source_, JointElement(joint.name), what + " must be at most " + Show(kMaxRobotInertia) + " kg m^2");
      }
      p.wheels.push_back(w);
      base_parts.push_back(wheel_B);
    }
    const MassProperties base = Lump(base_parts);
    const std::string base_note = wheel_joints.empty() ? LumpedNote(0) : LumpedNote(0) + " and the wheels locked";
    CheckBodyMass(source_, InertialElement(base_->name), "the base's mass" + base_note, base.mass);
    CheckBodyInertia(source_, InertialElement(base_->name), "the base's inertia" + base_note, base.inertia);
    p.base_mass = base.mass;
    p.base_inertia = base.inertia;  // about C0, in B (the base link's orientation)
    p.mission_arm = Arm(mission_joints, 1, base.com, &mission_end, /*mission=*/true);
    p.balance_arm = Arm(balance_joints, 1 + na, base.com, &balance_end, /*mission=*/false);
    return p;
  }

 private:
  const urdf::Link& RequireLink(TomlReader& table, const std::string& key) {
    const std::string name = table.String(key);
    const urdf::LinkConstSharedPtr link = model_.getLink(name);
    if (!link) table.Fail(key, "no link of that name in " + source_);
    return *link;
  }

  // urdfdom 3.0.1 accepts a link with two parent joints (the last one wins) and a loop that does not
  // reach the root: each link must be the child of exactly one joint, and every link reachable
  // from the root, before any walk up or down the tree.
  void CheckTree() const {
    for (const auto& [name, joint] : model_.joints_) {
      const urdf::LinkConstSharedPtr child = model_.getLink(joint->child_link_name);
      if (child && child->parent_joint.get() != joint.get()) {
        Fail(source_, JointElement(name), "its child " + LinkElement(child->name) + " is also the child of joint " +
                                              Quoted(child->parent_joint ? child->parent_joint->name : "") + "; a URDF is a tree");
      }
    }
    std::set<const urdf::Link*> reached;  // a set: the walk ends even on a tree the check above missed
    std::vector<const urdf::Link*> stack = {model_.getRoot().get()};
    while (!stack.empty()) {
      const urdf::Link* link = stack.back();
      stack.pop_back();
      if (!reached.insert(link).second) continue;
      for (const urdf::LinkSharedPtr& child : link->child_links) stack.push_back(child.get());
    }
    for (const auto& [name, link] : model_.links_) {
      if (reached.count(link.get()) == 0) {
        Fail(source_, LinkElement(name), "is not reached from the root link " + Quoted(model_.getRoot()->name) +
                                             " (a loop of joints?); a URDF is a tree");
      }
    }
  }

  // The moving joints from the base link out to `end`, checked: revolute or continuous, 1 to
  // kMaxArmJoints of them. Fixed joints between are composed in later.
  std::vector<const urdf::Joint*> Chain(TomlReader& table, const std::string& arm, const urdf::Link& end) {
    std::vector<const urdf::Joint*> chain;
    for (const urdf::Link* link = &end; link != base_;) {
      const urdf::Joint& joint = *link->parent_joint;  // every link but the root (the base) has one
      if (Turns(joint)) {
        chain.insert(chain.begin(), &joint);
      } else if (joint.type != urdf::Joint::FIXED) {
        Fail(source_, JointElement(joint.name),
             std::string("a ") + TypeName(joint.type) + " joint on " + arm + "'s chain from " + Quoted(base_->name) + " to " +
                 Quoted(end.name) + "; dasr's arm joints are revolute or continuous");
      }
      link = model_.getLink(joint.parent_link_name).get();
    }
    if (chain.empty()) {
      table.Fail("end_link", "no revolute or continuous joint between base_link " + Quoted(base_->name) + " and it in " + source_ +
                                 "; an arm needs at least one");
    }
    if (chain.size() > kMaxArmJoints) {
      table.Fail("end_link", "at most " + std::to_string(kMaxArmJoints) + " joints per arm, found " + std::to_string(chain.size()) +
                                 " between base_link " + Quoted(base_->name) + " and it in " + source_);
    }
    return chain;
  }

  // The sidecar's wheels: revolute or continuous joints on neither arm; bodies from first_wheel_body_.
  std::vector<const urdf::Joint*> Wheels(TomlReader& sidecar) {
    std::vector<const urdf::Joint*> wheels;
    for (const std::string& name : sidecar.StringArray("wheels")) {
      const urdf::JointConstSharedPtr joint = model_.getJoint(name);
      if (!joint) sidecar.Fail("wheels", "no joint " + Quoted(name) + " in " + source_);
      if (body_of_joint_.count(name) != 0) {
        const bool twice = body_of_joint_[name] >= first_wheel_body_;
        sidecar.Fail("wheels", "joint " + Quoted(name) + (twice ? " is named twice" : " is on an arm's chain, not a wheel"));
      }
      if (!Turns(*joint)) {
        Fail(source_, JointElement(name),
             std::string("a wheel (the sidecar's wheels) must be a revolute or continuous joint, not ") + TypeName(joint->type));
      }
      body_of_joint_[name] = first_wheel_body_ + static_cast<int>(wheels.size());
      wheels.push_back(joint.get());
    }
    if (wheels.size() > kMaxArmJoints) sidecar.Fail("wheels", "at most " + std::to_string(kMaxArmJoints) + " wheels");
    return wheels;
  }

  // Every link's body and pose in it, from the root out, and the bodies' mass parts: a moving joint
  // that is neither an arm's nor a wheel, and a wheel off the base, are errors.
  void AssignBodies() {
    parts_.assign(body_joint_.size(), {});
    link_names_.assign(body_joint_.size(), {});
    // Depth first with a stack of its own: a URDF's chain of links may be longer than the call stack.
    std::vector<std::pair<const urdf::Link*, Member>> stack = {{base_, Member{}}};
    while (!stack.empty()) {
      const auto [link, member] = stack.back();
      stack.pop_back();
      members_[link->name] = member;
      link_names_[member.body].push_back(link->name);
      if (link->inertial) parts_[member.body].push_back(LinkMass(source_, *link, member.in_body));
      for (auto joint = link->child_joints.rbegin(); joint != link->child_joints.rend(); ++joint) {
        stack.emplace_back(model_.getLink((*joint)->child_link_name).get(), Child(*link, member, **joint));
      }
    }
  }

  // The body and pose of `joint`'s child link, whose parent `link` is `member`.
  Member Child(const urdf::Link& link, const Member& member, const urdf::Joint& joint) const {
    const Pose origin = FromUrdf(joint.parent_to_joint_origin_transform);
    CheckLength(source_, JointElement(joint.name), "<origin> xyz", origin.p);
    if (joint.type == urdf::Joint::FIXED) return {member.body, member.in_body.Then(origin)};
    const auto role = body_of_joint_.find(joint.name);
    if (role == body_of_joint_.end()) {
      Fail(source_, JointElement(joint.name),
           std::string("a ") + TypeName(joint.type) + " joint on neither arm's chain (from base_link " + Quoted(base_->name) +
               " to the end links) nor among the sidecar's wheels; dasr models a base, two arms and reaction wheels");
    }
    if (role->second >= first_wheel_body_ && member.body != 0) {
      Fail(source_, JointElement(joint.name),
           "a wheel must hang on the base link (through fixed joints only), but its parent link " + Quoted(link.name) +
               " is moved by joint " + Quoted(body_joint_[member.body]->name));
    }
    return {role->second, Pose{}};
  }

  // " with 'x', 'y' lumped in" for a body of several links with mass, else "".
  std::string LumpedNote(int body) const {
    std::string others;
    const std::vector<std::string>& names = link_names_[body];
    for (std::size_t i = 1; i < names.size(); ++i) {
      const urdf::LinkConstSharedPtr link = model_.getLink(names[i]);
      const urdf::Inertial* in = link->inertial.get();
      if (in != nullptr && (in->mass != 0.0 || in->ixx != 0.0 || in->iyy != 0.0 || in->izz != 0.0 || in->ixy != 0.0 ||
                            in->ixz != 0.0 || in->iyz != 0.0)) {
        others += (others.empty() ? "" : ", ") + Quoted(names[i]);
      }
    }
    return others.empty() ? "" : " (with " + others + " lumped in)";
  }

  // One arm: C_i is the turn of the URDF link frame U_i from dasr's L_i (parallel to the mount frame M
  // at zero joint angles): u_i = C_i axis_i, a_i = C_i c_i, I_i = C_i I C_i^T, b_i = C_i (next - c_i).
  ArmParams Arm(const std::vector<const urdf::Joint*>& joints, int first_body, const Eigen::Vector3d& c0,
                const urdf::Link* end, bool mission) {
    const int n = static_cast<int>(joints.size());
    std::vector<Pose> origin(n), T(n);  // joint i's origin in its parent link; U_i in U_(i-1) (U_0: the base link)
    for (int i = 0; i < n; ++i) {
      origin[i] = FromUrdf(joints[i]->parent_to_joint_origin_transform);
      T[i] = members_.at(joints[i]->parent_link_name).in_body.Then(origin[i]);
    }
    ArmParams arm;
    // Mount: a turn of U_1 from B about z_B is the mount angle (C_1 = 1); any other turn is C_1.
    const Eigen::Matrix3d& R = T[0].R.R;
    const bool about_z = !T[0].R.turned || (R(0, 2) == 0.0 && R(1, 2) == 0.0 && R(2, 0) == 0.0 && R(2, 1) == 0.0 && R(2, 2) > 0.0);
    arm.mount_angle = about_z && T[0].R.turned ? std::atan2(R(1, 0), R(0, 0)) : 0.0;
    Turn C = about_z ? Turn{} : T[0].R;
    // b0 = R_MP (J1 - C0) in joint 1's parent link P, C0 carried into P through inverse transforms;
    // R_MP = C_1 R_PU1^T.
    const Pose& P = members_.at(joints[0]->parent_link_name).in_body;
    const Turn R_MP = about_z ? origin[0].R.Inverse() : P.R;
    arm.b0 = R_MP * (origin[0].p - P.ToChild(c0));
    CheckLength(source_, JointElement(joints[0]->name), "b0 (from the base's centre of mass to the joint, in M)", arm.b0);
    for (int i = 0; i < n; ++i) {
      if (i > 0) C = C * T[i].R;
      const urdf::Joint& joint = *joints[i];
      const int body = first_body + i;
      const std::string& link_name = joint.child_link_name;
      const MassProperties m = Lump(parts_[body]);
      CheckBodyMass(source_, InertialElement(link_name), "the arm link's mass" + LumpedNote(body), m.mass);
      CheckBodyInertia(source_, InertialElement(link_name), "inertia" + LumpedNote(body), m.inertia);
      LinkParams link;
      link.mass = m.mass;
      link.axis = C * Axis(source_, joint);
      link.a = C * m.com;
      link.inertia = C.Of(m.inertia);
      const Eigen::Vector3d next = i + 1 < n ? T[i + 1].p : members_.at(end->name).in_body.p;
      link.b = C * (next - m.com);
      CheckLength(source_, InertialElement(link_name), "a (from the joint to the centre of mass)", link.a);
      CheckLength(source_, LinkElement(link_name), "b (from the centre of mass to the next joint)", link.b);
      arm.links.push_back(link);
    }
    if (mission) {
      // E = L_n (kinematics.h): the end link must be parallel to it.
      const Turn R_LE = C * members_.at(end->name).in_body.R;
      const double angle = R_LE.turned ? Eigen::AngleAxisd(R_LE.R).angle() : 0.0;
      if (angle > kMaxEndLinkTurn) {
        Fail(source_, LinkElement(end->name),
             fmt::format("the mission arm's end_link is turned {} rad ({} deg) from the last arm link's frame L_n at zero joint "
                         "angles; dasr's end-effector frame is L_n, parallel to the mount frame at zero angles, so the end link "
                         "must be too (turn it back with its fixed joint's origin rpy, or name another end_link)",
                         angle, angle / kDegToRad));
      }
    }
    return arm;
  }

  const urdf::ModelInterface& model_;
  const std::string& source_;
  const urdf::Link* base_ = nullptr;
  int first_wheel_body_ = 0;                      // bodies: 0 the base, the arms' links, then the wheels
  std::map<std::string, int> body_of_joint_;      // arm and wheel joints -> body
  std::vector<const urdf::Joint*> body_joint_;    // body -> its moving joint (null for the base)
  std::map<std::string, Member> members_;         // link -> body and pose in it
  std::vector<std::vector<MassProperties>> parts_;    // body -> its links' mass, in its frame
  std::vector<std::vector<std::string>> link_names_;  // body -> its links, the body's own first
};

// urdfdom reports through console_bridge, and for a malformed <link> (an <inertial> number that is
// not one, say) it logs an error but still returns the model, that link part-read. Its errors are
// collected here, while parseURDF runs, and make the file an InputError. console_bridge's output
// handler is global: urdfdom_mutex serialises the parses.
class UrdfdomErrors : public console_bridge::OutputHandler {
 public:
  explicit UrdfdomErrors(std::string* errors) : errors_(errors) { console_bridge::useOutputHandler(this); }
  ~UrdfdomErrors() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomErrors(const UrdfdomErrors&) = delete;
  UrdfdomErrors& operator=(const UrdfdomErrors&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) *errors_ += (errors_->empty() ? "" : "; ") + text;
  }

 private:
  std::string* errors_;
};

std::mutex urdfdom_mutex;

}  // namespace

std::string SidecarPathOf(const std::string& urdf_source) {
  constexpr std::string_view kUrdf = ".urdf";
  const std::string stem = urdf_source.ends_with(kUrdf) ? urdf_source.substr(0, urdf_source.size() - kUrdf.size()) : urdf_source;
  return stem + ".dasr.toml";
}

Robot ParseUrdfRobot(std::string_view urdf_text, std::string_view sidecar_text, const std::string& urdf_source,
                     const std::string& sidecar_source) {
  urdf::ModelInterfaceSharedPtr model;
  // urdfdom's links hold their children (and their parent joints) by shared_ptr, so a URDF with a
  // loop of links is a cycle that would never be freed: the references are cut when it is done with.
  struct CutLinks {
    const urdf::ModelInterfaceSharedPtr& model;
    ~CutLinks() {
      if (model == nullptr) return;
      for (const auto& [name, link] : model->links_) {
        link->child_links.clear();
        link->child_joints.clear();
        link->parent_joint.reset();
      }
    }
  } cut{model};
  std::string errors;
  try {
    const std::lock_guard<std::mutex> lock(urdfdom_mutex);
    UrdfdomErrors handler(&errors);
    model = urdf::parseURDF(std::string(urdf_text));
  } catch (const std::exception& e) {
    errors += (errors.empty() ? "" : "; ") + std::string(e.what());
  }
  if (!model || !errors.empty()) {
    throw InputError(urdf_source + ": not a valid URDF (urdfdom: " + (errors.empty() ? "no model" : errors) + ")");
  }
  TomlReader sidecar = TomlReader::Parse(sidecar_text, sidecar_source);
  RobotParams p = Converter(*model, urdf_source).Convert(sidecar);
  {
    TomlReader init = sidecar.Table("initial_state");
    p.initial_state = ReadInitialState(init, p);
  }
  sidecar.Finish();
  return Robot(std::move(p));
}

}  // namespace dasr
