#include "mops/robot_model.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <sstream>

#include "mops/error.hpp"
#include "mops/run_record.hpp"
#include "mops/suggest.hpp"

namespace mops {
namespace {

[[noreturn]] void Fail(const std::string& source, const tinyxml2::XMLElement* e, const std::string& message) {
  throw ConfigError(SourceLocation{source, e ? e->GetLineNum() : 0, 0},
                    (e ? "<" + std::string(e->Name()) + ">: " : std::string()) + message);
}

Eigen::Vector3d Vec3(const std::string& source, const tinyxml2::XMLElement* e, const char* attribute,
                     const Eigen::Vector3d& fallback) {
  const char* text = e ? e->Attribute(attribute) : nullptr;
  if (text == nullptr) return fallback;
  std::istringstream in(text);
  Eigen::Vector3d v;
  if (!(in >> v.x() >> v.y() >> v.z())) Fail(source, e, std::string(attribute) + "=\"" + text + "\" is not three numbers");
  std::string rest;
  if (in >> rest) Fail(source, e, std::string(attribute) + "=\"" + text + "\" has more than three numbers");
  return v;
}

double Number(const std::string& source, const tinyxml2::XMLElement* e, const char* attribute, bool required,
              double fallback = 0) {
  double v = fallback;
  const tinyxml2::XMLError rc = e->QueryDoubleAttribute(attribute, &v);
  if (rc == tinyxml2::XML_NO_ATTRIBUTE) {
    if (required) Fail(source, e, std::string("missing attribute '") + attribute + "'");
    return fallback;
  }
  if (rc != tinyxml2::XML_SUCCESS || !std::isfinite(v)) Fail(source, e, std::string("attribute '") + attribute + "' is not a number");
  return v;
}

Pose Origin(const std::string& source, const tinyxml2::XMLElement* parent) {
  const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
  return PoseFromXyzRpy(Vec3(source, o, "xyz", Eigen::Vector3d::Zero()), Vec3(source, o, "rpy", Eigen::Vector3d::Zero()));
}

}  // namespace

Pose PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Pose p;
  p.R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  p.p = xyz;
  return p;
}

RobotModel RobotModel::FromUrdfFile(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const Error&) {
    throw ConfigError(SourceLocation{path.string(), 0, 0}, "cannot read the URDF file");
  }
  return FromUrdf(text, path.string());
}

