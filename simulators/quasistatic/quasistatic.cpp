// quasistatic: planar quasi-static pushing, integrated with SUNDIALS CVODE (Debian's libsundials-dev
// 6.4.1) with root functions at every contact event. The robot is replayed exactly (its joint path
// through a cubic Hermite reference, as the dynamic simulators' servos are told to follow it); the
// movable boxes standing upright on a static plane are quasi-static sliders: at rest unless pushed,
// and when pushed moving with the twist the ellipsoidal limit surface gives (uniform pressure,
// V = kappa A J^T f with A = diag(1, 1, 1/c^2), c = m_max / f_max; Lee & Cutkosky, Howe & Cutkosky)
// for a point contact on the friction cone (Lynch, Maekawa & Tanie; Hogan & Rodriguez):
// shared/reference/panda-dynamics.md section 6.
//
// Pushers. Every collision shape of the end effector (RobotModel::EndEffectorLinks, or
// `contact_links`) is a sphere-swept segment; against a slider it acts in the plane through its part
// inside the slider's height slab (a capsule dipping over the slider's top edge acts with the radius
// its cross-section has there). A moving slider pushes the one it meets as a pusher would (one way:
// the pushed one does not slow it down). Each slider has at most one pusher at a time: the first
// that touches it keeps it until it separates. A pusher found deeper than `pass_through_depth`
// inside a slider when the modes are decided (it came down on its top, or started there) passes
// through it.
//
// Blockers. Besides its pusher, a pushed slider may have one blocker: a static box standing on the
// plane (the wall) or another of the robot's shapes, a frictionless (moving) obstacle. The part of
// its twist that would move it in is removed (the least-dissipation correction in the limit
// surface's metric), so it slides along it, and a pusher that jams it there passes into it. Another
// block touching a pushed block is ignored (it may pass into it).
//
// Events (CVODE root functions, all crossing downwards): contact onset (the gap to each possible
// pusher and blocker, measured from where the pair was at the last decision), stick -> slide (the
// contact force leaves the friction cone on either side), slide -> stick (the slip reverses),
// slide -> jammed (the sliding solution nears its singularity), separation (the normal force, or the
// sliding push, vanishes), release from the blocker. The pusher's path is C1 (cubic Hermite between
// `substeps` samples per step), so the integrator restarts only at events and when a decision at a
// step's end changes a mode. Between events the modes are frozen: the right-hand side is smooth
// where CVODE steps (up to the kinks of the contact geometry).
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mops/error.hpp"
#include "mops/simulator.hpp"

namespace mops::simulators {
namespace {

enum class Support { kUniform, kCorners };

struct QuasistaticOptions {
  int substeps = 4;
  Support support = Support::kUniform;
  bool line_contacts = true;
  double pusher_friction = 1.0;
  double gravity = 9.81;
  double stabilization_time = 0.02;
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-7;
  double onset_tolerance = 1e-6;
  double pass_through_depth = 0.005;
  double contact_tolerance = 0.0005;
  double drop_tolerance = 0.05;
  int max_events = 20000;
  int max_steps = 5000;
  bool report_events = false;
  std::vector<std::string> contact_links;

  static void Declare(OptionsDeclaration<QuasistaticOptions>& d) {
    d.Add("substeps", &QuasistaticOptions::substeps,
          "Samples of the pusher's path per trajectory step (it moves linearly between them; each is a restart).")
        .InRange(1, 1000);
    d.Add("support", &QuasistaticOptions::support, {{"uniform", Support::kUniform}, {"corners", Support::kCorners}},
          "How a slider's weight rests on the plane, which sets its limit surface's c = m_max/f_max: uniform "
          "pressure over the footprint (0.3826 side for a square), or four equal corner supports (c = half the "
          "footprint's diagonal, 0.7071 side: the contact points MuJoCo gives a box resting on a plane).");
    d.Add("line_contacts", &QuasistaticOptions::line_contacts,
          "A robot shape lying along a slider's face (within 1 mm of touching over at least 1 cm) carries it "
          "rigidly while the wrench that takes lies in the friction cones of the line's ends (two sticking "
          "points); false: it acts at the middle of the overlap as a point contact.");
    d.Add("pusher_friction", &QuasistaticOptions::pusher_friction,
          "Friction coefficient between the robot's shapes and a slider (mujoco's robot_friction); between two "
          "sliders the larger of their frictions.")
        .AtLeast(0);
    d.Add("gravity", &QuasistaticOptions::gravity,
          "Gravity (m/s^2): scales the support friction f_max = mu m g and so the reported forces only.")
        .Above(0);
    d.Add("stabilization_time", &QuasistaticOptions::stabilization_time,
          "Time constant (s) with which a contact's numerical gap (drift or penetration) is closed.")
        .Above(0);
    d.Add("relative_tolerance", &QuasistaticOptions::relative_tolerance, "CVODE's relative tolerance.").InRange(1e-14, 1e-2);
    d.Add("absolute_tolerance", &QuasistaticOptions::absolute_tolerance,
          "CVODE's absolute tolerance on positions (m) and angles (rad).")
        .InRange(1e-16, 1e-3);
    d.Add("onset_tolerance", &QuasistaticOptions::onset_tolerance,
          "A pusher within this gap (m) of a slider when the modes are decided touches it.")
        .Above(0);
    d.Add("pass_through_depth", &QuasistaticOptions::pass_through_depth,
          "A pusher found deeper than this (m) inside a slider when the modes are decided passes through it "
          "(it started there, or entered while another pusher held the slider).")
        .Above(0);
    d.Add("contact_tolerance", &QuasistaticOptions::contact_tolerance,
          "An observed frame (a point) touches a body while within this distance of its surface (m).")
        .Above(0);
    d.Add("drop_tolerance", &QuasistaticOptions::drop_tolerance,
          "A movable box at most this high (m) above a static plane (or sunk into it) is put down on it and "
          "slides; a higher one stays where it is.")
        .AtLeast(0);
    d.Add("max_events", &QuasistaticOptions::max_events,
          "Most contact events in one simulation; more (chattering) fails it.")
        .InRange(1, 100000000);
    d.Add("max_steps", &QuasistaticOptions::max_steps,
          "Most integrator steps in one simulation; more (a contact too stiff for this model) fail it, so one "
          "candidate cannot take seconds.")
        .InRange(1, 100000000);
    d.Add("report_events", &QuasistaticOptions::report_events,
          "List every event (time, body, new mode) in the rollout's message.");
    d.Add("contact_links", &QuasistaticOptions::contact_links,
          "Robot links whose collision shapes push; empty: the end effector (the links fixed to the last moving "
          "joint's child).");
  }
};

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

double Cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }
V2 Rotate(double angle, const V2& v) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
V2 Perp(const V2& v) { return {-v.y(), v.x()}; }

/// c = m_max / f_max (m) of a uniform rectangle a x b (panda-dynamics.md 6.2).
double RectangleLimitLength(double a, double b) {
  const double d = std::hypot(a, b);
  return d / 6 + a * a / (12 * b) * std::log((b + d) / a) + b * b / (12 * a) * std::log((a + d) / b);
}

/// Signed distance from point p to the rectangle |x| <= h.x, |y| <= h.y (its frame); `q` gets the
/// closest boundary point and `n` the outward normal there (towards p).
double PointRectangle(const V2& p, const V2& h, V2* q, V2* n) {
  const V2 clamped(std::clamp(p.x(), -h.x(), h.x()), std::clamp(p.y(), -h.y(), h.y()));
  const V2 d = p - clamped;
  const double dist = d.norm();
  if (dist > 0) {
    *q = clamped;
    *n = d / dist;
    return dist;
  }
  const double dx = h.x() - std::abs(p.x()), dy = h.y() - std::abs(p.y());
  if (dx <= dy) {
    const double s = p.x() >= 0 ? 1.0 : -1.0;
    *q = V2(s * h.x(), p.y());
    *n = V2(s, 0);
    return -dx;
  }
  const double s = p.y() >= 0 ? 1.0 : -1.0;
  *q = V2(p.x(), s * h.y());
  *n = V2(0, s);
  return -dy;
}

/// The least signed distance from the segment p(s) = a + s (b - a), s in [0, 1], to the rectangle
/// |x| <= h.x, |y| <= h.y, exactly: outside, the closest pair has an end of the segment or a corner
/// of the rectangle; inside, the signed distance is piecewise linear in s with its breaks where p
/// crosses an axis or a diagonal of the rectangle's medial axis. `s` gets the minimiser.
double SegmentRectangleDistance(const V2& a, const V2& b, const V2& h, double* s) {
  const V2 d = b - a;
  const double l2 = d.squaredNorm();
  V2 q, n;
  double best = INFINITY;
  auto at = [&](double t) {
    t = std::clamp(t, 0.0, 1.0);
    const double v = PointRectangle(a + t * d, h, &q, &n);
    if (v < best) best = v, *s = t;
  };
  at(0);
  at(1);
  if (l2 == 0) return best;
  for (int k = 0; k < 4; ++k) {  // the corners' projections
    const V2 corner((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y());
    at((corner - a).dot(d) / l2);
  }
  for (int axis = 0; axis < 2; ++axis) {  // where p crosses the rectangle's axes and its sides
    if (d[axis] == 0) continue;
    at(-a[axis] / d[axis]);
    at((h[axis] - a[axis]) / d[axis]);
    at((-h[axis] - a[axis]) / d[axis]);
  }
  // Where h.x - |p.x| = h.y - |p.y| (the medial axis' diagonals), for each sign of p.x and p.y.
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      const double slope = sx * d.x() - sy * d.y();
      if (slope != 0) at((h.x() - h.y() - sx * a.x() + sy * a.y()) / slope);
    }
  }
  return best;
}

