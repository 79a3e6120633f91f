// kinematic: plays the solved trajectory as commanded (no dynamics) and reports where the pen
// touched the board. The pen tip is in contact while it is within `contact_tolerance` of the
// board's surface; a stroke runs from contact onset to lift-off, both interpolated between steps
// (not snapped to them), and is seen by the camera as its start point and vector in pixels.
// stroke_source: commanded reproduces the reference instead (§1.6): the commanded endpoints of the
// actions, whatever the robot did.
#include <cairo.h>

#include <cmath>

#include "mops/error.hpp"

#include "mops/simulator.hpp"

namespace mops::simulators {
namespace {

struct KinematicOptions {
  std::string stroke_source = "executed";
  double contact_tolerance = 0.0005;
  std::string pen_frame = "pen_tip";
  std::string board = "whiteboard";
  std::string camera = "top";
  double ink_height = 0.001;
  std::string skill = "draw_line";

  static void Declare(OptionsDeclaration<KinematicOptions>& d) {
    d.Add("stroke_source", &KinematicOptions::stroke_source,
          "executed: the ink the pen really left; commanded: the actions' endpoints (the reference's behaviour).")
        .OneOf({"executed", "commanded"});
    d.Add("contact_tolerance", &KinematicOptions::contact_tolerance,
          "The pen draws while its tip is within this distance of the board surface (m).")
        .Above(0);
    d.Add("pen_frame", &KinematicOptions::pen_frame, "Scene frame of the pen tip.");
    d.Add("board", &KinematicOptions::board, "Scene body drawn on.");
    d.Add("camera", &KinematicOptions::camera, "Scene camera that sees the strokes.");
    d.Add("ink_height", &KinematicOptions::ink_height, "Strokes are projected this far above the surface (m).").AtLeast(0);
    d.Add("skill", &KinematicOptions::skill, "Commanded mode: the action whose parameters are [x0, y0, x1, y1].");
  }
};

class Kinematic final : public Simulator {
 public:
  explicit Kinematic(const KinematicOptions& o) : o_(o) {}

 protected:
  void DoSimulate(const Scene& scene, const Trajectory& trajectory, const PlanExecution& plan,
                  Rollout* rollout) const override {
    rollout->executed = trajectory;
    rollout->bodies = scene.bodies();
    rollout->final_q = trajectory.empty() ? scene.q()
                                          : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                                trajectory.row(trajectory.steps - 1), trajectory.dofs));
    const Body& board = scene.body(o_.board);
    const CameraModel& camera = scene.camera(o_.camera);
    const Eigen::Vector3d normal = board.pose.R.col(2);
    const Eigen::Vector3d surface = board.pose * Eigen::Vector3d(0, 0, board.size.z() / 2);
    auto to_board = [&](const Eigen::Vector3d& w) {
      const Eigen::Vector3d local = board.pose.Inverse() * w;
      return Eigen::Vector2d(local.x() + board.size.x() / 2, local.y() + board.size.y() / 2);
    };
    auto ink = [&](const Eigen::Vector2d& b) {  // the point the camera sees for board coordinates b
      return board.pose * Eigen::Vector3d(b.x() - board.size.x() / 2, b.y() - board.size.y() / 2,
                                          board.size.z() / 2 + o_.ink_height);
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
    if (o_.stroke_source == "commanded") {
      for (std::size_t i = 0; i < plan.actions.size(); ++i) {
        const Action& a = plan.actions[i];
        if (a.name != o_.skill) continue;
        if (!plan.Feasible(i) || a.params.size() != 4) {
          InkStroke s;
          s.action = static_cast<int>(i);
          s.pixel_start = s.pixel_vector = Eigen::Vector2d::Constant(std::nan(""));
          rollout->strokes.push_back(s);
          continue;
        }
        double v[4];
        for (int k = 0; k < 4; ++k) v[k] = std::get<double>(a.params[static_cast<std::size_t>(k)]);
        rollout->strokes.push_back(make(static_cast<int>(i), {v[0], v[1]}, {v[2], v[3]}));
      }
      rollout->status = SimulationStatus::kOk;
      return;
    }
    // Executed: the pen tip along the trajectory.
    const SceneFrame& pen = scene.frame(o_.pen_frame);
    const RobotModel& robot = scene.robot();
    const int link = robot.LinkIndex(pen.parent);
    std::vector<Eigen::Vector3d> tips(static_cast<std::size_t>(trajectory.steps));
    std::vector<double> height(static_cast<std::size_t>(trajectory.steps));
    for (int t = 0; t < trajectory.steps; ++t) {
      tips[t] = scene.base() * (robot.LinkPose(trajectory.row(t), link) * pen.offset.p);
      height[t] = normal.dot(tips[t] - surface);
    }
    auto action_at = [&](int step) {
      for (std::size_t i = 0; i < plan.steps.size(); ++i) {
        if (step >= plan.steps[i].first && step <= plan.steps[i].second) return static_cast<int>(i);
      }
      return -1;
    };
    const double tol = o_.contact_tolerance;
    // Contact is detected with the tolerance, but the ink starts and ends where the tip meets the
    // surface (height 0) between steps t-1 and t; a tip that stops just above the surface (within
    // the solver's tolerance) marks at its closest step.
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
    for (int t = 0; t < trajectory.steps; ++t) {
      const bool contact = height[t] <= tol;
      if (contact && start < 0) {
        start = t;
        onset = t == 0 ? tips[0] : crossing(t);
      } else if (!contact && start >= 0) {
        rollout->strokes.push_back(make(action_at(start), to_board(onset), to_board(lift(t))));
        start = -1;
      }
    }
    if (start >= 0) rollout->strokes.push_back(make(action_at(start), to_board(onset), to_board(tips.back())));
    rollout->status = SimulationStatus::kOk;
  }

  /// The camera image: the board (as the camera sees it) on a grey table, the ink in red.
  bool Render(const Scene& scene, const Rollout& rollout, const std::filesystem::path& png) const override {
    const CameraModel& camera = scene.camera(o_.camera);
    const Body& board = scene.body(o_.board);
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
    for (const InkStroke& st : rollout.strokes) {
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
  KinematicOptions o_;
};

}  // namespace
}  // namespace mops::simulators

MOPS_PLUGIN(mops::Simulator, "kinematic", "Plays the trajectory as commanded; pen-on-board strokes seen by the camera",
            mops::simulators::Kinematic, mops::simulators::KinematicOptions)
