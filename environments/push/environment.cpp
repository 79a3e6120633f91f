// The pushing domain (shared/reference/mops-reference.md §3): a Panda at the edge of a table with
// six blocks (scene `blocks`: the circle and line tasks) or a red block, a wall and a target marker
// (scene `wall`). Its skill push_motion(sx, sy, ex, ey) compiles into one trajectory problem per push
// (an approach, then a straight push with the fingertips at the push height); the simulator plays
// it with the blocks in contact (mujoco), and the outcome is where the bodies and the gripper ended.
// Infeasible actions (no converged motion) stop the plan; the tasks add their penalty.
#include <boost/dll/runtime_symbol_info.hpp>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/push/outcome.hpp"
#include "mops/push/scene.hpp"
#include "mops/push/skill.hpp"

namespace mops::push {
namespace {

#ifdef MOPS_PUSH_WALL
constexpr SceneKind kDefaultScene = SceneKind::kWall;
#else
constexpr SceneKind kDefaultScene = SceneKind::kBlocks;
#endif

struct PushOptions {
  SceneKind scene = kDefaultScene;
  bool reference_compat = false;
  int approach_steps = 16;
  int push_steps = 16;
  double dt = 0.0625;

  double push_height = 0.035;
  double lift_height = 0.15;
  Approach approach = Approach::kLifted;
  double smooth_weight = 0.1;
  double velocity_weight = 0.1;
  double down_weight = 1.0;
  double broadside_weight = 0;
  double down_tolerance = 0;
  double velocity_fraction = 0.8;
  bool ik_guess = false;