/// Where a segment touches a rectangle (its frame). The segment p(s) = a + s (b - a) is swept by a
/// radius: `radius` inside the parts [in0, in1] of s, and `reff(s)` (concave, at most `radius`)
/// outside it. Returns the least gap; `s` gets the middle of the stretch within `flat` of it (a
/// segment lying along a face touches it in the middle of their overlap, and the point moves
/// continuously as the segment turns), `q` the rectangle's point nearest p(s), `n` its outward
/// normal there.
template <class Radius>
double SegmentRectangle(const V2& a, const V2& b, const V2& h, double radius, double in0, double in1,
                        const Radius& reff, double flat, double* s, V2* q, V2* n, double cutoff = INFINITY,
                        double* closest = nullptr, V2* q_closest = nullptr, double* stretch_lo = nullptr,
                        double* stretch_hi = nullptr) {
  V2 qq, nn;
  auto gap = [&](double t) {
    return PointRectangle(a + t * (b - a), h, &qq, &nn) - (t >= in0 && t <= in1 ? radius : reff(t));
  };
  double best = INFINITY, best_s = 0;
  auto part = [&](double lo, double hi, bool constant) {
    if (!(lo <= hi)) return;
    double t = 0;
    const V2 pa = a + lo * (b - a), pb = a + hi * (b - a);
    const double distance = SegmentRectangleDistance(pa, pb, h, &t);
    if (constant) {
      if (distance - radius < best) best = distance - radius, best_s = lo + t * (hi - lo);
      return;
    }
    if (distance - radius >= best) return;  // cannot beat what we have
    // The radius varies: golden-section search of the convex gap.
    constexpr double kGolden = 0.3819660112501051;
    double x1 = lo + kGolden * (hi - lo), x2 = hi - kGolden * (hi - lo);
    double f1 = gap(x1), f2 = gap(x2);
    for (int it = 0; it < 40 && hi - lo > 1e-12; ++it) {
      if (f1 <= f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = lo + kGolden * (hi - lo), f1 = gap(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = hi - kGolden * (hi - lo), f2 = gap(x2);
      }
    }
    const double m = 0.5 * (lo + hi), f = gap(m);
    if (f < best) best = f, best_s = m;
  };
  part(in0, in1, true);
  part(0, std::min(in0, 1.0), false);
  part(std::max(in1, 0.0), 1, false);
  if (best > cutoff) return best;  // the caller has a nearer one
  if (closest) {
    *closest = best_s;
    gap(best_s);
    if (q_closest) *q_closest = qq;
  }
  // The stretch within `flat` of the least gap: [left, right] (a sublevel set of a convex function).
  const double length = (b - a).norm();
  const double step = length > 0 ? std::min(1.0, 1e-4 / length) : 1.0;  // 0.1 mm
  double left = best_s, right = best_s;
  if (length > 0 && (gap(std::max(0.0, best_s - step)) <= best + flat || gap(std::min(1.0, best_s + step)) <= best + flat)) {
    auto edge = [&](double inside, double outside) {
      if (gap(outside) <= best + flat) return outside;
      for (int it = 0; it < 24; ++it) {
        const double mid = 0.5 * (inside + outside);
        (gap(mid) <= best + flat ? inside : outside) = mid;
      }
      return inside;
    };
    left = edge(best_s, 0.0), right = edge(best_s, 1.0);
  }
  if (stretch_lo) *stretch_lo = left, *stretch_hi = right;
  *s = 0.5 * (left + right);
  gap(*s);
  *q = qq;
  *n = nn;
  return best;
}

/// A slider: a movable box upright on a static plane.
struct Slider {
  int body = -1;
  V2 half;                 // half extents of its footprint along its footprint axes
  double z_lo = 0, z_hi = 0;
  double theta0 = 0;       // yaw of the footprint's first axis at the start
  Eigen::Matrix3d R0;      // orientation at the start
  double z = 0;            // centre height (put down on the plane)
  double c = 0;            // limit-surface length m_max / f_max
  double f_max = 0;        // mu_support m g
  double friction = 0;     // its own friction (against another slider: the larger)
};

/// A static box upright on the plane: a fixed obstacle.
struct Obstacle {
  int body = -1;
  V2 centre, half;
  double theta = 0;
  double z_lo = 0, z_hi = 0;
};

/// A robot collision shape that pushes: the segment a-b (link frame, a = b for a sphere) swept by r.
struct PusherShape {
  int link = -1;
  V3 a, b;
  double radius = 0;
};

enum class Mode { kFree, kStick, kSlide };
constexpr int kJammed = 2;   // SliderMode::side of a jammed stick
constexpr int kCarried = 3;  // SliderMode::side of a line contact that carries the slider rigidly
constexpr double kSlideLimit = 0.05;  // least -n.M e of a sliding contact (see Respond)
const char* ModeName(Mode m, int side) {
  if (m == Mode::kFree) return "free";
  if (m == Mode::kStick) return side == kJammed ? "jammed" : side == kCarried ? "carried" : "stick";
  return side > 0 ? "slide+" : "slide-";
}

/// One slider's contact state between events.
struct SliderMode {
  Mode mode = Mode::kFree;
  int pusher = -1;   // < shapes: a robot shape; else shapes + slider index
  int side = 0;      // slide: +1 / -1 (the pusher slips along +t / -t, t = perp(n)); stick: 0, kJammed, kCarried
  int blocked = -1;  // obstacle index or -1
};

/// A contact's geometry and the pusher's velocity there (world plane).
struct Touch {
  double gap = INFINITY;
  V2 q = V2::Zero();  // the contact point on the slider
  V2 n = V2::UnitX(); // outward normal of the slider there (towards the pusher)
  V2 u = V2::Zero();  // the pusher's velocity at the contact
  // A line contact (a robot shape lying along a face, within kLine of touching over at least kMinLine):
  // its ends on the slider, and the pusher's planar twist (vx, vy, omega) at the slider's centre.
  bool line = false;
  V2 q0 = V2::Zero(), q1 = V2::Zero();
  Eigen::Vector3d carry = Eigen::Vector3d::Zero();
};

constexpr double kFar = 0.01;   // m: pairs further apart than this get a cheap lower bound of their gap
constexpr double kFlat = 1e-5;  // m: contacts this close to the least gap count as one line contact
constexpr double kLine = 1e-3;     // m: a shape within this of touching along a face can carry the slider
constexpr double kMinLine = 0.01;  // m: over at least this length

/// Rectangle i (centre, yaw, half extents) against rectangle j: the least gap over each one's edges
/// against the other; `touch` gets the gap, the point on i (the middle of a line contact) and i's
/// outward normal, `other` the nearest point on j (whose speed closes the gap).
void EdgesTouch(const V2& ci, double yi, const V2& hi, const V2& cj, double yj, const V2& hj, Touch* touch, V2* other) {
  auto corner = [](const V2& c, double yaw, const V2& h, int k) -> V2 {
    static constexpr int kx[] = {-1, 1, 1, -1}, ky[] = {-1, -1, 1, 1};
    return c + Rotate(yaw, V2(kx[k] * h.x(), ky[k] * h.y()));
  };
  auto none = [](double) { return 0.0; };  // unused: the whole edge is "inside"
  static constexpr double kNormalX[] = {0, 1, 0, -1}, kNormalY[] = {-1, 0, 1, 0};  // edge k: corner k to k + 1
  for (int k = 0; k < 4; ++k) {
    double s = 0;
    V2 q, n;
    // An edge of j facing i, against i (an edge facing away is never the nearest, unless they overlap deeply).
    if (Rotate(yj, V2(kNormalX[k], kNormalY[k])).dot(ci - cj) > -hi.norm()) {
      const V2 a = corner(cj, yj, hj, k), b = corner(cj, yj, hj, (k + 1) % 4);
      double sc = 0;
      const double d = SegmentRectangle(Rotate(-yi, a - ci), Rotate(-yi, b - ci), hi, 0.0, 0.0, 1.0, none, kFlat, &s, &q,
                                        &n, touch->gap, &sc);
      if (d < touch->gap) touch->gap = d, touch->q = ci + Rotate(yi, q), touch->n = Rotate(yi, n), *other = a + sc * (b - a);
    }
    // An edge of i facing j, against j.
    if (Rotate(yi, V2(kNormalX[k], kNormalY[k])).dot(cj - ci) > -hj.norm()) {
      const V2 a = corner(ci, yi, hi, k), b = corner(ci, yi, hi, (k + 1) % 4);
      double sc = 0;
      V2 qc;
      const double d = SegmentRectangle(Rotate(-yj, a - cj), Rotate(-yj, b - cj), hj, 0.0, 0.0, 1.0, none, kFlat, &s, &q,
                                        &n, touch->gap, &sc, &qc);
      if (d < touch->gap) touch->gap = d, touch->q = a + s * (b - a), touch->n = -Rotate(yj, n), *other = cj + Rotate(yj, qc);
    }
  }
}

/// The twist a contact gives, and the quantities whose sign changes are events.
struct Response {
  Eigen::Vector3d twist = Eigen::Vector3d::Zero();  // (vx, vy, omega), world
  double g_a = 1, g_b = 1, g_c = 1;                 // mode functions (see Mode slots)
  bool pushes = false;
  Mode mode = Mode::kFree;
  int side = 0;
};

class Quasistatic final : public Simulator {
 public:
  explicit Quasistatic(const QuasistaticOptions& o) : o_(o) {}

 protected:
  void DoSimulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                  const StopCondition& stop, Rollout* rollout) const override;

 private:
  QuasistaticOptions o_;
};

