// The drawing domain: a Panda with a pen in front of a whiteboard tilted 40°, seen by a top camera
// (shared/reference/mops-reference.md §1). Its one skill, draw_line(x0, y0, x1, y1) in board
// coordinates, compiles into one trajectory problem per line, each solved from where the previous
// line ended (measured 3.4x faster than one problem for the whole plan: benchmarks/draw_plan.cpp).
// It asks the simulator for the pen tip's trace and its contacts with the board and turns them
// into the strokes of ink the camera sees: a stroke runs from contact onset to lift-off, both
// interpolated between steps where the tip crosses the surface (not snapped to them).
// stroke_source: commanded reproduces the reference instead (§1.6): the commanded endpoints of
// the actions, whatever the robot did.
#include <boost/dll/runtime_symbol_info.hpp>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mops/draw/outcome.hpp"
#include "mops/draw/skill.hpp"
#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/panda.hpp"

namespace mops::draw {
namespace {

enum class StrokeSource { kExecuted, kCommanded };

struct DrawOptions {
  StrokeSource stroke_source = StrokeSource::kExecuted;
  double ink_height = 0.001;
  double min_ink_force = 0;
  int travel_steps = 10;
  int stroke_steps = 10;
  double dt = 0.1;
  double clearance = 0.03;
  double smooth_weight = 0.1;
  double upright_weight = 0.3;

  static void Declare(OptionsDeclaration<DrawOptions>& d) {
    d.Add("stroke_source", &DrawOptions::stroke_source,
          {{"executed", StrokeSource::kExecuted}, {"commanded", StrokeSource::kCommanded}},
          "executed: the ink the pen really left; commanded: the actions' endpoints (the reference's behaviour).");
    d.Add("ink_height", &DrawOptions::ink_height, "Strokes are seen this far above the board surface (m).").AtLeast(0);
    d.Add("min_ink_force", &DrawOptions::min_ink_force,
          "A step of the pen's contact leaves ink only while its normal force exceeds this (N), where the "
          "simulator knows the force (simbody, mujoco); 0: any contact inks. A pen that lifts or skids then "
          "shows as a broken stroke.")
        .AtLeast(0);
    d.Add("travel_steps", &DrawOptions::travel_steps, "Steps to reach the start of a line.").InRange(2, 1000);
    d.Add("stroke_steps", &DrawOptions::stroke_steps, "Steps along a line.").InRange(2, 1000);
    d.Add("dt", &DrawOptions::dt, "Seconds between steps.").Above(0);
    d.Add("clearance", &DrawOptions::clearance, "How far above the board the pen travels between lines (m).").AtLeast(0);
    d.Add("smooth_weight", &DrawOptions::smooth_weight, "Weight of the acceleration cost.").AtLeast(0);
    d.Add("upright_weight", &DrawOptions::upright_weight, "Weight of keeping the pen along the board normal.").AtLeast(0);
  }
};

class DrawEnvironment final : public Environment {
 public:
  explicit DrawEnvironment(const DrawOptions& o)
      : stroke_source_(o.stroke_source), ink_height_(o.ink_height), min_ink_force_(o.min_ink_force) {
    skill_.travel_steps = o.travel_steps;
    skill_.stroke_steps = o.stroke_steps;
    skill_.dt = o.dt;
    skill_.clearance = o.clearance;
    skill_.smooth_weight = o.smooth_weight;
    skill_.upright_weight = o.upright_weight;
    scene_ = Scene(LoadPanda(), PandaBase(), PandaHome());
    Body table;
    table.name = "table";
    table.shape = Body::Shape::kBox;
    table.size = {2.5, 2.5, 0.01};
    table.pose.p = {0, 0, 0.6};
    table.color = {1, 1, 1};
    scene_.AddBody(table);
    Body board;
    board.name = "whiteboard";
    board.shape = Body::Shape::kBox;
    board.size = {board_.width, board_.height, board_.thickness};
    board.pose = board_.pose;
    board.color = {1, 1, 1};
    scene_.AddBody(board);
    Body surface;
    surface.name = kSurface;
    surface.shape = Body::Shape::kPlane;
    surface.pose = board.pose * PoseFromXyzRpy({0, 0, board.size.z() / 2}, {0, 0, 0});
    scene_.AddBody(surface);
    scene_.AddFrame(SceneFrame{kPen, "panda_tcp", PoseFromXyzRpy({0, 0, skill_.pen_length}, {0, 0, 0})});
    scene_.AddCamera(TopCamera());
  }

