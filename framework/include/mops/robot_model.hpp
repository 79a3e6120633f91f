// A robot's kinematic tree, read from URDF (tinyxml2): joints with limits, links with collision
// shapes, and forward kinematics templated on the scalar type (so Ceres' Jets differentiate it),
// plus analytic point Jacobians for the solvers' hot paths.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mops {

/// A rigid transform x -> R x + p.
template <class T>
struct Transform {
  Eigen::Matrix<T, 3, 3> R = Eigen::Matrix<T, 3, 3>::Identity();
  Eigen::Matrix<T, 3, 1> p = Eigen::Matrix<T, 3, 1>::Zero();

  Transform operator*(const Transform& o) const { return {R * o.R, R * o.p + p}; }
  Eigen::Matrix<T, 3, 1> operator*(const Eigen::Matrix<T, 3, 1>& x) const { return R * x + p; }
  Transform Inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  template <class U>
  Transform<U> Cast() const {
    return {R.template cast<U>(), p.template cast<U>()};
  }
};
using Pose = Transform<double>;

/// Pose from a position and roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll), as URDF).
Pose PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

/// A collision shape fixed to a link. A capsule is the segment from -length/2 to +length/2 along the
/// shape's z axis, swept by a sphere of `radius` (URDF cylinders are read as capsules).
struct CollisionShape {
  enum class Type { kSphere, kCapsule, kBox };
  Type type = Type::kSphere;
  Pose origin;
  double radius = 0;
  double length = 0;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box edge lengths
};

struct RobotJoint {
  enum class Type { kFixed, kRevolute, kPrismatic };
  std::string name;
  Type type = Type::kFixed;
  int parent = -1;  ///< link index
  int child = -1;   ///< link index
  Pose origin;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0, max_velocity = 0;
  double effort = INFINITY;  ///< the largest force or torque (<limit effort>); infinite when not given
  int mimic = -1;  ///< joint index this joint follows (value = multiplier * that + offset)
  double mimic_multiplier = 1, mimic_offset = 0;
  int dof = -1;             ///< index in q, or -1 (fixed, frozen or mimic)
  bool axis_is_z = false;   ///< the axis is +z (the common case, computed faster)
  double frozen_value = 0;  ///< the value of a frozen joint
  int line = 0;             ///< line in the URDF
};

/// A link's mass properties (URDF <inertial>): the inertia tensor about the centre of mass, in
/// the axes of `origin` (the centre of mass frame in link coordinates).
struct LinkInertial {
  double mass = 0;  ///< 0: the link has no <inertial>
  Pose origin;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct RobotLink {
  std::string name;
  int parent_joint = -1;
  std::vector<CollisionShape> collisions;
  LinkInertial inertial;
  int line = 0;
};

/// A link's pose and the world axes of the joints that move it, from one pass along its chain:
/// Jacobians of any number of points on the link follow from it without walking the chain again.
struct LinkChain {
  struct Axis {
    int dof = 0;
    double scale = 1;
    bool revolute = true;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  };
  Pose pose;
  Axis axes[32];
  int count = 0;
  int dofs = 0;

  /// Jacobian (3 x dofs) of the point `world` (base-frame coordinates) rigidly attached to the link.
  void PointJacobian(const Eigen::Vector3d& world, Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const;
  /// Angular-velocity Jacobian (3 x dofs) of the link.
  void AngularJacobian(Eigen::Matrix<double, 3, Eigen::Dynamic>* Jw) const;
};

class RobotModel {
 public:
  /// Reads a URDF file. Throws ConfigError naming the file, line and element of anything malformed
  /// or unsupported.
  static RobotModel FromUrdfFile(const std::filesystem::path& path);
  static RobotModel FromUrdf(std::string_view xml, const std::string& source);

  const std::string& name() const { return name_; }
  const std::vector<RobotLink>& links() const { return links_; }
  const std::vector<RobotJoint>& joints() const { return joints_; }

  /// Number of joint values (movable joints that are neither frozen nor mimic).
  int dofs() const { return static_cast<int>(dof_joints_.size()); }
  /// The joint of each dof.
  const RobotJoint& DofJoint(int dof) const { return joints_[dof_joints_[dof]]; }
  std::vector<std::string> DofNames() const;
  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;