RobotModel RobotModel::FromUrdf(std::string_view xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw ConfigError(SourceLocation{source, doc.ErrorLineNum(), 0}, std::string("malformed XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw ConfigError(SourceLocation{source, 1, 0}, "no <robot> element");
  RobotModel model;
  model.name_ = robot->Attribute("name") ? robot->Attribute("name") : "";
  for (const tinyxml2::XMLElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    RobotLink link;
    if (!l->Attribute("name")) Fail(source, l, "a link needs a name");
    link.name = l->Attribute("name");
    link.line = l->GetLineNum();
    if (model.HasLink(link.name)) Fail(source, l, "link '" + link.name + "' is defined twice");
    for (const tinyxml2::XMLElement* c = l->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const tinyxml2::XMLElement* g = c->FirstChildElement("geometry");
      const tinyxml2::XMLElement* shape = g ? g->FirstChildElement() : nullptr;
      if (shape == nullptr) Fail(source, c, "a collision needs a <geometry> with a shape");
      CollisionShape s;
      s.origin = Origin(source, c);
      const std::string kind = shape->Name();
      if (kind == "sphere") {
        s.type = CollisionShape::Type::kSphere;
        s.radius = Number(source, shape, "radius", true);
      } else if (kind == "cylinder") {
        s.type = CollisionShape::Type::kCapsule;
        s.radius = Number(source, shape, "radius", true);
        s.length = Number(source, shape, "length", true);
      } else if (kind == "box") {
        s.type = CollisionShape::Type::kBox;
        s.size = Vec3(source, shape, "size", Eigen::Vector3d::Constant(NAN));
        if (!s.size.allFinite()) Fail(source, shape, "a box needs size=\"x y z\"");
      } else {
        Fail(source, shape, "collision geometry '" + kind + "' is not supported (use sphere, cylinder or box)");
      }
      link.collisions.push_back(s);
    }
    if (const tinyxml2::XMLElement* in = l->FirstChildElement("inertial")) {
      const tinyxml2::XMLElement* mass = in->FirstChildElement("mass");
      const tinyxml2::XMLElement* inertia = in->FirstChildElement("inertia");
      if (mass == nullptr || inertia == nullptr) Fail(source, in, "an <inertial> needs <mass value> and <inertia>");
      link.inertial.mass = Number(source, mass, "value", true);
      if (!(link.inertial.mass > 0)) Fail(source, mass, "the mass must be positive");
      link.inertial.origin = Origin(source, in);
      const double ixx = Number(source, inertia, "ixx", true), iyy = Number(source, inertia, "iyy", true),
                   izz = Number(source, inertia, "izz", true), ixy = Number(source, inertia, "ixy", false),
                   ixz = Number(source, inertia, "ixz", false), iyz = Number(source, inertia, "iyz", false);
      link.inertial.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      if (!(ixx > 0 && iyy > 0 && izz > 0)) Fail(source, inertia, "ixx, iyy and izz must be positive");
    }
    model.links_.push_back(std::move(link));
  }
  for (const tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    RobotJoint joint;
    if (!j->Attribute("name")) Fail(source, j, "a joint needs a name");
    joint.name = j->Attribute("name");
    joint.line = j->GetLineNum();
    const std::string type = j->Attribute("type") ? j->Attribute("type") : "";
    if (type == "fixed") {
      joint.type = RobotJoint::Type::kFixed;
    } else if (type == "revolute" || type == "continuous") {
      joint.type = RobotJoint::Type::kRevolute;
    } else if (type == "prismatic") {
      joint.type = RobotJoint::Type::kPrismatic;
    } else {
      Fail(source, j, "joint '" + joint.name + "' has type '" + type +
                          "'; supported: fixed, revolute, continuous, prismatic");
    }
    for (const char* end : {"parent", "child"}) {
      const tinyxml2::XMLElement* e = j->FirstChildElement(end);
      if (e == nullptr || e->Attribute("link") == nullptr) Fail(source, j, "joint '" + joint.name + "' needs <" + end + " link=\"…\"/>");
      const std::string name = e->Attribute("link");
      if (!model.HasLink(name)) Fail(source, e, "joint '" + joint.name + "' names link '" + name + "', which is not defined");
      (std::string(end) == "parent" ? joint.parent : joint.child) = model.LinkIndex(name);
    }
    joint.origin = Origin(source, j);
    if (joint.type != RobotJoint::Type::kFixed) {
      joint.axis = Vec3(source, j->FirstChildElement("axis"), "xyz", Eigen::Vector3d::UnitX());
      if (joint.axis.norm() < 1e-9) Fail(source, j, "joint '" + joint.name + "' has a zero axis");
      joint.axis.normalize();
      joint.axis_is_z = (joint.axis - Eigen::Vector3d::UnitZ()).norm() < 1e-12;
      const tinyxml2::XMLElement* limit = j->FirstChildElement("limit");
      if (type == "continuous") {
        joint.lower = -INFINITY;
        joint.upper = INFINITY;
        joint.max_velocity = limit ? Number(source, limit, "velocity", false, INFINITY) : INFINITY;
      } else {
        if (limit == nullptr) Fail(source, j, "joint '" + joint.name + "' needs <limit lower upper velocity>");
        joint.lower = Number(source, limit, "lower", false, 0);
        joint.upper = Number(source, limit, "upper", false, 0);
        joint.max_velocity = Number(source, limit, "velocity", true);
        joint.effort = Number(source, limit, "effort", false, INFINITY);
        if (!(joint.effort > 0)) Fail(source, limit, "effort must be positive");
        if (joint.lower > joint.upper) Fail(source, limit, "lower > upper");
      }
    }
    model.joints_.push_back(joint);
    if (model.links_[joint.child].parent_joint >= 0) {
      Fail(source, j, "link '" + model.links_[joint.child].name + "' has two parent joints");
    }
    model.links_[joint.child].parent_joint = static_cast<int>(model.joints_.size()) - 1;
  }
  // Mimic joints (after all joints are known).
  int index = 0;
  for (const tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"), ++index) {
    const tinyxml2::XMLElement* mimic = j->FirstChildElement("mimic");
    if (mimic == nullptr) continue;
    const char* of = mimic->Attribute("joint");
    RobotJoint& joint = model.joints_[index];
    for (std::size_t k = 0; of && k < model.joints_.size(); ++k) {
      if (model.joints_[k].name == of) joint.mimic = static_cast<int>(k);
    }
    if (joint.mimic < 0) Fail(source, mimic, "mimics an unknown joint");
    joint.mimic_multiplier = Number(source, mimic, "multiplier", false, 1);
    joint.mimic_offset = Number(source, mimic, "offset", false, 0);
  }
  int roots = 0;
  for (const RobotLink& l : model.links_) roots += l.parent_joint < 0;
  if (roots != 1) throw ConfigError(SourceLocation{source, robot->GetLineNum(), 0}, "a robot needs exactly one root link, this one has " + std::to_string(roots));
  model.Finish();
  return model;
}

void RobotModel::Finish() {
  static std::atomic<unsigned long long> revisions{0};
  revision_ = ++revisions;
  dof_joints_.clear();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    RobotJoint& joint = joints_[j];
    const bool movable = joint.type != RobotJoint::Type::kFixed && joint.mimic < 0 && joint.dof != -2;
    joint.dof = movable ? static_cast<int>(dof_joints_.size()) : (joint.dof == -2 ? -2 : -1);
    if (movable) dof_joints_.push_back(static_cast<int>(j));
  }
  chains_.assign(links_.size(), {});
  for (std::size_t l = 0; l < links_.size(); ++l) {
    std::vector<int> chain;
    for (int link = static_cast<int>(l); links_[link].parent_joint >= 0; link = joints_[links_[link].parent_joint].parent) {
      chain.push_back(links_[link].parent_joint);
      if (chain.size() > joints_.size()) throw ConfigError(SourceLocation{name_, 0, 0}, "the joints form a cycle");
    }
    std::reverse(chain.begin(), chain.end());
    chains_[l] = chain;
  }
  // Each chain is a moving prefix (through its last joint that q moves) and a constant tail (fixed
  // and frozen joints): links that share the prefix (hand, flange, tool frame) share its cache entry.
  static const double zeros[64] = {};
  moving_prefix_.assign(links_.size(), 0);
  tails_.assign(links_.size(), Pose{});
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const std::vector<int>& chain = chains_[l];
    std::size_t prefix = 0;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const RobotJoint& j = joints_[chain[k]];
      if (j.dof >= 0 || (j.mimic >= 0 && joints_[j.mimic].dof >= 0)) prefix = k + 1;
    }
    moving_prefix_[l] = static_cast<int>(prefix);
    Pose tail;
    for (std::size_t k = prefix; k < chain.size(); ++k) tail = tail * JointTransform(joints_[chain[k]], zeros);
    tails_[l] = tail;
  }
}

