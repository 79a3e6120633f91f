#include "mops/push/scene.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

#include "mops/panda.hpp"

namespace mops::push {
namespace {

struct BlockFact {
  const char* name;
  double sx, sy, sz;
  double r, g, b;
  double mass;
  double x, y;
};

// §3.2: sizes, colours, masses and the (deterministic) initial positions of the six blocks.
constexpr BlockFact kBlocks[] = {
    {"block0", 0.075, 0.069, 0.059, 0.9, 0.9, 0, 0.22, 0.026043, 0.117022},
    {"block1", 0.072, 0.075, 0.059, 0.95, 0.9, 0, 0.22, -0.045289, 0.456866},
    {"block2", 0.06, 0.06, 0.06, 1, 0, 0, 0.02, -0.297169, 0.022941},
    {"block3", 0.05, 0.06, 0.05, 0, 0.7, 0.2, 0.01, 0.102449, 0.445512},
    {"block4", 0.09, 0.06, 0.059, 1, 0.8, 0, 0.02, -0.217976, 0.295056},
    {"block5", 0.06, 0.06, 0.06, 1, 0, 0, 0.04, 0.234793, 0.075521},
};

// The reference's default material has friction 1.0; its table 0.1; PhysX averages them, so a
// block slides on the table with 0.55 (§3.4). Contacts with a static body use its friction.
constexpr double kBlockFriction = 1.0;
constexpr double kTableFriction = 0.55;

Body Box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& position, double yaw,
         const Eigen::Vector3d& color, double mass, double friction) {
  Body b;
  b.name = name;
  b.shape = Body::Shape::kBox;
  b.size = size;
  b.pose = PoseFromXyzRpy(position, {0, 0, yaw});
  b.color = color;
  b.mass = mass;
  b.friction = friction;
  return b;
}

double Round2(double v) {
  const double r = std::nearbyint(v * 100) / 100;  // half to even, as numpy.round
  return r == 0 ? 0.0 : r;  // identity rotations print 0.0, not -0.0
}

}  // namespace

PushScene BuildScene(SceneKind kind, bool reference_compat) {
  PushScene s;
  s.scene = Scene(LoadPanda(), PandaBase(), PandaHome());
  Body table;
  table.name = kTable;
  table.shape = Body::Shape::kPlane;
  table.pose.p = {0, 0, kTableTop};
  table.color = {0.55, 0.45, 0.35};
  table.friction = kTableFriction;
  s.scene.AddBody(table);
  if (kind == SceneKind::kBlocks) {
    for (const BlockFact& f : kBlocks) {
      const double z = reference_compat ? 0.7 : kTableTop + f.sz / 2;
      s.scene.AddBody(Box(f.name, {f.sx, f.sy, f.sz}, {f.x, f.y, z}, 0, {f.r, f.g, f.b}, f.mass, kBlockFriction));
      s.frames.push_back({f.name, 0.001, 1, false});
    }
    return s;
  }
  // §3.3: the red block (its 0.2 m side along world x), the wall, the transparent target.
  const double yaw = 0.5 * std::numbers::pi;  // Euler (0, 0, -1.5 pi)
  s.scene.AddBody(Box("big_red_block", {0.1, 0.2, 0.1}, {-0.3, 0.3, reference_compat ? 0.7 : kTableTop + 0.05}, yaw,
                      {0.8, 0.2, 0.25}, 0.1, kBlockFriction));
  s.scene.AddBody(Box("wall", {0.1, 0.4, 0.3}, {0, 0.4, 0.8}, 0, {0.5, 0.5, 0.5}, 0, kBlockFriction));
  s.markers.push_back(Box(kTarget, {0.1, 0.2, 0.1}, {0.4, 0.1, 0.7}, 1.2 * std::numbers::pi, {0, 1, 0}, 0, 0));
  s.scene.AddFrame(SceneFrame{kTarget, "", s.markers.back().pose});
  s.frames = {{"big_red_block", 0.005, 1, false}, {kTarget, 0.005, 0.1, true}, {"wall", 0.001, 1, false}};
  return s;
}

Eigen::Vector3d EulerXyz(const Eigen::Matrix3d& R) {
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b, R(2,2) = cos a cos b,
  // R(0,1) = -cos b sin c, R(0,0) = cos b cos c.
  const double b = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  const double a = std::atan2(-R(1, 2), R(2, 2));
  const double c = std::atan2(-R(0, 1), R(0, 0));
  return {a, b, c};
}

std::vector<ProgramFrame> ProgramFrames(const std::vector<PushFrameInfo>& frames, const std::vector<Body>& bodies) {
  std::vector<ProgramFrame> out;
  for (const PushFrameInfo& info : frames) {
    const Body* body = nullptr;
    for (const Body& b : bodies) {
      if (b.name == info.name) body = &b;
    }
    if (body == nullptr) continue;
    ProgramFrame f;
    f.name = info.name;
    f.x_pos = body->pose.p.x();
    f.y_pos = body->pose.p.y();
    f.z_pos = body->pose.p.z();
    const Eigen::Vector3d e = EulerXyz(body->pose.R);
    f.x_rot = e.x();
    f.y_rot = e.y();
    f.z_rot = e.z();
    f.size = {body->size.x(), body->size.y(), body->size.z(), info.corner_radius};
    for (int k = 0; k < 3; ++k) f.color.push_back(std::floor(body->color[k] * 255));
    if (info.alpha < 1) f.color.push_back(std::floor(info.alpha * 255));
    out.push_back(f);
  }
  return out;
}

std::string PythonFloat(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  std::string s(b, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string StateText(const std::vector<ProgramFrame>& frames) {
  std::string s = "PushState(frames=[";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const ProgramFrame& f = frames[i];
    auto list = [](const std::vector<double>& v, bool bytes) {
      std::string t = "[";
      for (std::size_t k = 0; k < v.size(); ++k) {
        t += (k ? ", " : "") + (bytes ? std::to_string(static_cast<long>(v[k])) : PythonFloat(Round2(v[k])));
      }
      return t + "]";
    };
    s += (i ? ", " : "") + std::string("Frame(name='") + f.name + "', x_pos=" + PythonFloat(Round2(f.x_pos)) +
         ", y_pos=" + PythonFloat(Round2(f.y_pos)) + ", z_pos=" + PythonFloat(Round2(f.z_pos)) +
         ", x_rot=" + PythonFloat(Round2(f.x_rot)) + ", y_rot=" + PythonFloat(Round2(f.y_rot)) +
         ", z_rot=" + PythonFloat(Round2(f.z_rot)) + ", size=" + list(f.size, false) + ", color=" + list(f.color, true) + ")";
  }
  return s + "])";
}

}  // namespace mops::push