// Everything one simulation needs; CVODE's user data.
class Run {
 public:
  Run(const QuasistaticOptions& o, const Scene& scene, const Trajectory& trajectory, Rollout* rollout)
      : o_(o), scene_(scene), trajectory_(trajectory), rollout_(rollout) {}

  void Simulate(const Observation& observe, const StopCondition& stop);

 private:
  // --- set-up ---
  void FindSliders();
  void FindPushers();
  void SamplePushers();
  // --- model ---
  int shapes() const { return static_cast<int>(shapes_.size()); }
  int sliders() const { return static_cast<int>(sliders_.size()); }
  V2 Centre(const double* y, int i) const { return {y[3 * i], y[3 * i + 1]}; }
  double Yaw(const double* y, int i) const { return y[3 * i + 2]; }
  Touch ShapeTouch(const double* y, int i, int k, double t) const;
  Touch SliderTouch(const double* y, int i, int j, const std::vector<Eigen::Vector3d>& twists) const;
  Touch ObstacleTouch(const double* y, int i, int w) const;
  Touch PusherTouch(const double* y, int i, int pusher, double t, const std::vector<Eigen::Vector3d>& twists) const {
    return pusher < shapes() ? ShapeTouch(y, i, pusher, t) : SliderTouch(y, i, pusher - shapes(), twists);
  }
  double Friction(int i, int pusher) const;
  Response Respond(const double* y, int i, const Touch& touch, double mu, Mode mode, int side) const;
  Eigen::Vector3d Block(double t, const double* y, int i, int b, const Eigen::Vector3d& twist, double* release) const;
  // Blockers: the obstacles, then the robot's shapes (a second shape touching a pushed slider).
  int blockers() const { return static_cast<int>(obstacles_.size()) + shapes(); }
  Touch BlockerTouch(double t, const double* y, int i, int b) const {
    const int o = static_cast<int>(obstacles_.size());
    return b < o ? ObstacleTouch(y, i, b) : ShapeTouch(y, i, b - o, t);
  }
  int BlockerSlot(int b) const {  // its gap root's slot
    const int o = static_cast<int>(obstacles_.size());
    return b < o ? shapes() + sliders() + b : b - o;
  }
  std::string BlockerName(int b) const {
    const int o = static_cast<int>(obstacles_.size());
    return b < o ? scene_.bodies()[obstacles_[b].body].name : scene_.robot().links()[shapes_[b - o].link].name;
  }
  void Twists(double t, const double* y, std::vector<Eigen::Vector3d>* twists, std::vector<double>* g) const;
  void Classify(double t, const double* y, const std::vector<int>& fired);
  void Levels(double t, const double* y);
  double NormalForce(int i, const Touch& touch, const Eigen::Vector3d& twist) const;
  int RootsPerSlider() const { return shapes() + sliders() + static_cast<int>(obstacles_.size()) + 4; }
  // --- CVODE callbacks ---
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* self);
  static int Roots(double t, N_Vector y, double* g, void* self);
  static void Quiet(int, const char*, const char*, char*, void*) {}
  // --- output ---
  void Record(int step, const double* y, const Observation& observe, Scene* moved);
  bool StepNeedsIntegration(int step) const;
  void ShapeAt(int k, double t, V3* a, V3* b, V3* va, V3* vb) const;

  const QuasistaticOptions& o_;
  const Scene& scene_;
  const Trajectory& trajectory_;
  Rollout* rollout_;
  std::vector<Slider> sliders_;
  std::vector<Obstacle> obstacles_;
  std::vector<PusherShape> shapes_;
  std::vector<std::vector<V3>> ends_;    // per sample: 2 world points per shape
  std::vector<std::vector<V3>> speeds_;  // and their velocities
  double h_ = 0;                        // sample spacing (s)
  N_Vector y_ = nullptr;                // the sliders' state (x, y, yaw) each
  std::vector<SliderMode> modes_;
  std::vector<double> level_;           // per gap root: added to the gap; NaN: the root is off
  std::vector<int> order_;              // sliders in contact, each after its pusher slider
  std::vector<std::string> notes_;
  std::ostringstream events_;
  int event_count_ = 0;
  const StopCondition* stop_ = nullptr;
  bool stopped_ = false;
  long steps_taken_ = 0;
  mutable long rhs_calls_ = 0, root_calls_ = 0, restarts_ = 0, classify_calls_ = 0;
  // Contact bookkeeping per observed pair, per step.
  std::vector<int> open_;
  std::vector<std::vector<double>> forces_;
  std::vector<char> force_known_;
};

void Run::FindSliders() {
  const std::vector<Body>& bodies = scene_.bodies();
  // The static planes facing up, by height.
  std::vector<const Body*> planes;
  for (const Body& b : bodies) {
    if (b.shape == Body::Shape::kPlane && b.pose.R.col(2).z() > 1 - 1e-9) planes.push_back(&b);
  }
  for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
    const Body& b = bodies[bi];
    if (b.shape == Body::Shape::kPlane) continue;
    const bool movable = b.mass > 0;
    int up = -1;
    if (b.shape == Body::Shape::kBox) {
      for (int k = 0; k < 3; ++k) {
        if (std::abs(b.pose.R.col(k).z()) > 1 - 1e-6) up = k;
      }
    }
    if (up < 0) {
      if (movable) notes_.push_back("'" + b.name + "' is not a box standing upright: not moved");
      continue;
    }
    const int ax = (up + 1) % 3, ay = (up + 2) % 3;
    const double half_height = b.size[up] / 2;
    const V3 axis_x = b.pose.R.col(ax);
    if (!movable) {
      Obstacle w;
      w.body = static_cast<int>(bi);
      w.centre = b.pose.p.head<2>();
      w.half = V2(b.size[ax] / 2, b.size[ay] / 2);
      w.theta = std::atan2(axis_x.y(), axis_x.x());
      w.z_lo = b.pose.p.z() - half_height;
      w.z_hi = b.pose.p.z() + half_height;
      obstacles_.push_back(w);
      continue;
    }
    const Body* support = nullptr;
    for (const Body* p : planes) {
      const double above = b.pose.p.z() - half_height - p->pose.p.z();
      if (above <= o_.drop_tolerance && above >= -half_height && (!support || p->pose.p.z() > support->pose.p.z())) {
        support = p;
      }
    }
    if (support == nullptr) {
      notes_.push_back("'" + b.name + "' stands on no static plane: not moved");
      continue;
    }
    Slider s;
    s.body = static_cast<int>(bi);
    s.half = V2(b.size[ax] / 2, b.size[ay] / 2);
    if (!(s.half.x() > 0 && s.half.y() > 0)) {
      notes_.push_back("'" + b.name + "' has no footprint: not moved");
      continue;
    }
    s.z = support->pose.p.z() + half_height;
    s.z_lo = support->pose.p.z();
    s.z_hi = s.z + half_height;
    s.theta0 = std::atan2(axis_x.y(), axis_x.x());
    s.R0 = b.pose.R;
    s.c = o_.support == Support::kCorners ? std::hypot(b.size[ax], b.size[ay]) / 2
                                           : RectangleLimitLength(b.size[ax], b.size[ay]);
    s.f_max = support->friction * b.mass * o_.gravity;
    s.friction = b.friction;
    sliders_.push_back(s);
  }
}

