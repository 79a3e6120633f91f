// The scene a trajectory is planned in: the robot (its model, base pose and current joint values),
// bodies (box, sphere, capsule, cylinder with pose, size, mass, friction, colour) and named frames
// (a camera, a board, a pen tip) attached to the world, a body or a robot link.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mops/robot_model.hpp"

namespace mops {

struct Body {
  /// kPlane: the half-space below the plane through the body's origin, normal along its z axis
  /// (a surface to touch, such as a table top; infinite, always static).
  enum class Shape { kBox, kSphere, kCapsule, kCylinder, kPlane };
  std::string name;
  Shape shape = Shape::kBox;
  Pose pose;                                        ///< world pose of the body's centre
  Eigen::Vector3d size = Eigen::Vector3d::Zero();   ///< box edge lengths
  double radius = 0;                                ///< sphere, capsule, cylinder
  double length = 0;                                ///< capsule, cylinder (along the body's z)
  double mass = 0;                                  ///< 0: static
  double friction = 0.5;
  Eigen::Vector3d color = Eigen::Vector3d(0.7, 0.7, 0.7);  ///< RGB in [0, 1]
  /// A grasp (set by the host for one segment, see Segment::grasps): the robot link holding the
  /// body ("" when none). Contacts between the robot and a held body are not simulated (an open
  /// gripper straddles it); a simulator that cannot honour grasps refuses the scene.
  std::string held_by;
  /// With held_by: the body moves rigidly with that link, at the pose relative to it that it had at
  /// the start of the simulation (a grasp by attachment, a weld).
  bool carried = false;
};

/// A pinhole camera (OpenCV convention: x right, y down, looking along +z).
struct CameraModel {
  std::string name;
  Pose pose;  ///< world pose of the camera frame
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  /// Pixel (u, v) of a world point; NaN when the point is not in front of the camera.
  Eigen::Vector2d Project(const Eigen::Vector3d& world) const;
};

/// A frame fixed to the world (parent ""), to a body, or to a robot link.
struct SceneFrame {
  std::string name;
  std::string parent;
  Pose offset;
};

class Scene {
 public:
  Scene() = default;
  Scene(std::shared_ptr<const RobotModel> robot, Pose base, Eigen::VectorXd q);

  const RobotModel& robot() const { return *robot_; }
  std::shared_ptr<const RobotModel> robot_ptr() const { return robot_; }
  const Pose& base() const { return base_; }
  const Eigen::VectorXd& q() const { return q_; }
  void set_q(const Eigen::VectorXd& q);

  /// Adds a body or a frame. Throws ConfigError for a duplicate name or an unknown parent.
  void AddBody(Body body);
  void AddFrame(SceneFrame frame);
  void AddCamera(CameraModel camera);

  const std::vector<Body>& bodies() const { return bodies_; }
  std::vector<Body>& mutable_bodies() { return bodies_; }
  const std::vector<SceneFrame>& frames() const { return frames_; }
  const std::vector<CameraModel>& cameras() const { return cameras_; }
  /// The camera `name`; throws ConfigError listing the cameras when there is none.
  const CameraModel& camera(std::string_view name) const;
  /// Index of a body; throws ConfigError listing the bodies when there is none.
  int BodyIndex(std::string_view name) const;
  const Body& body(std::string_view name) const { return bodies_[BodyIndex(name)]; }
  const SceneFrame& frame(std::string_view name) const;

  /// World pose of a frame, body or robot link (at the scene's q). Throws ConfigError for an
  /// unknown name.
  Pose WorldPose(std::string_view name) const;
  /// The same at joint values `q` (dofs() numbers) instead of the scene's.
  Pose WorldPoseAt(std::string_view name, const double* q) const;

 private:
  std::shared_ptr<const RobotModel> robot_;
  Pose base_;
  Eigen::VectorXd q_;
  std::vector<Body> bodies_;
  std::vector<SceneFrame> frames_;
  std::vector<CameraModel> cameras_;
};

// --- Signed distances (positive apart, negative in contact), with gradients. ---

/// Signed distance of point p (in the box's frame) to a box of half extents h centred at the origin;
/// `gradient` (may be null) gets d/dp, a unit vector wherever the distance is smooth.
double PointBoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h, Eigen::Vector3d* gradient);

/// Closest point parameter t in [0, 1] of segment a + t (b - a) to point p.
double ClosestSegmentParameter(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p);

/// Signed distance from a point (world) to a body's surface, and its gradient (world).
double PointBodySignedDistance(const Body& body, const Eigen::Vector3d& p, Eigen::Vector3d* gradient);

}  // namespace mops