  /// Holds `joint` at `value` (e.g. the fingers); it leaves q. Throws ConfigError for an unknown or
  /// fixed joint.
  void Freeze(std::string_view joint, double value);

  /// The end effector: the child link of the last moving joint and the links fixed to it (through
  /// fixed, frozen or frozen-mimic joints), in tree order; empty for a robot without joints.
  std::vector<int> EndEffectorLinks() const;

  /// Index of link `name`; throws ConfigError listing the links when there is none.
  int LinkIndex(std::string_view name) const;
  bool HasLink(std::string_view name) const;

  /// Pose of `link` in the robot's base frame for joint values q (dofs() of them).
  template <class T>
  Transform<T> LinkPose(const T* q, int link) const {
    Transform<T> pose;
    for (int j : chains_[link]) pose = pose * JointTransform(joints_[j], q);
    return pose;
  }

  /// Poses of every link.
  void LinkPoses(const double* q, std::vector<Pose>* poses) const;

  /// The chain of `link` at q (its pose and moving joint axes), for several Jacobians at once.
  /// The last few chains computed on this thread are kept: features of one time step (a position,
  /// a distance, an axis on the same link) walk the chain once between them.
  void Chain(const double* q, int link, LinkChain* chain) const;

  /// Position (base frame) of `point` fixed to `link`, and its Jacobian: 3 x dofs, column-major
  /// (`jacobian` may be null). `angular` (3 x dofs, may be null) gets the link's angular-velocity
  /// Jacobian.
  void PointJacobian(const double* q, int link, const Eigen::Vector3d& point, Eigen::Vector3d* position,
                     Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian,
                     Eigen::Matrix<double, 3, Eigen::Dynamic>* angular = nullptr) const;

 private:
  template <class T>
  T JointValue(const RobotJoint& j, const T* q) const {
    if (j.dof >= 0) return q[j.dof];
    if (j.mimic >= 0) {
      const RobotJoint& m = joints_[j.mimic];
      const T base = m.dof >= 0 ? q[m.dof] : T(m.frozen_value);
      return T(j.mimic_multiplier) * base + T(j.mimic_offset);
    }
    return T(j.frozen_value);
  }

  template <class T>
  Transform<T> JointTransform(const RobotJoint& j, const T* q) const {
    Transform<T> t = j.origin.Cast<T>();
    if (j.type == RobotJoint::Type::kFixed) return t;
    const T v = JointValue(j, q);
    const Eigen::Matrix<T, 3, 1> a = j.axis.cast<T>();
    if (j.type == RobotJoint::Type::kPrismatic) {
      t.p += t.R * (a * v);
      return t;
    }
    using std::cos;
    using std::sin;
    if (j.axis_is_z) {  // R * Rz(v): two columns mix, the third stays
      const T c = cos(v), s = sin(v);
      const Eigen::Matrix<T, 3, 1> c0 = t.R.col(0), c1 = t.R.col(1);
      t.R.col(0) = c * c0 + s * c1;
      t.R.col(1) = c * c1 - s * c0;
      return t;
    }
    Eigen::Matrix<T, 3, 3> K;
    K << T(0), -a.z(), a.y(), a.z(), T(0), -a.x(), -a.y(), a.x(), T(0);
    const Eigen::Matrix<T, 3, 3> rot = Eigen::Matrix<T, 3, 3>::Identity() + sin(v) * K + (T(1) - cos(v)) * (K * K);
    t.R = t.R * rot;
    return t;
  }

  void Finish();
  void ComputeChain(const double* q, int link, LinkChain* chain) const;

  std::string name_;
  std::vector<RobotLink> links_;
  std::vector<RobotJoint> joints_;
  std::vector<int> dof_joints_;
  std::vector<std::vector<int>> chains_;  // per link: joint indices from the root
  std::vector<int> moving_prefix_;         // per link: joints of its chain through the last one q moves
  std::vector<Pose> tails_;                // per link: the constant transform after that prefix
  unsigned long long revision_ = 0;        // unique per kinematic structure: keys Chain()'s cache
};

}  // namespace mops