void Run::FindPushers() {
  const RobotModel& robot = scene_.robot();
  std::vector<int> links;
  if (!o_.contact_links.empty()) {
    for (const std::string& name : o_.contact_links) links.push_back(robot.LinkIndex(name));
  } else {
    links = robot.EndEffectorLinks();
  }
  for (int link : links) {
    for (const CollisionShape& s : robot.links()[link].collisions) {
      PusherShape p;
      p.link = link;
      V3 axis = s.origin.R.col(2) * (s.length / 2);
      p.radius = s.radius;
      if (s.type == CollisionShape::Type::kSphere) axis.setZero();
      if (s.type == CollisionShape::Type::kBox) {  // a capsule along its longest edge
        int longest = 0;
        for (int k = 1; k < 3; ++k) {
          if (s.size[k] > s.size[longest]) longest = k;
        }
        double r = 0;
        for (int k = 0; k < 3; ++k) {
          if (k != longest) r = std::max(r, s.size[k] / 2);
        }
        p.radius = r;
        axis = s.origin.R.col(longest) * std::max(0.0, s.size[longest] / 2 - r);
      }
      p.a = s.origin.p - axis;
      p.b = s.origin.p + axis;
      shapes_.push_back(p);
    }
  }
}

// The shapes' world segments, and their velocities, at every sample of the reference (trajectory
// step k at (k + 1) dt); between samples a cubic Hermite curve, so the pusher's path is C1 like
// the reference and the integrator need not restart at the samples.
void Run::SamplePushers() {
  const int samples = trajectory_.steps * o_.substeps + 1;
  h_ = trajectory_.dt / o_.substeps;
  ends_.assign(static_cast<std::size_t>(samples), {});
  speeds_.assign(static_cast<std::size_t>(samples), {});
  if (shapes_.empty()) return;
  const ServoReference reference(scene_.q(), trajectory_);
  const RobotModel& robot = scene_.robot();
  Eigen::VectorXd q, v;
  std::vector<Pose> poses;
  auto ends_at = [&](double time, std::vector<V3>* out) {
    reference.At(time, &q, &v);
    robot.LinkPoses(q.data(), &poses);
    out->clear();
    for (const PusherShape& sh : shapes_) {
      const Pose world = scene_.base() * poses[static_cast<std::size_t>(sh.link)];
      out->push_back(world * sh.a);
      out->push_back(world * sh.b);
    }
  };
  const double end = trajectory_.steps * trajectory_.dt;
  const double eps = std::min(1e-6, 0.25 * h_);
  std::vector<V3> before, after;
  for (int j = 0; j < samples; ++j) {
    const double time = j * h_;
    ends_at(time, &ends_[static_cast<std::size_t>(j)]);
    const double t0 = std::max(0.0, time - eps), t1 = std::min(end, time + eps);
    ends_at(t0, &before);
    ends_at(t1, &after);
    auto& speed = speeds_[static_cast<std::size_t>(j)];
    for (std::size_t k = 0; k < before.size(); ++k) speed.push_back((after[k] - before[k]) / (t1 - t0));
  }
}

// Shape k's segment and the velocities of its ends at time t.
void Run::ShapeAt(int k, double t, V3* a, V3* b, V3* va, V3* vb) const {
  const int j = std::clamp(static_cast<int>(std::floor(t / h_)), 0, static_cast<int>(ends_.size()) - 2);
  const double x = std::clamp((t - j * h_) / h_, 0.0, 1.0);
  const double h00 = (1 + 2 * x) * (1 - x) * (1 - x), h10 = x * (1 - x) * (1 - x), h01 = x * x * (3 - 2 * x),
               h11 = x * x * (x - 1);
  const double d00 = 6 * x * (x - 1) / h_, d10 = (1 - x) * (1 - 3 * x), d01 = -d00, d11 = x * (3 * x - 2);
  const auto& p0 = ends_[static_cast<std::size_t>(j)];
  const auto& p1 = ends_[static_cast<std::size_t>(j + 1)];
  const auto& v0 = speeds_[static_cast<std::size_t>(j)];
  const auto& v1 = speeds_[static_cast<std::size_t>(j + 1)];
  for (int e = 0; e < 2; ++e) {
    const std::size_t i = static_cast<std::size_t>(2 * k + e);
    V3& p = e == 0 ? *a : *b;
    V3& v = e == 0 ? *va : *vb;
    p = h00 * p0[i] + h10 * h_ * v0[i] + h01 * p1[i] + h11 * h_ * v1[i];
    v = d00 * p0[i] + d10 * v0[i] + d01 * p1[i] + d11 * v1[i];
  }
}

double Run::Friction(int i, int pusher) const {
  if (pusher < shapes()) return o_.pusher_friction;
  return std::max(sliders_[static_cast<std::size_t>(i)].friction,
                  sliders_[static_cast<std::size_t>(pusher - shapes())].friction);
}

Touch Run::ShapeTouch(const double* y, int i, int k, double t) const {
  Touch touch;
  const Slider& s = sliders_[static_cast<std::size_t>(i)];
  V3 a, b, va, vb;
  ShapeAt(k, t, &a, &b, &va, &vb);
  const double r = shapes_[static_cast<std::size_t>(k)].radius;
  // The segment's part within the slab [z_lo - r, z_hi + r].
  double s0 = 0, s1 = 1;
  const double dz = b.z() - a.z();
  const double lo = s.z_lo - r, hi = s.z_hi + r;
  if (std::abs(dz) < 1e-15) {
    if (a.z() < lo || a.z() > hi) return touch;
  } else {
    double u0 = (lo - a.z()) / dz, u1 = (hi - a.z()) / dz;
    if (u0 > u1) std::swap(u0, u1);
    s0 = std::max(s0, u0);
    s1 = std::min(s1, u1);
    if (s0 > s1) return touch;
  }
  const V2 centre = Centre(y, i);
  const double yaw = Yaw(y, i);
  const V3 pa = a + s0 * (b - a), pb = a + s1 * (b - a);
  const V2 la = Rotate(-yaw, pa.head<2>() - centre), lb = Rotate(-yaw, pb.head<2>() - centre);
  const double bound = (0.5 * (la + lb)).norm() - 0.5 * (la - lb).norm() - s.half.norm() - r;
  if (bound > kFar) {  // far: a lower bound will do (only its sign near zero matters)
    touch.gap = bound;
    return touch;
  }
  // The cross-section's radius at the height of p(w): r inside the slab, less over its edges.
  const double zpa = pa.z(), dzp = pb.z() - pa.z();
  auto reff = [&](double w) {
    const double z = zpa + w * dzp;
    const double out = z < s.z_lo ? s.z_lo - z : (z > s.z_hi ? z - s.z_hi : 0.0);
    return out < r ? std::sqrt(r * r - out * out) : 0.0;
  };
  double in0 = 0, in1 = 1;  // the part of the clipped segment inside the slab itself
  if (std::abs(dzp) > 1e-15) {
    double u0 = (s.z_lo - zpa) / dzp, u1 = (s.z_hi - zpa) / dzp;
    if (u0 > u1) std::swap(u0, u1);
    in0 = std::max(0.0, u0), in1 = std::min(1.0, u1);
  } else if (zpa < s.z_lo || zpa > s.z_hi) {
    in0 = 1, in1 = 0;
  }
  double w = 0;
  V2 q, n;
  double w_closest = 0;
  touch.gap = SegmentRectangle(la, lb, s.half, r, in0, in1, reff, kFlat, &w, &q, &n, INFINITY, &w_closest);
  // The force acts in the middle of a line contact; the gap closes at the nearest point's speed.
  const double param = s0 + w_closest * (s1 - s0);
  touch.q = centre + Rotate(yaw, q);
  touch.n = Rotate(yaw, n);
  touch.u = ((1 - param) * va + param * vb).head<2>();
  // The shape's planar twist, from its ends' velocities (a shape standing upright has none: no line).
  const V2 a2 = a.head<2>(), d2 = b.head<2>() - a2;
  if (d2.squaredNorm() > 1e-8) {
    const V2 va2 = va.head<2>(), vb2 = vb.head<2>();
    const double omega = Cross(d2, vb2 - va2) / d2.squaredNorm();
    touch.carry = Eigen::Vector3d(0, 0, omega);
    touch.carry.head<2>() = va2 + omega * Perp(centre - a2);
    if (o_.line_contacts && touch.gap < kLine && (lb - la).norm() >= kMinLine) {
      double lo = 0, hi = 0, w_line = 0;
      V2 q_line, n_line, q_lo, q_hi, n_lo, n_hi;
      SegmentRectangle(la, lb, s.half, r, in0, in1, reff, kLine - touch.gap, &w_line, &q_line, &n_line, INFINITY,
                       nullptr, nullptr, &lo, &hi);
      PointRectangle(la + lo * (lb - la), s.half, &q_lo, &n_lo);
      PointRectangle(la + hi * (lb - la), s.half, &q_hi, &n_hi);
      if ((q_hi - q_lo).norm() >= kMinLine && n_lo.dot(n_hi) > 0.999 && n_lo.dot(n) > 0.999) {
        touch.line = true;
        touch.q0 = centre + Rotate(yaw, q_lo);
        touch.q1 = centre + Rotate(yaw, q_hi);
      }
    }
  }
  // A shape dipping over (or rising from) the slider's top or bottom edge widens (narrows) its
  // cross-section: that closes (opens) the gap as a motion along -n would.
  const double z = a.z() + param * dz;
  const double out = z < s.z_lo ? s.z_lo - z : (z > s.z_hi ? z - s.z_hi : 0.0);
  if (out > 0 && out < r) {
    const double zdot = (1 - param) * va.z() + param * vb.z();
    const double out_dot = z < s.z_lo ? -zdot : zdot;
    touch.u -= touch.n * (-out * out_dot / std::sqrt(r * r - out * out));
  }
  return touch;
}

