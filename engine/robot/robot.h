#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace dasr {

/// One link of an arm (paper Table 1). Vectors are in the link frame L_i [m]; the inertia is about
/// the link's centre of mass in L_i [kg m^2].
struct LinkParams {
  double mass = 0.0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< joint axis u_i, unit length
  Eigen::Vector3d a = Eigen::Vector3d::Zero();      ///< joint J_i to centre of mass C_i
  Eigen::Vector3d b = Eigen::Vector3d::Zero();      ///< C_i to the next joint J_{i+1}
};

/// A serial arm mounted on the base: mount frame M = B turned by `mount_angle` [rad] about z_B;
/// joint 1 at C0 + R_NB R_z(mount_angle) b0.
struct ArmParams {
  double mount_angle = 0.0;
  Eigen::Vector3d b0 = Eigen::Vector3d::Zero();  ///< C0 to J1, in M [m]
  std::vector<LinkParams> links;
};

/// A reaction wheel spinning about `axis` (unit, in B) with spin inertia [kg m^2]. Its mass and
/// transverse inertia are lumped into the base (ERRATA G6).
struct WheelParams {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double spin_inertia = 0.0;

  /// The inertia of a thin disc with this spin inertia, in B [kg m^2]: spin_inertia about the
  /// axis, half of it about every transverse axis (where a body for the wheel is needed: MuJoCo,
  /// URDF).
  Eigen::Matrix3d DiscInertia() const {
    const Eigen::Matrix3d aa = axis * axis.transpose();
    return spin_inertia * aa + 0.5 * spin_inertia * (Eigen::Matrix3d::Identity() - aa);
  }
};

/// The robot's default configuration (paper eqs. 30-31, REFERENCE.md).
struct InitialStateParams {
  Eigen::Vector3d p_NC0 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::VectorXd theta_a;  ///< mission arm joint angles [rad]
  Eigen::VectorXd theta_b;  ///< balance arm joint angles [rad]
};

struct RobotParams {
  std::string name;
  double base_mass = 0.0;
  Eigen::Matrix3d base_inertia = Eigen::Matrix3d::Zero();  ///< about C0, in B
  ArmParams mission_arm;
  ArmParams balance_arm;
  std::vector<WheelParams> wheels;
  InitialStateParams initial_state;
};

/// Which arm. Body and velocity indices follow this order: mission arm, then balance arm.
enum class ArmId { kMission = 0, kBalance = 1 };

/// The immutable robot model, shared by all threads. Constructed from validated parameters
/// (robot_file.h validates user input; the constructor demands, and aborts on, broken invariants).
/// Body index 0 is the base; mission links follow, then balance links.
class Robot {
 public:
  explicit Robot(RobotParams params);

  const RobotParams& params() const { return params_; }
  const std::string& name() const { return params_.name; }
  const ArmParams& arm(ArmId id) const {
    return id == ArmId::kMission ? params_.mission_arm : params_.balance_arm;
  }
  int num_joints(ArmId id) const { return static_cast<int>(arm(id).links.size()); }
  int num_wheels() const { return static_cast<int>(params_.wheels.size()); }
  /// 1 + all links.
  int num_bodies() const { return num_bodies_; }
  /// 6 + n_a + n_b + n_w.
  int num_velocities() const { return num_velocities_; }
  /// Index of the first joint of `id` in the generalized velocity.
  int velocity_offset(ArmId id) const { return id == ArmId::kMission ? 6 : 6 + num_joints(ArmId::kMission); }
  int wheel_velocity_offset() const { return 6 + num_joints(ArmId::kMission) + num_joints(ArmId::kBalance); }
  /// Body index of link i (0-based) of arm `id`.
  int body_index(ArmId id, int link) const { return 1 + velocity_offset(id) - 6 + link; }
  double body_mass(int body) const { return body_mass_[body]; }
  /// Inertia about the body's centre of mass, in its own frame [kg m^2].
  const Eigen::Matrix3d& body_inertia(int body) const { return body_inertia_[body]; }
  /// R_BM: the mount frame of arm `id` in the base frame (a turn about z_B).
  const Eigen::Matrix3d& R_BM(ArmId id) const { return R_BM_[static_cast<int>(id)]; }
  double total_mass() const { return total_mass_; }

 private:
  RobotParams params_;
  int num_bodies_;
  int num_velocities_;
  double total_mass_;
  std::vector<double> body_mass_;
  std::vector<Eigen::Matrix3d> body_inertia_;
  Eigen::Matrix3d R_BM_[2];
};

}  // namespace dasr
