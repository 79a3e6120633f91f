// A minimal task plugin to copy. Rename the namespace, the class, the options and the registration,
// write Goal() and DoCost(), and build it with mops_add_plugin (see CMakeLists.txt beside this file
// and docs/authoring-plugins.md). The other kinds work the same way: derive from mops::Optimizer
// (optimizer.hpp), mops::TrajectorySolver (trajectory_solver.hpp), mops::Simulator (simulator.hpp),
// mops::Environment (environment.hpp) or mops::LlmBackend (llm_backend.hpp), write its Do… hooks, and
// register with MOPS_PLUGIN(Interface, "name", "description", Class, Options).
#include <mops/draw/task.hpp>  // mops::draw::StrokeTask: a task over the strokes the camera saw (SDK mops::draw)
#include <mops/task.hpp>       // mops::Task, mops::CostReport, MOPS_TASK_PLUGIN

namespace my_tasks {
namespace {

// The plugin's options: a struct with defaults and a static Declare. `mops describe task/my_task`
// prints them; a config with an unknown key, a wrong type or an out-of-range value is refused with
// its file, line and column.
struct MyTaskOptions {
  double target = 1.0;
  int lines = 3;
  static void Declare(mops::OptionsDeclaration<MyTaskOptions>& d) {
    d.Add("target", &MyTaskOptions::target, "Success when the cost is at most this.").AtLeast(0);
    d.Add("lines", &MyTaskOptions::lines, "How many lines the drawing must have.").InRange(1, 100);
  }
};

// A drawing task derives from mops::draw::StrokeTask (a task of another environment derives from
// mops::Task and reads that environment's outcome type from its SDK).
class MyTask final : public mops::draw::StrokeTask {
 public:
  // The host constructs the plugin from its parsed options.
  explicit MyTask(const MyTaskOptions& options) : options_(options) {}

  // What the LLM is asked to do.
  std::string Goal() const override { return "Draw " + std::to_string(options_.lines) + " lines on the whiteboard."; }

  // Costs at or below this count as success.
  double SuccessTarget() const override { return options_.target; }

 protected:
  // The cost of one drawing (its strokes: start point and vector in camera pixels). Called from
  // several threads at once: keep it free of shared state. Name the terms: they go to
  // evaluations.csv, result.json and the LLM's feedback.
  void ScoreStrokes(const std::vector<mops::draw::Stroke>& strokes, mops::CostReport* report) const override {
    const double missing = std::abs(static_cast<double>(strokes.size()) - options_.lines);
    report->terms.emplace_back("line_count", 100 * missing);
    report->total = 100 * missing;
  }

 private:
  MyTaskOptions options_;
};

}  // namespace
}  // namespace my_tasks

// Exactly one registration per shared object: the environment the task belongs to, its name, a
// one-line description, the class and its options.
MOPS_TASK_PLUGIN("draw", "my_task", "A template task: the number of lines drawn", my_tasks::MyTask,
                 my_tasks::MyTaskOptions)