  static void Declare(OptionsDeclaration<PushOptions>& d) {
    d.Add("scene", &PushOptions::scene, {{"blocks", SceneKind::kBlocks}, {"wall", SceneKind::kWall}},
          "blocks: the six blocks of the circle and line tasks; wall: the red block, the wall and the target.");
    d.Add("reference_compat", &PushOptions::reference_compat,
          "The reference's execution: blocks dropped from z 0.7, push at table + 5 cm, direct approach, 32 steps "
          "per phase (pair it with configs/simulator/mujoco_reference.yaml).");
    d.Add("approach_steps", &PushOptions::approach_steps, "Steps of a push's approach phase.").InRange(4, 400);
    d.Add("push_steps", &PushOptions::push_steps, "Steps of a push's push phase.").InRange(2, 400);
    d.Add("dt", &PushOptions::dt,
          "Seconds between steps: the plan is executed at this pace (16 push steps of 0.0625 s push 0.3 m at 0.3 m/s).")
        .Above(0);
    d.Add("push_height", &PushOptions::push_height,
          "Height of the fingertips' centre above the table top while pushing (m; the reference's 0.05 tips the "
          "5-6 cm blocks).")
        .Above(0);
    d.Add("lift_height", &PushOptions::lift_height, "lifted approach: height above the table top mid-approach (m).").Above(0);
    d.Add("approach", &PushOptions::approach, {{"lifted", Approach::kLifted}, {"direct", Approach::kDirect}},
          "lifted: over the blocks, then down onto the start; direct: straight to the start (the reference's, which "
          "can sweep through blocks).");
    d.Add("smooth_weight", &PushOptions::smooth_weight, "Weight of the acceleration cost.").AtLeast(0);
    d.Add("velocity_weight", &PushOptions::velocity_weight, "Weight of the velocity cost.").AtLeast(0);
    d.Add("down_weight", &PushOptions::down_weight, "Weight of keeping the hand pointing down.").AtLeast(0);
    d.Add("down_tolerance", &PushOptions::down_tolerance,
          "From the descent on, the hand points down within this cosine (0.94: 20 degrees), so its palm stays above "
          "the blocks; 0 (default): only the down cost (aula often stalls with it from the start's guess).")
        .InRange(0, 1);
    d.Add("broadside_weight", &PushOptions::broadside_weight,
          "Weight of the hand facing the push (its finger axis across the push direction, so that the palm does not "
          "reach over a tall block); off by default: with the speed limits it often leaves the push infeasible.")
        .AtLeast(0);
    d.Add("ik_guess", &PushOptions::ik_guess,
          "Start each push's solve from an inverse-kinematics guess (the hand pointing down over the start, then "
          "along the push) instead of the start configuration repeated.");
    d.Add("velocity_fraction", &PushOptions::velocity_fraction,
          "Planned joint speeds stay below this share of the Panda's limits (0: unlimited).")
        .InRange(0, 1);
  }
};

constexpr const char* kCamera = "top";

CameraModel TopCamera() {
  CameraModel c;
  c.name = kCamera;
  c.pose.p = {0, 0.15, 2.0};
  c.pose.R.col(0) = Eigen::Vector3d::UnitX();
  c.pose.R.col(1) = -Eigen::Vector3d::UnitY();
  c.pose.R.col(2) = -Eigen::Vector3d::UnitZ();
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 560;
  c.cx = 320;
  c.cy = 240;
  return c;
}

class PushEnvironment final : public Environment {
 public:
  explicit PushEnvironment(const PushOptions& o) : built_(BuildScene(o.scene, o.reference_compat)) {
    skill_.approach_steps = o.approach_steps;
    skill_.push_steps = o.push_steps;
    skill_.dt = o.dt;
    skill_.push_height = o.push_height;
    skill_.lift_height = o.lift_height;
    skill_.approach = o.approach;
    skill_.smooth_weight = o.smooth_weight;
    skill_.velocity_weight = o.velocity_weight;
    skill_.down_weight = o.down_weight;
    skill_.broadside_weight = o.broadside_weight;
    skill_.down_tolerance = o.down_tolerance;
    skill_.velocity_fraction = o.velocity_fraction;
    skill_.ik_guess = o.ik_guess;
    if (o.reference_compat) {
      skill_.push_height = 0.05;
      skill_.approach = Approach::kDirect;
      skill_.approach_steps = skill_.push_steps = 32;  // 2 phases x 32 steps, 2 s in all
      skill_.dt = 1.0 / 32;
    }
    built_.scene.AddCamera(TopCamera());
    for (const Body& b : built_.scene.bodies()) {
      if (b.mass == 0 && b.shape != Body::Shape::kPlane) obstacles_.push_back(b);
    }
  }

  std::vector<SkillInfo> Skills() const override {
    return {{"push_motion", "Action(\"push_motion\", [start_x, start_y, end_x, end_y])",
             "moves the hand down to (start_x, start_y) just above the table and pushes in a straight line to "
             "(end_x, end_y), in world metres"},
            {"pick", "Action(\"pick\", [frame_name, pick_axis])",
             "grasps the block named frame_name from above, the fingers closing along its pick_axis ('x', 'y', or "
             "None: x if the block is at most 8 cm wide there); the block is carried by the next place_sr, which must "
             "come before any other action"},
            {"place_sr", "Action(\"place_sr\", [x, y, z, rotated, yaw])",
             "puts the picked block with its centre at (x, y) on the table (z None) or at height z (above the table "
             "top when below 0.65), turned 90 degrees about the pick axis if rotated is True, its heading set by yaw "
             "(radians; None keeps it), then lets go"}};
  }
  const Scene& InitialScene() const override { return built_.scene; }
  ProgramState ProgramStateOf(const Scene& scene) const override {
    ProgramState s;
    s.class_name = "PushState";
    s.frames = ProgramFrames(built_.frames, BodiesAndMarkers(scene));
    return s;
  }
  std::string StateText(const Scene& scene) const override {
    return push::StateText(ProgramFrames(built_.frames, BodiesAndMarkers(scene)));
  }
  /// <prefix>/share/mops/prompts/push when installed, else the source tree's environments/push/prompts.
  std::filesystem::path PromptDirectory() const override {
    std::error_code ec;
    return PluginDataDirectory(boost::dll::this_line_location(ec), "prompts/push", MOPS_PUSH_PROMPTS_DIR);
  }