Touch Run::SliderTouch(const double* y, int i, int j, const std::vector<Eigen::Vector3d>& twists) const {
  Touch touch;
  const Slider& si = sliders_[static_cast<std::size_t>(i)];
  const Slider& sj = sliders_[static_cast<std::size_t>(j)];
  if (std::min(si.z_hi, sj.z_hi) <= std::max(si.z_lo, sj.z_lo)) return touch;
  const V2 ci = Centre(y, i), cj = Centre(y, j);
  const double yi = Yaw(y, i), yj = Yaw(y, j);
  if ((ci - cj).norm() > si.half.norm() + sj.half.norm() + kFar) {
    touch.gap = (ci - cj).norm() - si.half.norm() - sj.half.norm();
    return touch;
  }
  V2 pusher_point = V2::Zero();
  EdgesTouch(ci, yi, si.half, cj, yj, sj.half, &touch, &pusher_point);
  const Eigen::Vector3d& vj = twists[static_cast<std::size_t>(j)];
  touch.u = vj.head<2>() + vj.z() * Perp(pusher_point - cj);
  return touch;
}

Touch Run::ObstacleTouch(const double* y, int i, int w) const {
  Touch touch;
  const Slider& s = sliders_[static_cast<std::size_t>(i)];
  const Obstacle& o = obstacles_[static_cast<std::size_t>(w)];
  if (std::min(s.z_hi, o.z_hi) <= std::max(s.z_lo, o.z_lo)) return touch;
  const double bound = (Centre(y, i) - o.centre).norm() - s.half.norm() - o.half.norm();
  if (bound > kFar) {
    touch.gap = bound;
    return touch;
  }
  V2 obstacle_point;
  EdgesTouch(Centre(y, i), Yaw(y, i), s.half, o.centre, o.theta, o.half, &touch, &obstacle_point);
  return touch;
}

// The limit-surface response of slider i to a pusher at `touch`: sticking, V = A J^T (J A J^T)^-1 u;
// sliding on side s, V = k A J^T e with e = -n + s mu t on the friction cone's edge and k from the
// normal velocity. u carries the gap's stabilisation.
Response Run::Respond(const double* y, int i, const Touch& touch, double mu, Mode mode, int side) const {
  const Slider& s = sliders_[static_cast<std::size_t>(i)];
  const double c2 = s.c * s.c;
  const V2 r = touch.q - Centre(y, i);
  const V2& n = touch.n;
  const V2 t = Perp(n);
  const V2 u = touch.u + n * (touch.gap / o_.stabilization_time);
  Eigen::Matrix2d M;
  M << 1 + r.y() * r.y() / c2, -r.x() * r.y() / c2, -r.x() * r.y() / c2, 1 + r.x() * r.x() / c2;
  auto twist_of = [&](const V2& f) { return Eigen::Vector3d(f.x(), f.y(), Cross(r, f) / c2); };
  const double approach = -n.dot(touch.u);  // the pusher's speed into the slider (at rest)
  // Carried by a line contact: the slider moves with the pusher's planar twist (two sticking points
  // fix all three of its coordinates), while the wrench that takes, A^-1 V, lies in the friction
  // cones of the line's two ends.
  auto carry = [&](bool* consistent) {
    Response out;
    out.mode = Mode::kStick;
    out.side = kCarried;
    out.twist = touch.carry;
    out.twist.head<2>() += n * (touch.gap / o_.stabilization_time);
    out.g_c = approach;
    out.pushes = approach > 0;
    if (consistent) {
      const Eigen::Vector3d F(out.twist.x(), out.twist.y(), c2 * out.twist.z());
      Eigen::Matrix<double, 3, 4> W;
      int k = 0;
      for (const V2& q : {touch.q0, touch.q1}) {
        for (int sd : {-1, 1}) {
          const V2 f = -n + sd * mu * t;
          W.col(k++) = Eigen::Vector3d(f.x(), f.y(), Cross(q - Centre(y, i), f));
        }
      }
      bool inside = false;  // F = W lambda, lambda >= 0: some three generators hold it
      for (int skip = 0; skip < 4 && !inside; ++skip) {
        Eigen::Matrix3d T;
        for (int c = 0, col = 0; c < 4; ++c) {
          if (c != skip) T.col(col++) = W.col(c);
        }
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(T);
        if (!lu.isInvertible()) continue;
        const Eigen::Vector3d lambda = lu.solve(F);
        inside = (lambda.array() >= -1e-12 * lambda.cwiseAbs().maxCoeff()).all();
      }
      *consistent = out.pushes && inside;
    }
    return out;
  };
  // Sticking (or jammed: no quasi-static solution on the cone, the pusher carries the slider).
  auto stick = [&](bool jammed, bool* consistent) {
    Response out;
    const V2 f = M.ldlt().solve(u);
    const double fn = -n.dot(f), ft = t.dot(f);
    out.mode = Mode::kStick;
    out.side = jammed ? kJammed : 0;
    out.twist = twist_of(f);
    if (jammed) {
      out.g_c = approach;
      out.pushes = approach > 0;
    } else {
      out.g_a = mu * fn - ft;
      out.g_b = mu * fn + ft;
      out.g_c = fn;
      out.pushes = fn > 0;
    }
    if (consistent) *consistent = fn > 0 && std::abs(ft) <= mu * fn;
    return out;
  };
  auto slide = [&](int sd, bool* consistent) {
    Response out;
    const V2 e = -n + sd * mu * t;
    // -n.M e > 0 for a push on the cone's edge e to move the contact point away from the pusher; as
    // it nears 0 the sliding solution ceases to exist (the speed it needs grows without bound): below
    // kSlideLimit the slider jams instead.
    const double denominator = -n.dot(M * e);
    const double k = denominator > 0 ? -n.dot(u) / denominator : 0.0;
    out.mode = Mode::kSlide;
    out.side = sd;
    out.twist = k * twist_of(e);
    const V2 material = out.twist.head<2>() + out.twist.z() * Perp(r);
    out.g_a = sd * t.dot(u - material);     // the slip along the side's direction; reverses -> stick
    out.g_b = denominator - kSlideLimit;    // the sliding solution ends -> jammed
    out.g_c = -n.dot(u);                    // the push vanishes -> separation
    out.pushes = k > 0;
    if (consistent) *consistent = k > 0 && out.g_a >= 0 && denominator >= kSlideLimit;
    return out;
  };
  if (mode == Mode::kStick) return side == kCarried ? carry(nullptr) : stick(side == kJammed, nullptr);
  if (mode == Mode::kSlide) return slide(side, nullptr);
  // Decide: the mode whose force and slip agree.
  if (!(approach > 0)) return Response{};
  bool ok = false;
  Response out;
  if (touch.line) {  // found only with line_contacts on
    out = carry(&ok);
    if (ok) return out;
  }
  out = stick(false, &ok);
  if (ok) return out;
  const int first = t.dot(M.ldlt().solve(u)) > 0 ? 1 : -1;
  for (int sd : {first, -first}) {
    out = slide(sd, &ok);
    if (ok) return out;
  }
  return stick(true, nullptr);
}

// The twist of slider i held off obstacle w: the part moving its contact point into w removed in
// the limit surface's metric (A). `release` gets the unconstrained approach speed minus the gap's
// stabilisation; below zero the slider leaves the obstacle.
Eigen::Vector3d Run::Block(double t, const double* y, int i, int b, const Eigen::Vector3d& twist, double* release) const {
  const Touch touch = BlockerTouch(t, y, i, b);
  const Slider& s = sliders_[static_cast<std::size_t>(i)];
  const V2 r = touch.q - Centre(y, i);
  const Eigen::Vector3d jn(touch.n.x(), touch.n.y(), Cross(r, touch.n));  // J^T n
  // How fast the slider's contact point runs into the blocker (which moves at u along n).
  const double approach = jn.dot(twist) - touch.n.dot(touch.u) - touch.gap / o_.stabilization_time;
  if (release) *release = approach;
  if (!std::isfinite(touch.gap) || approach <= 0) return twist;
  const Eigen::Vector3d a_jn(jn.x(), jn.y(), jn.z() / (s.c * s.c));
  return twist - a_jn * (approach / jn.dot(a_jn));
}