void RobotModel::Freeze(std::string_view joint, double value) {
  for (RobotJoint& j : joints_) {
    if (j.name != joint) continue;
    if (j.type == RobotJoint::Type::kFixed) throw ConfigError(SourceLocation{name_, j.line, 0}, "joint '" + j.name + "' is fixed already");
    j.frozen_value = value;
    j.dof = -2;  // marks "frozen" for Finish
    Finish();
    return;
  }
  std::vector<std::string> names;
  for (const RobotJoint& j : joints_) names.push_back(j.name);
  throw ConfigError(SourceLocation{name_, 0, 0}, "no joint '" + std::string(joint) + "' to freeze." + DidYouMean(joint, names));
}

std::vector<std::string> RobotModel::DofNames() const {
  std::vector<std::string> names;
  for (int j : dof_joints_) names.push_back(joints_[j].name);
  return names;
}

Eigen::VectorXd RobotModel::LowerLimits() const {
  Eigen::VectorXd v(dofs());
  for (int i = 0; i < dofs(); ++i) v[i] = DofJoint(i).lower;
  return v;
}

Eigen::VectorXd RobotModel::UpperLimits() const {
  Eigen::VectorXd v(dofs());
  for (int i = 0; i < dofs(); ++i) v[i] = DofJoint(i).upper;
  return v;
}

bool RobotModel::HasLink(std::string_view name) const {
  return std::any_of(links_.begin(), links_.end(), [&](const RobotLink& l) { return l.name == name; });
}

std::vector<int> RobotModel::EndEffectorLinks() const {
  std::vector<int> links;
  if (dofs() == 0) return links;
  links.push_back(DofJoint(dofs() - 1).child);
  for (std::size_t i = 0; i < links.size(); ++i) {
    for (const RobotJoint& j : joints_) {
      if (j.parent == links[i] && j.dof < 0 && (j.mimic < 0 || joints_[j.mimic].dof < 0)) links.push_back(j.child);
    }
  }
  return links;
}