  std::vector<SkillInfo> Skills() const override {
    return {{"draw_line", "Action(\"draw_line\", [x0, y0, x1, y1])",
             "draws a straight line on the whiteboard from (x0, y0) to (x1, y1), in metres in board coordinates"}};
  }
  const Scene& InitialScene() const override { return scene_; }
  ProgramState ProgramStateOf(const Scene&) const override {
    ProgramState s;
    s.class_name = "DrawState";
    return s;
  }
  std::string StateText(const Scene&) const override { return "DrawState(frames=[])"; }
  /// <prefix>/share/mops/prompts/draw when installed, else the source tree's environments/draw/prompts.
  std::filesystem::path PromptDirectory() const override {
    std::error_code ec;
    return PluginDataDirectory(boost::dll::this_line_location(ec), "prompts/draw", MOPS_DRAW_PROMPTS_DIR);
  }

 protected:
  void DoCompile(const std::vector<Action>& actions, const Scene& scene, CompileResult* result) const override {
    const char* names[] = {"x0", "y0", "x1", "y1"};
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const Action& a = actions[i];
      const std::string which = "action " + std::to_string(i) + " ('draw_line')";
      double v[4];
      if (!ReadNumbers(a, i, names, v, &result->error)) return;
      for (int k = 0; k < 4; ++k) {
        const double limit = k % 2 == 0 ? board_.width : board_.height;
        if (!(v[k] > 0 && v[k] < limit)) {
          std::ostringstream m;
          m << which << ": " << names[k] << " = " << v[k] << " is outside the board (0 < " << (k % 2 == 0 ? "x" : "y")
            << " < " << limit << ")";
          result->error = m.str();
          return;
        }
      }
      const DrawLine line{v[0], v[1], v[2], v[3]};
      result->segments.push_back(
          Segment{static_cast<int>(i), CompileDrawPlan({line}, scene.robot_ptr(), scene.base(), scene.q(), board_, skill_),
                  SegmentStart::kSimulated, {}, {}});
    }
    result->observe.frames = {kPen};
    result->observe.contact_pairs = {{kPen, kSurface}};
    result->ok = true;
  }

  std::shared_ptr<const Outcome> DoInterpret(const Scene& scene, const PlanExecution& plan,
                                             const Rollout& rollout) const override {
    auto outcome = std::make_shared<DrawOutcome>();
    const Body& board = scene.body(kBoard);
    const CameraModel& camera = scene.camera(kCamera);
    const Eigen::Vector3d normal = board.pose.R.col(2);
    const Eigen::Vector3d surface = board.pose * Eigen::Vector3d(0, 0, board.size.z() / 2);
    auto to_board = [&](const Eigen::Vector3d& w) {
      const Eigen::Vector3d local = board.pose.Inverse() * w;
      return Eigen::Vector2d(local.x() + board.size.x() / 2, local.y() + board.size.y() / 2);
    };
    auto ink = [&](const Eigen::Vector2d& b) {  // the point the camera sees for board coordinates b
      return board.pose * Eigen::Vector3d(b.x() - board.size.x() / 2, b.y() - board.size.y() / 2,
                                          board.size.z() / 2 + ink_height_);
    };
    auto make = [&](int action, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      InkStroke s;
      s.action = action;
      s.board_start = a;
      s.board_end = b;
      s.world_start = ink(a);
      s.world_end = ink(b);
      s.pixel_start = camera.Project(s.world_start);
      s.pixel_vector = camera.Project(s.world_end) - s.pixel_start;
      return s;
    };
    if (stroke_source_ == StrokeSource::kCommanded) {
      for (std::size_t i = 0; i < plan.actions.size(); ++i) {
        const Action& a = plan.actions[i];
        if (a.name != "draw_line") continue;
        if (!plan.Feasible(i) || a.params.size() != 4) {
          InkStroke s;
          s.action = static_cast<int>(i);
          s.pixel_start = s.pixel_vector = Eigen::Vector2d::Constant(std::nan(""));
          outcome->strokes.push_back(s);
          continue;
        }
        double v[4];
        for (int k = 0; k < 4; ++k) v[k] = std::get<double>(a.params[static_cast<std::size_t>(k)]);
        outcome->strokes.push_back(make(static_cast<int>(i), {v[0], v[1]}, {v[2], v[3]}));
      }
      return outcome;
    }
    // Executed: the ink the pen tip left, from its trace and its contacts with the board.
    const FrameTrace* trace = rollout.Trace(kPen);
    if (trace == nullptr || trace->poses.empty()) return outcome;
    const int steps = static_cast<int>(trace->poses.size());
    std::vector<Eigen::Vector3d> tips(static_cast<std::size_t>(steps));
    std::vector<double> height(static_cast<std::size_t>(steps));
    std::vector<char> contact(static_cast<std::size_t>(steps), 0);
    for (int t = 0; t < steps; ++t) {
      tips[t] = trace->poses[static_cast<std::size_t>(t)].p;
      height[t] = normal.dot(tips[t] - surface);
    }
    for (const ContactInterval& c : rollout.contacts) {
      if (c.a != kPen || c.b != kSurface) continue;
      for (int t = std::max(0, c.first_step); t <= std::min(steps - 1, c.last_step); ++t) {
        const std::size_t k = static_cast<std::size_t>(t - c.first_step);
        const bool pressed = c.normal_force.size() <= k || c.normal_force[k] > min_ink_force_;
        if (pressed) contact[t] = 1;
      }
    }
    auto action_at = [&](int step) {
      for (std::size_t i = 0; i < plan.steps.size(); ++i) {
        if (step >= plan.steps[i].first && step <= plan.steps[i].second) return static_cast<int>(i);
      }
      return -1;
    };
    // The ink starts and ends where the tip meets the surface (height 0) between steps t-1 and t;
    // a tip that stops just above the surface (within the contact tolerance) marks at its closest
    // step.
    auto crossing = [&](int t) {
      const double h0 = height[t - 1], h1 = height[t];
      const double alpha = std::abs(h1 - h0) > 1e-15 ? h0 / (h0 - h1) : 1.0;
      return Eigen::Vector3d(tips[t - 1] + std::clamp(alpha, 0.0, 1.0) * (tips[t] - tips[t - 1]));
    };
    auto lift = [&](int t) {  // the tip leaves the surface between t-1 (in contact) and t
      const double h0 = height[t - 1], h1 = height[t];
      const double alpha = std::abs(h1 - h0) > 1e-15 ? -h0 / (h1 - h0) : 0.0;
      return Eigen::Vector3d(tips[t - 1] + std::clamp(alpha, 0.0, 1.0) * (tips[t] - tips[t - 1]));
    };
    int start = -1;
    Eigen::Vector3d onset;
    for (int t = 0; t < steps; ++t) {
      if (contact[t] && start < 0) {
        start = t;
        onset = t == 0 ? tips[0] : crossing(t);
      } else if (!contact[t] && start >= 0) {
        outcome->strokes.push_back(make(action_at(start), to_board(onset), to_board(lift(t))));
        start = -1;
      }
    }
    if (start >= 0) outcome->strokes.push_back(make(action_at(start), to_board(onset), to_board(tips.back())));
    return outcome;
  }