 protected:
  void DoCompile(const std::vector<Action>& actions, const Scene& scene, CompileResult* result) const override {
    const char* names[] = {"start_x", "start_y", "end_x", "end_y"};
    // A pick waiting for its place_sr: the body, the pick axis (0: x, 1: y) and the action.
    std::string held;
    int held_axis = 0;
    std::size_t held_action = 0;
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const Action& a = actions[i];
      const std::string which = "action " + std::to_string(i) + " ('" + a.name + "')";
      const std::string pending =
          held.empty() ? "" : "the pick of '" + held + "' (action " + std::to_string(held_action) + ") is pending";
      if (a.name == "pick") {
        if (!held.empty()) {
          result->error = which + ": " + pending + "; place it with place_sr before the next pick";
          return;
        }
        if (!ReadPick(a, which, scene, &held, &held_axis, &result->error)) return;
        held_action = i;
        continue;
      }
      if (a.name == "place_sr") {
        if (held.empty()) {
          result->error = which + ": nothing is picked; call Action(\"pick\", [frame_name, pick_axis]) first";
          return;
        }
        Placement place;
        if (!ReadPlacement(a, which, &place, &result->error)) return;
        AddPlace(static_cast<int>(i), held, held_axis, place, scene, result);
        held.clear();
        continue;
      }
      if (!held.empty()) {
        result->error = which + ": " + pending + "; place it with place_sr before pushing";
        return;
      }
      double v[4];
      if (!ReadNumbers(a, i, names, v, &result->error)) return;
      for (int k = 0; k < 4; ++k) {
        if (std::abs(v[k]) > 5) {
          std::ostringstream m;
          m << which << ": " << names[k] << " = " << v[k] << " is not on the table (|x|, |y| <= 5 m)";
          result->error = m.str();
          return;
        }
      }
      try {
        result->segments.push_back(Segment{static_cast<int>(i),
                                           CompilePush({v[0], v[1]}, {v[2], v[3]}, scene.robot_ptr(), scene.base(),
                                                       scene.q(), obstacles_, skill_),
                                           SegmentStart::kSimulated, {}, {}});
      } catch (const UsageError& e) {
        result->error = which + ": " + e.what();
        return;
      }
    }
    result->observe.frames = {kGripper};
    result->ok = true;
  }

  // pick [frame_name, pick_axis]: a movable body of the scene and None, 'x' or 'y' (None: x when
  // the body is narrow enough there for the gripper, else y).
  static bool ReadPick(const Action& a, const std::string& which, const Scene& scene, std::string* body, int* axis,
                       std::string* error) {
    if (a.params.empty() || a.params.size() > 2) {
      *error = which + " needs [frame_name, pick_axis], got " + std::to_string(a.params.size()) + " parameters";
      return false;
    }
    const auto* name = std::get_if<std::string>(&a.params[0]);
    if (name == nullptr) {
      *error = which + ": frame_name must be a string (a block's name, e.g. 'block0')";
      return false;
    }
    const Body* found = nullptr;
    std::string movable;
    for (const Body& b : scene.bodies()) {
      const bool moves = b.mass > 0 && b.shape != Body::Shape::kPlane;
      if (moves) movable += (movable.empty() ? "" : ", ") + b.name;
      if (b.name == *name) found = &b;
    }
    if (found == nullptr || found->mass <= 0 || found->shape == Body::Shape::kPlane) {
      const std::string shown = name->size() > 64 ? name->substr(0, 64) + "..." : *name;  // a program's string
      *error = which + ": '" + shown + "' is not a body that can be picked; bodies: " + movable;
      return false;
    }
    const ActionParam none;
    const ActionParam& p = a.params.size() > 1 ? a.params[1] : none;
    if (std::holds_alternative<std::monostate>(p)) {
      const double wx = found->shape == Body::Shape::kBox ? found->size.x() : 2 * found->radius;
      *axis = wx <= kMaxGraspWidth + 1e-9 ? 0 : 1;
    } else if (const auto* s = std::get_if<std::string>(&p); s != nullptr && (*s == "x" || *s == "y")) {
      *axis = *s == "x" ? 0 : 1;
    } else if (s != nullptr && *s == "z") {
      *error = which + ": pick axis 'z' is not offered: the hand grasps from above, closing its fingers along the "
                       "body's x or y axis (the reference leaves 'z' with rotated=True undefined); use 'x', 'y' or None";
      return false;
    } else {
      *error = which + ": pick_axis must be None, 'x' or 'y'";
      return false;
    }
    *body = *name;
    return true;
  }

