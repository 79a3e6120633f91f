// A domain (drawing, pushing): its scene, the skills it offers the LLM, the state programs see, its
// prompt templates, how a plan of actions compiles into trajectory problems, and what a rollout
// means for its tasks (the typed Outcome its SDK defines).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mops/action.hpp"
#include "mops/plugin.hpp"
#include "mops/program.hpp"
#include "mops/scene.hpp"
#include "mops/simulator.hpp"
#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {

/// One skill the LLM may call, with its exact signature and meaning (for the prompt).
struct SkillInfo {
  std::string name;
  std::string signature;
  std::string description;
};

/// Where a segment's motion starts.
enum class SegmentStart {
  kSimulated,  ///< the robot where the simulation of the previous segment left it (the scene's q first)
  kPlanned,    ///< the planned end of the previous segment (open loop)
};

/// A body the robot holds during a segment (see Body::held_by, Body::carried).
struct Grasp {
  std::string body;     ///< a scene body
  std::string link;     ///< a robot link
  bool carried = false; ///< false: only the robot's contacts with it are off (reaching for it, letting go)
};

/// A part of a compiled plan: the trajectory problem of (part of) one action. The host sets the
/// problem's start (TrajectoryProblem::set_q_start) before solving it, then simulates the solution
/// from the state the previous segment left, so solving and simulating interleave.
struct Segment {
  int action = 0;  ///< index of the plan action it carries out
  TrajectoryProblem problem;
  SegmentStart start = SegmentStart::kSimulated;
  /// When set, the host builds `problem` with it from the world as the earlier segments left it (its
  /// q and body poses), just before solving: for motions towards bodies that earlier actions may
  /// have moved (a grasp). A UsageError it throws makes the action infeasible, its message the reason.
  std::function<TrajectoryProblem(const Scene& world)> problem_at;
  /// Bodies held during this segment's simulation; every other body is free.
  std::vector<Grasp> grasps;
};

/// Result of compiling a plan: its segments and what the simulator must report, or a precise
/// reason the plan cannot be executed.
struct CompileResult {
  bool ok = false;
  std::string error;  ///< names the action (index and name) and the offending parameter
  std::vector<Segment> segments;
  Observation observe;
};

/// What the host executed: the plan, and for each action the steps of the rollout that carry it
/// out and how its solve ended (an action whose solve failed was not carried out).
struct PlanExecution {
  std::vector<Action> actions;
  std::vector<std::pair<int, int>> steps;  ///< per action: first and last step (-1, -1: not executed)
  std::vector<SolveStatus> statuses;       ///< per action (kNotSet: not attempted)
  bool Feasible(std::size_t action) const {
    return action < statuses.size() && statuses[action] == SolveStatus::kConverged;
  }
};

/// What an environment makes of a rollout: the value its tasks score (draw: the strokes the camera
/// saw; push: where the blocks went). Each environment defines its own in its SDK; the host only
/// keeps it, writes it to result.json and hands it back to the task and the environment.
class Outcome {
 public:
  virtual ~Outcome();
  /// The outcome as the text of one JSON value (result.json's "outcome").
  virtual std::string ToJson() const = 0;
};

/// Every method is const and thread-safe (evaluations run in parallel).
class Environment : public PluginObject {
 public:
  /// Skills offered to the program.
  virtual std::vector<SkillInfo> Skills() const = 0;
  /// The scene at the start of every rollout.
  virtual const Scene& InitialScene() const = 0;
  /// The state programs receive.
  virtual ProgramState ProgramStateOf(const Scene& scene) const = 0;
  /// The state as the LLM reads it (the reference's `initial=` string).
  virtual std::string StateText(const Scene& scene) const = 0;
  /// The directory of the environment's prompt templates (see mops/prompt.hpp).
  virtual std::filesystem::path PromptDirectory() const = 0;
  /// Names of the skills.
  std::vector<std::string> SkillNames() const;

  /// Compiles `actions` into segments. The base rejects unknown action names and checks that
  /// every segment names an action of the plan; the plugin checks parameters.
  CompileResult Compile(const std::vector<Action>& actions, const Scene& scene) const;

  /// What `rollout` (simulated from `scene` with the observation Compile asked for) means for
  /// this environment's tasks. Never null; throws only for misuse.
  std::shared_ptr<const Outcome> Interpret(const Scene& scene, const PlanExecution& plan, const Rollout& rollout) const;

  /// Writes a picture of `outcome` as PNG (for people and for vision-model feedback). Returns false
  /// when this environment draws no pictures; throws Error when the file cannot be written.
  virtual bool Render(const Scene& scene, const Outcome& outcome, const std::filesystem::path& png) const;

 protected:
  virtual void DoCompile(const std::vector<Action>& actions, const Scene& scene, CompileResult* result) const = 0;
  virtual std::shared_ptr<const Outcome> DoInterpret(const Scene& scene, const PlanExecution& plan,
                                                     const Rollout& rollout) const = 0;
};

/// An environment plugin's installed data directory, <prefix>/share/mops/<relative>, when the plugin
/// file `plugin` (its boost::dll::this_line_location()) lies in <prefix>/lib/mops/plugins and that
/// directory exists; else `fallback` (the source tree's copy, for a build tree).
std::filesystem::path PluginDataDirectory(const std::filesystem::path& plugin, const std::string& relative,
                                          const std::filesystem::path& fallback);

template <>
struct PluginKindOf<Environment> {
  static constexpr PluginKind value = PluginKind::kEnvironment;
};

}  // namespace mops