double Run::NormalForce(int i, const Touch& touch, const Eigen::Vector3d& twist) const {
  const Slider& s = sliders_[static_cast<std::size_t>(i)];
  const double norm = std::sqrt(twist.x() * twist.x() + twist.y() * twist.y() + s.c * s.c * twist.z() * twist.z());
  if (!(norm > 0)) return 0;
  const V2 f = s.f_max * twist.head<2>() / norm;  // the wrench on the limit surface, its force part
  return std::max(0.0, -touch.n.dot(f));
}

// Every slider's twist in the frozen modes, pushers first; with g, the root functions.
void Run::Twists(double t, const double* y, std::vector<Eigen::Vector3d>* twists, std::vector<double>* g) const {
  twists->assign(static_cast<std::size_t>(sliders()), Eigen::Vector3d::Zero());
  const int per = RootsPerSlider();
  if (g) g->assign(static_cast<std::size_t>(per * sliders()), 1.0);
  for (int i : order_) {
    const SliderMode& m = modes_[static_cast<std::size_t>(i)];
    const Touch touch = PusherTouch(y, i, m.pusher, t, *twists);
    const Response r = Respond(y, i, touch, Friction(i, m.pusher), m.mode, m.side);
    Eigen::Vector3d twist = r.twist;
    double release = 1;
    if (m.blocked >= 0) twist = Block(t, y, i, m.blocked, twist, &release);
    (*twists)[static_cast<std::size_t>(i)] = twist;
    if (g) {
      double* gi = g->data() + static_cast<std::size_t>(per * i) + shapes() + sliders() + obstacles_.size();
      gi[0] = r.g_a;
      gi[1] = r.g_b;
      gi[2] = r.g_c;
      gi[3] = m.blocked >= 0 ? release : 1.0;
    }
  }
  if (!g) return;
  for (int i = 0; i < sliders(); ++i) {
    const SliderMode& m = modes_[static_cast<std::size_t>(i)];
    double* gi = g->data() + static_cast<std::size_t>(per * i);
    const double* level = level_.data() + static_cast<std::size_t>(per * i);
    auto set = [&](int slot, const auto& gap) {
      if (!std::isnan(level[slot])) gi[slot] = gap() + level[slot];
    };
    if (m.mode == Mode::kFree) {  // onset: the gap to every pusher that can move
      for (int k = 0; k < shapes(); ++k) set(k, [&] { return ShapeTouch(y, i, k, t).gap; });
      for (int j = 0; j < sliders(); ++j) {
        if (j != i && modes_[static_cast<std::size_t>(j)].mode != Mode::kFree) {
          set(shapes() + j, [&] { return SliderTouch(y, i, j, *twists).gap; });
        }
      }
    } else if (m.blocked < 0) {  // a moving slider reaching an obstacle, or another of the robot's shapes
      for (int b = 0; b < blockers(); ++b) {
        if (BlockerSlot(b) != m.pusher) set(BlockerSlot(b), [&] { return BlockerTouch(t, y, i, b).gap; });
      }
    }
  }
}

// Decides every slider's mode at time t from the state, the pusher's velocity in the current piece
// and the root functions that fired (`fired`: per root, nonzero when it did).
void Run::Classify(double t, const double* y, const std::vector<int>& fired) {
  ++classify_calls_;
  const int per = RootsPerSlider();
  auto hit = [&](int i, int slot) {
    return !fired.empty() && fired[static_cast<std::size_t>(per * i + slot)] != 0;
  };
  const int mode_slot = shapes() + sliders() + static_cast<int>(obstacles_.size());
  std::vector<SliderMode> next(static_cast<std::size_t>(sliders()));
  std::vector<char> decided(static_cast<std::size_t>(sliders()), 0);
  std::vector<Eigen::Vector3d> twists(static_cast<std::size_t>(sliders()), Eigen::Vector3d::Zero());
  std::vector<int> order;
  for (int pass = 0; pass <= sliders(); ++pass) {
    bool progress = false;
    for (int i = 0; i < sliders(); ++i) {
      if (decided[static_cast<std::size_t>(i)]) continue;
      const SliderMode& old = modes_[static_cast<std::size_t>(i)];
      // The candidates, nearest first; the current pusher first of all.
      std::vector<std::pair<double, int>> candidates;
      bool waiting = false;
      const int pushers = shapes() + sliders();
      for (int p = 0; p < pushers; ++p) {
        if (p == shapes() + i) continue;
        if (p >= shapes() && !decided[static_cast<std::size_t>(p - shapes())]) {
          // Its motion is not known yet: wait for it if it touches (the last pass decides anyway).
          if (pass < sliders() && SliderTouch(y, i, p - shapes(), twists).gap <= o_.pass_through_depth) waiting = true;
          continue;
        }
        if (p >= shapes()) {  // no cycles: a slider pushed (through others) by i cannot push i
          int up = p - shapes();
          bool cycle = false;
          for (int hop = 0; hop <= sliders() && up >= 0; ++hop) {
            const SliderMode& mu = next[static_cast<std::size_t>(up)];
            if (mu.mode == Mode::kFree || mu.pusher < shapes()) break;
            up = mu.pusher - shapes();
            if (up == i) cycle = true;
          }
          if (cycle || next[static_cast<std::size_t>(p - shapes())].mode == Mode::kFree) continue;
        }
        const Touch touch = PusherTouch(y, i, p, t, twists);
        const bool current = old.mode != Mode::kFree && old.pusher == p;
        const double keep = current ? std::max(o_.onset_tolerance, o_.pass_through_depth) : o_.onset_tolerance;
        if (touch.gap > keep) continue;
        if (touch.gap < -o_.pass_through_depth) {
          const std::string what = p < shapes() ? "a shape of '" + scene_.robot().links()[shapes_[p].link].name + "'"
                                                : "'" + scene_.bodies()[sliders_[p - shapes()].body].name + "'";
          const std::string note = what + " passed through '" + scene_.bodies()[sliders_[i].body].name + "'";
          if (std::find(notes_.begin(), notes_.end(), note) == notes_.end()) notes_.push_back(note);
          continue;
        }
        candidates.push_back({current ? -INFINITY : touch.gap, p});
      }
      if (waiting) continue;
      std::sort(candidates.begin(), candidates.end());
      SliderMode m;
      Eigen::Vector3d twist = Eigen::Vector3d::Zero();
      for (const auto& [gap, p] : candidates) {
        const Touch touch = PusherTouch(y, i, p, t, twists);
        Mode forced = Mode::kFree;
        int side = 0;
        const bool current = old.mode != Mode::kFree && old.pusher == p;
        const bool jammed = old.mode == Mode::kStick && (old.side == kJammed || old.side == kCarried);
        if (current && old.mode == Mode::kStick && !jammed && (hit(i, mode_slot) || hit(i, mode_slot + 1))) {
          forced = Mode::kSlide;
          side = hit(i, mode_slot) ? 1 : -1;
        } else if (current && hit(i, mode_slot + 2)) {
          continue;  // separated from this pusher
        } else if (current && old.mode == Mode::kSlide && hit(i, mode_slot)) {
          forced = Mode::kStick;
        }  // else (the sliding solution ended, or no root): decide
        Response r = Respond(y, i, touch, Friction(i, p), forced, side);
        if (forced != Mode::kFree && !r.pushes) r = Respond(y, i, touch, Friction(i, p), Mode::kFree, 0);
        if (!r.pushes) continue;
        m.mode = r.mode;
        m.side = r.side;
        m.pusher = p;
        twist = r.twist;
        break;
      }
      if (m.mode != Mode::kFree) {  // an obstacle, or a second shape of the robot, in the way
        const bool released = old.blocked >= 0 && hit(i, mode_slot + 3);
        double best = INFINITY;
        for (int b = 0; b < blockers(); ++b) {
          if ((released && b == old.blocked) || BlockerSlot(b) == m.pusher) continue;
          const double gap = BlockerTouch(t, y, i, b).gap;
          const bool kept = b == old.blocked && old.mode != Mode::kFree;
          const bool reached = gap <= o_.onset_tolerance || (kept && gap <= o_.pass_through_depth);
          if (!reached || gap < -o_.pass_through_depth) continue;
          double approach = 0;
          Block(t, y, i, b, twist, &approach);
          if (approach > 0 && gap < best) best = gap, m.blocked = b;
        }
        if (m.blocked >= 0) twist = Block(t, y, i, m.blocked, twist, nullptr);
        order.push_back(i);
      }
      next[static_cast<std::size_t>(i)] = m;
      twists[static_cast<std::size_t>(i)] = twist;
      decided[static_cast<std::size_t>(i)] = 1;
      progress = true;
    }
    if (!progress && std::all_of(decided.begin(), decided.end(), [](char d) { return d != 0; })) break;
  }
  if (o_.report_events) {
    for (int i = 0; i < sliders(); ++i) {
      const SliderMode& a = modes_[static_cast<std::size_t>(i)];
      const SliderMode& b = next[static_cast<std::size_t>(i)];
      if (a.mode == b.mode && a.side == b.side && a.pusher == b.pusher && a.blocked == b.blocked) continue;
      char time[32];
      std::snprintf(time, sizeof time, "%.9f", t);
      events_ << "t=" << time << " " << scene_.bodies()[sliders_[i].body].name << " " << ModeName(b.mode, b.side);
      if (b.mode != Mode::kFree) {
        if (b.pusher < shapes()) {
          events_ << " by " << scene_.robot().links()[shapes_[b.pusher].link].name << " shape " << b.pusher;
        } else {
          events_ << " by " << scene_.bodies()[sliders_[b.pusher - shapes()].body].name;
        }
      }
      if (b.blocked >= 0) events_ << " against " << BlockerName(b.blocked);
      events_ << "; ";
    }
  }
  const std::vector<SliderMode> before = std::move(modes_);
  modes_ = std::move(next);
  order_ = std::move(order);
  Levels(t, y);
  // A gap root that fired without changing its slider's mode (a pair closing that does not push,
  // or a pusher the decision ruled out) stays off until the next decision at a step: no chatter.
  for (int i = 0; i < sliders() && !fired.empty(); ++i) {
    const SliderMode &x = before[static_cast<std::size_t>(i)], &z = modes_[static_cast<std::size_t>(i)];
    if (x.mode != z.mode || x.pusher != z.pusher || x.blocked != z.blocked) continue;
    for (int slot = 0; slot < mode_slot; ++slot) {
      if (hit(i, slot)) level_[static_cast<std::size_t>(per * i + slot)] = NAN;
    }
  }
}

