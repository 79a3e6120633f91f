// The Simbody side of the simbody simulator, behind an interface of Eigen and std types only: this
// translation unit is compiled as C++17 (Simbody 3.7's headers have operator== overloads that are
// ambiguous under C++20's rewritten comparisons) and without NDEBUG (Debian's Simbody is built
// without it, and a debug-only member changes a class layout). mops' own headers need C++20, so
// they stay on the other side (simbody.cpp).
#pragma once

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <vector>

namespace mops::simbody_arm {

/// A body of the arm: welded or pinned (about its mobilizer's z axis) to its parent.
struct Link {
  int parent = -1;  ///< index of the parent link; -1: ground
  bool pin = false;
  int dof = -1;     ///< for a pin: its index in q
  Eigen::Matrix3d R_PF = Eigen::Matrix3d::Identity();  ///< the mobilizer frame F on the parent
  Eigen::Vector3d p_PF = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_BM = Eigen::Matrix3d::Identity();  ///< the mobilizer frame M on this body
  double mass = 1e-6;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();              ///< in the body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity() * 1e-9;  ///< about the body origin, body axes
};

/// A contact sphere on a link (centre in link coordinates) and a half-space it can touch (world).
struct Sphere {
  int link = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
};
struct HalfSpace {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward: the solid side is against it
};

struct Settings {
  double accuracy = 1e-4, max_step = 2e-3;
  double servo_frequency = 10, servo_damping_ratio = 1;  ///< Hz; kp = I w^2, kd = 2 zeta I w
  /// true: tau = M(q) (a_ref + w^2 e + 2 zeta w e') + c(q, v) - g(q), every mode of the tracking error
  /// at w; false: the per-joint impedance tau = kp e + kd e' - g(q) with the diagonal gains above.
  bool computed_torque = true;
  double radius = 0.001, stiffness = 1e7, dissipation = 10;
  double static_friction = 0.3, dynamic_friction = 0.2, viscous_friction = 0, transition_velocity = 1e-3;
};

/// The servo's reference at time t: position and velocity per dof.
using ReferenceFunction = std::function<void(double t, Eigen::VectorXd* q, Eigen::VectorXd* v)>;

/// What the arm is at a sampled time.
struct Sample {
  Eigen::VectorXd q, tau;           ///< joint values, and the torques the servo applies
  std::vector<char> saturated;      ///< per dof: its torque was clamped at the effort
  std::vector<Eigen::Vector3d> contact_points, forces_on_spheres;  ///< world; one per active contact
};

/// The arm's multibody system, integrated by Runge-Kutta-Merson. Throws std::exception for what
/// Simbody refuses.
class Arm {
 public:
  Arm(const std::vector<Link>& links, const std::vector<Sphere>& spheres, const std::vector<HalfSpace>& half_spaces,
      const Settings& settings, const Eigen::VectorXd& effort, const Eigen::VectorXd& q0, ReferenceFunction reference);
  ~Arm();
  Arm(const Arm&) = delete;
  Arm& operator=(const Arm&) = delete;

  /// Integrates to time `t` and samples the state there. `stop` is asked every few hundred internal
  /// steps (a stiff contact can make them tiny); when it says true, returns false unsampled.
  bool StepTo(double t, Sample* sample, const std::function<bool()>& stop);
  /// The servo gains it chose (for tests).
  const std::vector<double>& kp() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mops::simbody_arm