  // place_sr [x, y, z, rotated, yaw]: numbers x, y; z a number or None (on the table); rotated a
  // bool or None (False); yaw a number or None (the body keeps its heading).
  static bool ReadPlacement(const Action& a, const std::string& which, Placement* place, std::string* error) {
    if (a.params.size() != 5) {
      *error = which + " needs 5 parameters [x, y, z, rotated, yaw] (z, rotated and yaw may be None), got " +
               std::to_string(a.params.size());
      return false;
    }
    auto number = [&](std::size_t k, const char* name, bool optional, std::optional<double>* out) {
      if (optional && std::holds_alternative<std::monostate>(a.params[k])) return true;
      const auto* v = std::get_if<double>(&a.params[k]);
      if (v == nullptr || !std::isfinite(*v) || std::abs(*v) > 5) {
        *error = which + ": " + name + " must be a number within 5 m" + (optional ? " or None" : "");
        return false;
      }
      *out = *v;
      return true;
    };
    std::optional<double> x, y;
    if (!number(0, "x", false, &x) || !number(1, "y", false, &y) || !number(2, "z", true, &place->z)) return false;
    place->x = *x;
    place->y = *y;
    if (const auto* r = std::get_if<bool>(&a.params[3])) {
      place->rotated = *r;
    } else if (!std::holds_alternative<std::monostate>(a.params[3])) {
      *error = which + ": rotated must be True, False or None";
      return false;
    }
    if (std::holds_alternative<std::monostate>(a.params[4])) return true;
    const auto* yaw = std::get_if<double>(&a.params[4]);
    if (yaw == nullptr || !std::isfinite(*yaw) || std::abs(*yaw) > 100) {
      *error = which + ": yaw must be a number (radians) or None";
      return false;
    }
    place->yaw = *yaw;
    return true;
  }