// The gap roots measure from where each pair is now: a pair already touching (or a little inside)
// fires as soon as it closes by onset_tolerance more; one deeper than pass_through_depth is off
// (it passes through) until a later decision finds it apart.
void Run::Levels(double t, const double* y) {
  const int per = RootsPerSlider();
  level_.assign(static_cast<std::size_t>(per * sliders()), NAN);
  const std::vector<Eigen::Vector3d> twists(static_cast<std::size_t>(sliders()), Eigen::Vector3d::Zero());  // gaps need no motion
  auto level = [&](double gap) { return gap < -o_.pass_through_depth ? NAN : std::max(0.0, o_.onset_tolerance - gap); };
  for (int i = 0; i < sliders(); ++i) {
    const SliderMode& m = modes_[static_cast<std::size_t>(i)];
    double* li = level_.data() + static_cast<std::size_t>(per * i);
    if (m.mode == Mode::kFree) {
      for (int k = 0; k < shapes(); ++k) li[k] = level(ShapeTouch(y, i, k, t).gap);
      for (int j = 0; j < sliders(); ++j) {
        if (j != i && modes_[static_cast<std::size_t>(j)].mode != Mode::kFree) li[shapes() + j] = level(SliderTouch(y, i, j, twists).gap);
      }
    } else if (m.blocked < 0) {
      for (int b = 0; b < blockers(); ++b) {
        if (BlockerSlot(b) != m.pusher) li[BlockerSlot(b)] = level(BlockerTouch(t, y, i, b).gap);
      }
    }
  }
}

int Run::Rhs(double t, N_Vector y, N_Vector ydot, void* self) {
  auto* run = static_cast<Run*>(self);
  // The stop condition, now and then: a stiff stretch cannot hold the call for long.
  if ((++run->rhs_calls_ & 1023) == 0 && run->stop_ != nullptr && run->stop_->StopRequested()) {
    run->stopped_ = true;
    return -1;
  }
  std::vector<Eigen::Vector3d> twists;
  run->Twists(t, N_VGetArrayPointer(y), &twists, nullptr);
  double* out = N_VGetArrayPointer(ydot);
  for (int i = 0; i < run->sliders(); ++i) {
    for (int k = 0; k < 3; ++k) out[3 * i + k] = twists[static_cast<std::size_t>(i)][k];
  }
  for (int i = 0; i < 3 * run->sliders(); ++i) {
    if (!std::isfinite(out[i])) return 1;  // recoverable: CVODE tries a smaller step
  }
  return 0;
}

int Run::Roots(double t, N_Vector y, double* g, void* self) {
  auto* run = static_cast<Run*>(self);
  ++run->root_calls_;
  std::vector<Eigen::Vector3d> twists;
  std::vector<double> values;
  run->Twists(t, N_VGetArrayPointer(y), &twists, &values);
  for (std::size_t k = 0; k < values.size(); ++k) g[k] = std::isfinite(values[k]) ? values[k] : 1.0;
  return 0;
}

// A conservative test: nothing moves now, and no robot shape comes near a slider during the
// trajectory step (its samples, each shape's reach grown by its travel between them).
bool Run::StepNeedsIntegration(int step) const {
  for (const SliderMode& m : modes_) {
    if (m.mode != Mode::kFree) return true;
  }
  const double* y = N_VGetArrayPointer(y_);
  for (int j = step * o_.substeps; j <= (step + 1) * o_.substeps && j + 1 < static_cast<int>(ends_.size()); ++j) {
    const auto& e0 = ends_[static_cast<std::size_t>(j)];
    const auto& e1 = ends_[static_cast<std::size_t>(j + 1)];
    for (int k = 0; k < shapes(); ++k) {
      const V3 mid = 0.25 * (e0[2 * k] + e0[2 * k + 1] + e1[2 * k] + e1[2 * k + 1]);
      double reach = 0;
      for (const V3& p : {e0[2 * k], e0[2 * k + 1], e1[2 * k], e1[2 * k + 1]}) reach = std::max(reach, (p - mid).norm());
      // The Hermite curve may bulge past its samples by about h |v| / 4.
      reach = 1.5 * reach + shapes_[static_cast<std::size_t>(k)].radius + kFar;
      for (int i = 0; i < sliders(); ++i) {
        const Slider& s = sliders_[static_cast<std::size_t>(i)];
        const double dz = mid.z() < s.z_lo ? s.z_lo - mid.z() : (mid.z() > s.z_hi ? mid.z() - s.z_hi : 0.0);
        if (dz > reach) continue;
        if ((mid.head<2>() - Centre(y, i)).norm() - s.half.norm() <= reach) return true;
      }
    }
  }
  return false;
}

void Run::Record(int step, const double* y, const Observation& observe, Scene* moved) {
  for (int i = 0; i < sliders(); ++i) {
    const Slider& s = sliders_[static_cast<std::size_t>(i)];
    Body& b = moved->mutable_bodies()[static_cast<std::size_t>(s.body)];
    b.pose.p = V3(y[3 * i], y[3 * i + 1], s.z);
    b.pose.R = Eigen::AngleAxisd(Yaw(y, i) - s.theta0, V3::UnitZ()).toRotationMatrix() * s.R0;
  }
  const double* q = trajectory_.row(step);
  for (std::size_t f = 0; f < observe.frames.size(); ++f) {
    rollout_->traces[f].poses.push_back(moved->WorldPoseAt(observe.frames[f], q));
  }
  if (observe.contact_pairs.empty()) return;
  std::vector<Eigen::Vector3d> twists;
  const double t = (step + 1) * trajectory_.dt;
  Twists(t, y, &twists, nullptr);
  auto slider_of = [&](const std::string& name) {
    for (int i = 0; i < sliders(); ++i) {
      if (scene_.bodies()[sliders_[i].body].name == name) return i;
    }
    return -1;
  };
  auto pusher_is = [&](int i, const std::string& name) {
    const SliderMode& m = modes_[static_cast<std::size_t>(i)];
    if (m.mode == Mode::kFree) return false;
    if (m.blocked >= 0 && BlockerName(m.blocked) == name) return true;
    if (m.pusher < shapes()) return scene_.robot().links()[shapes_[m.pusher].link].name == name;
    return scene_.bodies()[sliders_[m.pusher - shapes()].body].name == name;
  };
  for (std::size_t p = 0; p < observe.contact_pairs.size(); ++p) {
    const auto& [a, b] = observe.contact_pairs[p];
    bool touching = false;
    double force = NAN;
    const int ib = slider_of(b), ia = slider_of(a);
    for (const auto& [i, other] : {std::pair{ib, a}, std::pair{ia, b}}) {
      if (touching || i < 0 || !pusher_is(i, other)) continue;
      touching = true;
      const SliderMode& m = modes_[static_cast<std::size_t>(i)];
      if (m.blocked >= 0 && BlockerName(m.blocked) == other) continue;
      force = NormalForce(i, PusherTouch(y, i, m.pusher, t, twists), twists[static_cast<std::size_t>(i)]);
    }
    if (!touching && !(ia >= 0 && ib >= 0)) {  // a point (frame or link origin) near a body
      touching = PointBodySignedDistance(moved->body(b), moved->WorldPoseAt(a, q).p, nullptr) <= o_.contact_tolerance;
    }
    if (touching) {
      if (open_[p] < 0) open_[p] = step, forces_[p].clear(), force_known_[p] = 1;
      forces_[p].push_back(force);
      force_known_[p] &= std::isfinite(force) ? 1 : 0;
    }
    const bool last = step == trajectory_.steps - 1;
    if (open_[p] >= 0 && (!touching || last)) {
      ContactInterval c{a, b, open_[p], touching ? step : step - 1, {}};
      if (force_known_[p]) c.normal_force = forces_[p];
      rollout_->contacts.push_back(std::move(c));
      open_[p] = -1;
    }
  }
}