 public:
  /// The camera image: the board (as the camera sees it) on a grey table, the ink in red.
  bool Render(const Scene& scene, const Outcome& result, const std::filesystem::path& png) const override {
    const auto* drawing = dynamic_cast<const DrawOutcome*>(&result);
    if (drawing == nullptr) throw UsageError("draw: Render was given another environment's outcome");
    const CameraModel& camera = scene.camera(kCamera);
    const Body& board = scene.body(kBoard);
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, camera.width, camera.height);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_paint(cr);
    const double hx = board.size.x() / 2, hy = board.size.y() / 2, hz = board.size.z() / 2;
    const Eigen::Vector3d corners[4] = {{-hx, -hy, hz}, {hx, -hy, hz}, {hx, hy, hz}, {-hx, hy, hz}};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d px = camera.Project(board.pose * corners[k]);
      if (k == 0) {
        cairo_move_to(cr, px.x(), px.y());
      } else {
        cairo_line_to(cr, px.x(), px.y());
      }
    }
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.85, 0.05, 0.05);
    cairo_set_line_width(cr, 2.5);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (const InkStroke& st : drawing->strokes) {
      if (!st.pixel_start.allFinite() || !st.pixel_vector.allFinite()) continue;
      cairo_move_to(cr, st.pixel_start.x(), st.pixel_start.y());
      cairo_line_to(cr, st.pixel_start.x() + st.pixel_vector.x(), st.pixel_start.y() + st.pixel_vector.y());
      cairo_stroke(cr);
    }
    cairo_destroy(cr);
    const cairo_status_t rc = cairo_surface_write_to_png(surface, png.c_str());
    cairo_surface_destroy(surface);
    if (rc != CAIRO_STATUS_SUCCESS) throw Error("cannot write " + png.string() + ": " + cairo_status_to_string(rc));
    return true;
  }

 private:
  static constexpr const char* kPen = "pen_tip";
  static constexpr const char* kBoard = "whiteboard";
  // The plane of the board's drawing surface: the pen inks where it touches it (also just beyond
  // the board's edge, as the reference's ink does; a box contact would not).
  static constexpr const char* kSurface = "whiteboard_surface";
  static constexpr const char* kCamera = "top";

  StrokeSource stroke_source_;
  double ink_height_;
  double min_ink_force_;
  Board board_;
  DrawSkillOptions skill_;
  Scene scene_;
};

}  // namespace
}  // namespace mops::draw

MOPS_PLUGIN(mops::Environment, "draw", "A Panda drawing on a tilted whiteboard seen by a top camera",
            mops::draw::DrawEnvironment, mops::draw::DrawOptions)