  // The three motions of place_sr, each built from the world as the previous one left it: reach the
  // grasp (the robot's contacts with the body off: the open fingers straddle it), carry the body
  // welded to the fingertips onto the placement, back off (contacts still off) and let it rest.
  void AddPlace(int action, const std::string& body, int axis, const Placement& place, const Scene& scene,
                CompileResult* result) const {
    const auto robot = scene.robot_ptr();
    const Pose base = scene.base();
    const std::vector<Body> obstacles = obstacles_;
    const PushSkillOptions skill = skill_;
    // Segment needs a problem; problem_at replaces this one-step problem at the start when the
    // segment runs (the world it is built from exists only then).
    auto unbuilt = [&] { return TrajectoryProblem(robot, base, scene.q(), 1, skill.dt); };
    Segment reach{action, unbuilt(), SegmentStart::kSimulated, {}, {Grasp{body, kGripper, false}}};
    reach.problem_at = [=](const Scene& world) {
      const Pose grasp = GraspPose(world.body(body), axis, world.WorldPose(kGripper).R.col(0));
      return CompileGraspMotion(GraspMotion::kReach, grasp, 0, robot, base, world.q(), obstacles, skill);
    };
    Segment carry{action, unbuilt(), SegmentStart::kSimulated, {}, {Grasp{body, kGripper, true}}};
    carry.problem_at = [=](const Scene& world) {
      const Body& b = world.body(body);
      const Pose hold = b.pose.Inverse() * world.WorldPose(kGripper);  // the fingertips in the body's frame
      // Four ways to put a box as asked: the axis up or down (the reference tries both), and either
      // of its two headings 180 degrees apart (the same box). The hand takes the one it turns least
      // to reach, preferring a hand pointing away from the robot (one turned back towards its own
      // base is rarely reachable).
      const Pose now = world.WorldPose(kGripper);
      Eigen::Vector3d out = PlacePose(b, axis, place).p - base.p;
      out.z() = 0;
      out = out.norm() > 1e-9 ? Eigen::Vector3d(out.normalized()) : Eigen::Vector3d::UnitX();
      Pose goal;
      double best = INFINITY;
      for (const bool down : {false, true}) {
        Placement option = place;
        option.down = down;
        for (const double half_turns : {0.0, 1.0}) {
          Pose target = PlacePose(b, axis, option);
          if (b.shape == Body::Shape::kBox || half_turns == 0) {
            target.R = Eigen::AngleAxisd(half_turns * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix() * target.R;
          }
          const Pose hand = target * hold;
          const double turn = Eigen::AngleAxisd(hand.R * now.R.transpose()).angle();
          const double score = turn - 0.5 * hand.R.col(2).dot(out);
          if (score < best - 1e-12) {
            best = score;
            goal = hand;
          }
        }
      }
      const double extent = b.shape == Body::Shape::kBox ? b.size.norm() / 2 : b.radius;
      return CompileGraspMotion(GraspMotion::kCarry, goal, extent, robot, base, world.q(), obstacles, skill);
    };
    Segment release{action, unbuilt(), SegmentStart::kSimulated, {}, {Grasp{body, kGripper, false}}};
    release.problem_at = [=](const Scene& world) {
      Pose back = world.WorldPose(kGripper);
      back.p -= 0.08 * back.R.col(2);
      return CompileGraspMotion(GraspMotion::kRelease, back, 0, robot, base, world.q(), obstacles, skill);
    };
    result->segments.push_back(std::move(reach));
    result->segments.push_back(std::move(carry));
    result->segments.push_back(std::move(release));
  }

  std::shared_ptr<const Outcome> DoInterpret(const Scene& scene, const PlanExecution& plan,
                                             const Rollout& rollout) const override {
    auto outcome = std::make_shared<PushOutcome>();
    const std::vector<Body>& bodies = rollout.bodies.size() == scene.bodies().size() ? rollout.bodies : scene.bodies();
    for (const Body& b : bodies) {
      outcome->bodies.push_back(BodyState{b.name, b.pose, b.size, b.color, b.mass > 0 && b.shape != Body::Shape::kPlane});
    }
    for (const Body& m : built_.markers) outcome->markers.push_back(BodyState{m.name, m.pose, m.size, m.color, false});
    const Eigen::VectorXd q = rollout.final_q.size() == scene.robot().dofs() ? rollout.final_q : scene.q();
    outcome->gripper = scene.WorldPoseAt(kGripper, q.data()).p;
    for (std::size_t i = 0; i < plan.actions.size(); ++i) {
      if (plan.Feasible(i) || plan.actions[i].name == "pick") continue;  // a pick moves with its place_sr
      if (outcome->infeasible_actions.empty()) {
        const SolveStatus s = i < plan.statuses.size() ? plan.statuses[i] : SolveStatus::kNotSet;
        outcome->infeasible = "action " + std::to_string(i) + " ('" + plan.actions[i].name + "') " +
                              (s == SolveStatus::kNotSet ? std::string("was not attempted")
                                                         : "has no feasible motion (" + std::string(ToString(s)) + ")");
      }
      outcome->infeasible_actions.push_back(static_cast<int>(i));
    }
    return outcome;
  }

 public:
  /// The top camera's picture: where every body started (outline) and ended (filled), the markers,
  /// the robot's base and where the gripper ended.
  bool Render(const Scene& scene, const Outcome& result, const std::filesystem::path& png) const override {
    const auto* pushed = dynamic_cast<const PushOutcome*>(&result);
    if (pushed == nullptr) throw UsageError("push: Render was given another environment's outcome");
    const CameraModel& camera = scene.camera(kCamera);
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, camera.width, camera.height);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, 0.80, 0.74, 0.66);  // the table
    cairo_paint(cr);
    auto top_face = [&](const Pose& pose, const Eigen::Vector3d& size) {
      const double hx = size.x() / 2, hy = size.y() / 2, hz = size.z() / 2;
      const Eigen::Vector3d corners[4] = {{-hx, -hy, hz}, {hx, -hy, hz}, {hx, hy, hz}, {-hx, hy, hz}};
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d px = camera.Project(pose * corners[k]);
        if (k == 0) {
          cairo_move_to(cr, px.x(), px.y());
        } else {
          cairo_line_to(cr, px.x(), px.y());
        }
      }
      cairo_close_path(cr);
    };
    // The robot's base.
    const Eigen::Vector2d base = camera.Project(scene.base().p);
    cairo_arc(cr, base.x(), base.y(), 0.08 * camera.fx / (camera.pose.p.z() - scene.base().p.z()), 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_fill(cr);
    // Where the bodies started: dashed outlines.
    const double dash[] = {4, 3};
    cairo_set_line_width(cr, 1.5);
    for (const Body& b : scene.bodies()) {
      if (b.shape != Body::Shape::kBox) continue;
      top_face(b.pose, b.size);
      cairo_set_source_rgb(cr, b.color.x() * 0.6, b.color.y() * 0.6, b.color.z() * 0.6);
      cairo_set_dash(cr, dash, 2, 0);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
    for (const BodyState& m : pushed->markers) {
      top_face(m.pose, m.size);
      cairo_set_source_rgb(cr, m.color.x(), m.color.y(), m.color.z());
      cairo_set_line_width(cr, 3);
      cairo_stroke(cr);
    }
    // Where they ended.
    for (const BodyState& b : pushed->bodies) {
      if (b.size.isZero()) continue;
      top_face(b.pose, b.size);
      cairo_set_source_rgb(cr, b.color.x(), b.color.y(), b.color.z());
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
    }
    const Eigen::Vector2d g = camera.Project(pushed->gripper);
    if (g.allFinite()) {
      cairo_arc(cr, g.x(), g.y(), 5, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_fill(cr);
    }
    cairo_destroy(cr);
    const cairo_status_t rc = cairo_surface_write_to_png(surface, png.c_str());
    cairo_surface_destroy(surface);
    if (rc != CAIRO_STATUS_SUCCESS) throw Error("cannot write " + png.string() + ": " + cairo_status_to_string(rc));
    return true;
  }

 private:
  std::vector<Body> BodiesAndMarkers(const Scene& scene) const {
    std::vector<Body> all = scene.bodies();
    all.insert(all.end(), built_.markers.begin(), built_.markers.end());
    return all;
  }

  PushScene built_;
  PushSkillOptions skill_;
  std::vector<Body> obstacles_;
};

}  // namespace
}  // namespace mops::push

#ifdef MOPS_PUSH_WALL
// The same environment with the wall scene by default: the environment of the push_wall task.
MOPS_PLUGIN(mops::Environment, "push_wall", "A Panda pushing a block around a wall onto a target (scene: wall)",
            mops::push::PushEnvironment, mops::push::PushOptions)
#else
MOPS_PLUGIN(mops::Environment, "push", "A Panda pushing blocks on a table (six blocks; scene: wall for the wall)",
            mops::push::PushEnvironment, mops::push::PushOptions)
#endif