// Owners of CVODE's objects.
struct CvodeMemory {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNNonlinearSolver solver = nullptr;
  void* cvode = nullptr;
  ~CvodeMemory() {
    if (cvode) CVodeFree(&cvode);
    if (solver) SUNNonlinSolFree(solver);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

void Run::Simulate(const Observation& observe, const StopCondition& stop) {
  stop_ = &stop;
  Rollout& out = *rollout_;
  out.executed = trajectory_;
  out.bodies = scene_.bodies();
  out.final_q = trajectory_.empty() ? scene_.q()
                                    : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                          trajectory_.row(trajectory_.steps - 1), trajectory_.dofs));
  for (const std::string& f : observe.frames) out.traces.push_back(FrameTrace{f, {}});
  open_.assign(observe.contact_pairs.size(), -1);
  forces_.assign(observe.contact_pairs.size(), {});
  force_known_.assign(observe.contact_pairs.size(), 1);
  FindSliders();
  FindPushers();
  out.status = SimulationStatus::kOk;
  if (trajectory_.empty()) return;
  SamplePushers();
  Scene moved = scene_;

  CvodeMemory cv;
  const int n = 3 * std::max(1, sliders());
  const int roots = RootsPerSlider() * sliders();
  const bool integrate = sliders() > 0 && shapes() > 0;
  auto fail = [&](SimulationStatus status, const std::string& why) {
    out.status = status;
    out.message = "quasistatic: " + why;
    if (o_.report_events) out.message += "; events: " + events_.str();
  };
  if (SUNContext_Create(nullptr, &cv.context) != 0 || (cv.y = N_VNew_Serial(n, cv.context)) == nullptr) {
    return fail(SimulationStatus::kFailed, "cannot create SUNDIALS' context");
  }
  y_ = cv.y;
  double* y = N_VGetArrayPointer(cv.y);
  std::fill(y, y + n, 0.0);
  for (int i = 0; i < sliders(); ++i) {
    const Slider& s = sliders_[static_cast<std::size_t>(i)];
    const V3& p = scene_.bodies()[static_cast<std::size_t>(s.body)].pose.p;
    y[3 * i] = p.x();
    y[3 * i + 1] = p.y();
    y[3 * i + 2] = s.theta0;
  }
  modes_.assign(static_cast<std::size_t>(sliders()), SliderMode{});
  if (integrate) {
    cv.cvode = CVodeCreate(CV_ADAMS, cv.context);
    if (cv.cvode == nullptr || CVodeInit(cv.cvode, &Run::Rhs, 0.0, cv.y) != CV_SUCCESS ||
        CVodeSStolerances(cv.cvode, o_.relative_tolerance, o_.absolute_tolerance) != CV_SUCCESS ||
        CVodeSetUserData(cv.cvode, this) != CV_SUCCESS || CVodeSetErrHandlerFn(cv.cvode, &Run::Quiet, nullptr) != CV_SUCCESS ||
        (cv.solver = SUNNonlinSol_FixedPoint(cv.y, 0, cv.context)) == nullptr ||
        CVodeSetNonlinearSolver(cv.cvode, cv.solver) != CV_SUCCESS || CVodeRootInit(cv.cvode, roots, &Run::Roots) != CV_SUCCESS ||
        CVodeSetNoInactiveRootWarn(cv.cvode) != CV_SUCCESS || CVodeSetMaxNumSteps(cv.cvode, 100000) != CV_SUCCESS ||
        CVodeSetMaxStep(cv.cvode, h_) != CV_SUCCESS) {
      return fail(SimulationStatus::kFailed, "cannot set up CVODE");
    }
    std::vector<int> direction(static_cast<std::size_t>(roots), -1);
    CVodeSetRootDirection(cv.cvode, direction.data());
    Classify(0, y, {});
  }
  std::vector<int> fired(static_cast<std::size_t>(roots), 0);
  bool restart = true;
  for (int step = 0; step < trajectory_.steps; ++step) {
    if (stop.StopRequested()) {
      return fail(SimulationStatus::kStopped, "stopped at t = " + std::to_string(step * trajectory_.dt) + " s");
    }
    const double t1 = (step + 1) * trajectory_.dt;
    if (integrate && StepNeedsIntegration(step)) {
      double t = step * trajectory_.dt;
      while (t1 - t > 1e-12 * std::max(1.0, t1)) {
        if (restart) {
          long taken = 0;
          CVodeGetNumSteps(cv.cvode, &taken);
          steps_taken_ += taken;  // the steps since the last restart (ReInit zeroes the count)
          ++restarts_;
          if (CVodeReInit(cv.cvode, t, cv.y) != CV_SUCCESS) {
            return fail(SimulationStatus::kFailed, "CVODE refused a restart at t = " + std::to_string(t) + " s");
          }
          restart = false;
        }
        CVodeSetStopTime(cv.cvode, t1);
        const int flag = CVode(cv.cvode, t1, cv.y, &t, CV_NORMAL);
        long taken = 0;
        CVodeGetNumSteps(cv.cvode, &taken);
        if (steps_taken_ + taken > o_.max_steps) {
          return fail(SimulationStatus::kFailed, "more than " + std::to_string(o_.max_steps) +
                                                     " integrator steps by t = " + std::to_string(t) +
                                                     " s (a contact too stiff for the quasi-static model)");
        }
        if (flag == CV_ROOT_RETURN) {
          if (++event_count_ > o_.max_events) {
            return fail(SimulationStatus::kFailed, "more than " + std::to_string(o_.max_events) +
                                                       " contact events (chattering) by t = " + std::to_string(t) + " s");
          }
          CVodeGetRootInfo(cv.cvode, fired.data());
          Classify(t, y, fired);
          restart = true;
          continue;
        }
        if (flag < 0 && stopped_) {
          return fail(SimulationStatus::kStopped, "stopped at t = " + std::to_string(t) + " s");
        }
        if (flag < 0) {
          return fail(flag == CV_RHSFUNC_FAIL || flag == CV_REPTD_RHSFUNC_ERR ? SimulationStatus::kDiverged
                                                                              : SimulationStatus::kFailed,
                      "CVODE failed (flag " + std::to_string(flag) + ") at t = " + std::to_string(t) + " s");
        }
        break;  // the stop time
      }
    } else {
      restart = true;
    }
    for (int k = 0; k < n; ++k) {
      if (!std::isfinite(y[k])) return fail(SimulationStatus::kDiverged, "a slider's state became non-finite");
    }
    Record(step, y, observe, &moved);
    // Decide again at every step while anything moves (a jammed slider may free itself, a pusher
    // that stopped pushing without a root lets go); restart only if a mode changed.
    bool decide = integrate && !order_.empty();
    if (integrate && !decide && !restart) {  // a contact that began exactly at the step's end
      std::vector<Eigen::Vector3d> twists;
      std::vector<double> g;
      Twists(t1, y, &twists, &g);
      decide = std::any_of(g.begin(), g.end(), [](double v) { return v <= 0; }) ||
               std::any_of(level_.begin(), level_.end(), [](double v) { return std::isnan(v); });
    }
    if (decide) {
      const std::vector<SliderMode> before = modes_;
      Classify(t1, y, {});
      for (std::size_t i = 0; i < before.size(); ++i) {
        const SliderMode &x = before[i], &z = modes_[i];
        if (x.mode != z.mode || x.side != z.side || x.pusher != z.pusher || x.blocked != z.blocked) restart = true;
      }
    }
  }
  out.bodies = moved.bodies();
  std::sort(out.contacts.begin(), out.contacts.end(),
            [](const ContactInterval& x, const ContactInterval& y) { return x.first_step < y.first_step; });
  std::string message;
  for (const std::string& note : notes_) message += (message.empty() ? "" : "; ") + note;
  if (o_.report_events) {
    message += (message.empty() ? "" : "; ") + std::to_string(event_count_) + " roots, " + std::to_string(restarts_) +
               " restarts, " + std::to_string(rhs_calls_) + " right-hand sides, " + std::to_string(root_calls_) +
               " root-function calls, " + std::to_string(classify_calls_) + " decisions; events: " + events_.str();
  }
  out.message = message;
}

void Quasistatic::DoSimulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                             const StopCondition& stop, Rollout* rollout) const {
  Run(o_, scene, trajectory, rollout).Simulate(observe, stop);
}

}  // namespace
}  // namespace mops::simulators

MOPS_PLUGIN(mops::Simulator, "quasistatic",
            "Planar quasi-static pushing (limit surface, friction cone) integrated event by event with CVODE",
            mops::simulators::Quasistatic, mops::simulators::QuasistaticOptions)