int RobotModel::LinkIndex(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  std::vector<std::string> names;
  for (const RobotLink& l : links_) names.push_back(l.name);
  throw ConfigError(SourceLocation{name_, 0, 0}, "robot '" + name_ + "' has no link '" + std::string(name) + "'." +
                                                     DidYouMean(name, names) + " Links: " + JoinNames(names));
}

void RobotModel::LinkPoses(const double* q, std::vector<Pose>* poses) const {
  poses->assign(links_.size(), Pose());
  // Links are not stored in tree order; chains give each pose directly, sharing nothing. The
  // solvers use LinkPose/PointJacobian for the few links they need.
  for (std::size_t l = 0; l < links_.size(); ++l) (*poses)[l] = LinkPose(q, static_cast<int>(l));
}

namespace {

// The last chains computed on this thread, keyed by model revision, link and the exact joint values.
struct ChainCache {
  struct Entry {
    unsigned long long revision = 0;
    int link = -1;
    double q[32];
    LinkChain chain;
  };
  Entry entries[4];
  int next = 0;
};

}  // namespace

void RobotModel::Chain(const double* q, int link, LinkChain* chain) const {
  // The cache holds moving prefixes, keyed by the prefix's last joint (-1: none moves).
  thread_local ChainCache cache;
  const int prefix = moving_prefix_[link];
  const int key = prefix > 0 ? chains_[link][prefix - 1] : -1;
  const int n = dofs();
  const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(n);
  const ChainCache::Entry* hit = nullptr;
  if (n <= 32) {
    for (const ChainCache::Entry& e : cache.entries) {
      if (e.revision == revision_ && e.link == key && std::memcmp(e.q, q, bytes) == 0) hit = &e;
    }
  }
  if (hit == nullptr) {
    ChainCache::Entry& e = cache.entries[cache.next];
    cache.next = (cache.next + 1) % 4;
    ComputeChain(q, link, &e.chain);
    e.revision = n <= 32 ? revision_ : 0;
    e.link = key;
    if (n <= 32) std::memcpy(e.q, q, bytes);
    hit = &e;
  }
  chain->pose = hit->chain.pose * tails_[link];
  chain->count = hit->chain.count;
  chain->dofs = hit->chain.dofs;
  std::copy(hit->chain.axes, hit->chain.axes + hit->chain.count, chain->axes);
}

// The moving prefix of `link`'s chain: its pose and the world axes of its joints.
void RobotModel::ComputeChain(const double* q, int link, LinkChain* chain) const {
  Pose pose;
  chain->count = 0;
  chain->dofs = dofs();
  const std::vector<int>& joints = chains_[link];
  for (int k = 0; k < moving_prefix_[link]; ++k) {
    const RobotJoint& joint = joints_[joints[k]];
    const Pose before = pose * joint.origin;
    pose = pose * JointTransform(joint, q);
    int dof = joint.dof;
    double scale = 1;
    if (dof < 0 && joint.mimic >= 0) {
      dof = joints_[joint.mimic].dof;
      scale = joint.mimic_multiplier;
    }
    if (dof >= 0 && chain->count < 32) {
      chain->axes[chain->count++] =
          LinkChain::Axis{dof, scale, joint.type == RobotJoint::Type::kRevolute, before.R * joint.axis, before.p};
    }
  }
  chain->pose = pose;
}

void LinkChain::PointJacobian(const Eigen::Vector3d& world, Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const {
  J->setZero(3, dofs);
  for (int k = 0; k < count; ++k) {
    const Axis& a = axes[k];
    J->col(a.dof) += a.scale * (a.revolute ? Eigen::Vector3d(a.axis.cross(world - a.origin)) : a.axis);
  }
}

void LinkChain::AngularJacobian(Eigen::Matrix<double, 3, Eigen::Dynamic>* Jw) const {
  Jw->setZero(3, dofs);
  for (int k = 0; k < count; ++k) {
    if (axes[k].revolute) Jw->col(axes[k].dof) += axes[k].scale * axes[k].axis;
  }
}

void RobotModel::PointJacobian(const double* q, int link, const Eigen::Vector3d& point, Eigen::Vector3d* position,
                               Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian,
                               Eigen::Matrix<double, 3, Eigen::Dynamic>* angular) const {
  LinkChain chain;
  Chain(q, link, &chain);
  const Eigen::Vector3d p = chain.pose * point;
  if (position) *position = p;
  if (jacobian) chain.PointJacobian(p, jacobian);
  if (angular) chain.AngularJacobian(angular);
}

}  // namespace mops
