// The drawing domain: a Panda with a pen in front of a whiteboard tilted 40°, seen by a top camera
// (shared/reference/mops-reference.md §1). Its one skill, draw_line(x0, y0, x1, y1) in board
// coordinates, compiles into one trajectory problem per line, each solved from where the previous
// line ended (measured 3.4x faster than one problem for the whole plan: benchmarks/draw_plan.cpp).
#include <boost/dll/runtime_symbol_info.hpp>

#include <cmath>
#include <sstream>

#include "draw_skill.hpp"
#include "mops/benchmark_problems.hpp"
#include "mops/environment.hpp"

namespace mops::draw {
namespace {

struct DrawOptions {
  int travel_steps = 10;
  int stroke_steps = 10;
  double dt = 0.1;
  double clearance = 0.03;
  double smooth_weight = 0.1;
  double upright_weight = 0.3;

  static void Declare(OptionsDeclaration<DrawOptions>& d) {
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
  explicit DrawEnvironment(const DrawOptions& o) {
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
    scene_.AddFrame(SceneFrame{"pen_tip", "panda_tcp", PoseFromXyzRpy({0, 0, skill_.pen_length}, {0, 0, 0})});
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
    const std::filesystem::path plugin = boost::dll::this_line_location(ec);
    const std::filesystem::path installed =
        plugin.parent_path().parent_path().parent_path().parent_path() / "share" / "mops" / "prompts" / "draw";
    return std::filesystem::is_directory(installed) ? installed : std::filesystem::path(MOPS_DRAW_PROMPTS_DIR);
  }

 protected:
  void DoCompile(const std::vector<Action>& actions, const Scene& scene, CompileResult* result) const override {
    const char* names[] = {"x0", "y0", "x1", "y1"};
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const Action& a = actions[i];
      const std::string which = "action " + std::to_string(i) + " ('draw_line')";
      if (a.params.size() != 4) {
        result->error = which + " needs 4 numbers [x0, y0, x1, y1], got " + std::to_string(a.params.size());
        return;
      }
      double v[4];
      for (int k = 0; k < 4; ++k) {
        const double* number = std::get_if<double>(&a.params[static_cast<std::size_t>(k)]);
        if (number == nullptr) {
          result->error = which + ": " + names[k] + " is not a number";
          return;
        }
        v[k] = *number;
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
      const std::shared_ptr<const RobotModel> robot = scene.robot_ptr();
      const Pose base = scene.base();
      const Board board = board_;
      const DrawSkillOptions skill = skill_;
      result->segments.push_back(CompiledSegment{static_cast<int>(i), [=](const Eigen::VectorXd& q) {
                                                   return CompileDrawPlan({line}, robot, base, q, board, skill);
                                                 }});
    }
    result->ok = true;
  }

 private:
  Board board_;
  DrawSkillOptions skill_;
  Scene scene_;
};

}  // namespace
}  // namespace mops::draw

MOPS_PLUGIN(mops::Environment, "draw", "A Panda drawing on a tilted whiteboard seen by a top camera",
            mops::draw::DrawEnvironment, mops::draw::DrawOptions)
