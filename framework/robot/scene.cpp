#include "mops/scene.hpp"

#include <algorithm>
#include <cmath>

#include "mops/error.hpp"
#include "mops/suggest.hpp"

namespace mops {

Scene::Scene(std::shared_ptr<const RobotModel> robot, Pose base, Eigen::VectorXd q)
    : robot_(std::move(robot)), base_(base) {
  set_q(q);
}

void Scene::set_q(const Eigen::VectorXd& q) {
  if (robot_ && q.size() != robot_->dofs()) {
    throw UsageError("Scene::set_q: " + std::to_string(q.size()) + " values for " + std::to_string(robot_->dofs()) +
                     " joints");
  }
  q_ = q;
}

void Scene::AddBody(Body body) {
  for (const Body& b : bodies_) {
    if (b.name == body.name) throw ConfigError(SourceLocation{}, "the scene has a body '" + body.name + "' already");
  }
  bodies_.push_back(std::move(body));
}

void Scene::AddFrame(SceneFrame frame) {
  if (!frame.parent.empty()) WorldPose(frame.parent);  // throws for an unknown parent
  for (const SceneFrame& f : frames_) {
    if (f.name == frame.name) throw ConfigError(SourceLocation{}, "the scene has a frame '" + frame.name + "' already");
  }
  frames_.push_back(std::move(frame));
}

void Scene::AddCamera(CameraModel camera) {
  for (const CameraModel& c : cameras_) {
    if (c.name == camera.name) throw ConfigError(SourceLocation{}, "the scene has a camera '" + camera.name + "' already");
  }
  cameras_.push_back(std::move(camera));
}

const CameraModel& Scene::camera(std::string_view name) const {
  std::vector<std::string> names;
  for (const CameraModel& c : cameras_) {
    if (c.name == name) return c;
    names.push_back(c.name);
  }
  throw ConfigError(SourceLocation{}, "the scene has no camera '" + std::string(name) + "'; cameras: " + JoinNames(names));
}

Eigen::Vector2d CameraModel::Project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d p = pose.R.transpose() * (world - pose.p);
  if (p.z() <= 1e-6) return {std::nan(""), std::nan("")};
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

int Scene::BodyIndex(std::string_view name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return static_cast<int>(i);
  }
  std::vector<std::string> names;
  for (const Body& b : bodies_) names.push_back(b.name);
  throw ConfigError(SourceLocation{}, "the scene has no body '" + std::string(name) + "'." + DidYouMean(name, names) +
                                         " Bodies: " + JoinNames(names));
}

const SceneFrame& Scene::frame(std::string_view name) const {
  for (const SceneFrame& f : frames_) {
    if (f.name == name) return f;
  }
  throw ConfigError(SourceLocation{}, "the scene has no frame '" + std::string(name) + "'");
}

Pose Scene::WorldPose(std::string_view name) const { return WorldPoseAt(name, q_.data()); }

Pose Scene::WorldPoseAt(std::string_view name, const double* q) const {
  for (const SceneFrame& f : frames_) {
    if (f.name != name) continue;
    if (f.parent.empty()) return f.offset;
    // A frame on a link: base * (link * offset), the association the simulators and the
    // environments' features use, so their numbers agree to the last bit.
    if (robot_ && robot_->HasLink(f.parent)) return base_ * (robot_->LinkPose(q, robot_->LinkIndex(f.parent)) * f.offset);
    return WorldPoseAt(f.parent, q) * f.offset;
  }
  for (const Body& b : bodies_) {
    if (b.name == name) return b.pose;
  }
  if (robot_ && robot_->HasLink(name)) return base_ * robot_->LinkPose(q, robot_->LinkIndex(name));
  std::vector<std::string> names;
  for (const SceneFrame& f : frames_) names.push_back(f.name);
  for (const Body& b : bodies_) names.push_back(b.name);
  throw ConfigError(SourceLocation{}, "the scene has no frame, body or robot link '" + std::string(name) + "'." +
                                          DidYouMean(name, names));
}

double PointBoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h, Eigen::Vector3d* gradient) {
  const Eigen::Vector3d d = p.cwiseAbs() - h;
  if ((d.array() > 0).any()) {
    const Eigen::Vector3d outside = d.cwiseMax(0.0);
    const double dist = outside.norm();
    if (gradient) {
      *gradient = outside.cwiseProduct(p.cwiseSign()) / dist;
    }
    return dist;
  }
  // Inside: the nearest face.
  int axis = 0;
  d.maxCoeff(&axis);
  if (gradient) {
    gradient->setZero();
    (*gradient)[axis] = p[axis] >= 0 ? 1.0 : -1.0;
  }
  return d[axis];
}

double ClosestSegmentParameter(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0) return 0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

double PointBodySignedDistance(const Body& body, const Eigen::Vector3d& p_world, Eigen::Vector3d* gradient) {
  const Eigen::Vector3d p = body.pose.Inverse() * p_world;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  double dist = 0;
  switch (body.shape) {
    case Body::Shape::kBox:
      dist = PointBoxSignedDistance(p, body.size / 2, &g);
      break;
    case Body::Shape::kSphere: {
      const double n = p.norm();
      dist = n - body.radius;
      g = n > 0 ? Eigen::Vector3d(p / n) : Eigen::Vector3d::UnitZ();
      break;
    }
    case Body::Shape::kCapsule: {
      const Eigen::Vector3d a(0, 0, -body.length / 2), b(0, 0, body.length / 2);
      const Eigen::Vector3d c = a + ClosestSegmentParameter(a, b, p) * (b - a);
      const double n = (p - c).norm();
      dist = n - body.radius;
      g = n > 0 ? Eigen::Vector3d((p - c) / n) : Eigen::Vector3d::UnitX();
      break;
    }
    case Body::Shape::kPlane:
      dist = p.z();
      g = Eigen::Vector3d::UnitZ();
      break;
    case Body::Shape::kCylinder: {
      // Distance to a solid cylinder: a 2-D box in (radial, axial) coordinates.
      const double r = std::hypot(p.x(), p.y());
      const Eigen::Vector2d q(r - body.radius, std::abs(p.z()) - body.length / 2);
      const Eigen::Vector3d radial = r > 0 ? Eigen::Vector3d(p.x() / r, p.y() / r, 0) : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d axial(0, 0, p.z() >= 0 ? 1 : -1);
      if (q.x() > 0 || q.y() > 0) {
        const Eigen::Vector2d o = q.cwiseMax(0.0);
        dist = o.norm();
        g = (o.x() * radial + o.y() * axial) / dist;
      } else if (q.x() > q.y()) {
        dist = q.x();
        g = radial;
      } else {
        dist = q.y();
        g = axial;
      }
      break;
    }
  }
  if (gradient) *gradient = body.pose.R * g;
  return dist;
}

}  // namespace mops
