// A domain (drawing, pushing): its scene, the skills it offers the LLM, the state programs see, its
// prompt templates, and how a plan of actions compiles into trajectory problems.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mops/action.hpp"
#include "mops/plugin.hpp"
#include "mops/program.hpp"
#include "mops/scene.hpp"
#include "mops/trajectory_problem.hpp"

namespace mops {

/// One skill the LLM may call, with its exact signature and meaning (for the prompt).
struct SkillInfo {
  std::string name;
  std::string signature;
  std::string description;
};

/// A part of a compiled plan: the trajectory problem of one action, posed from the configuration
/// the previous part ended in (so parts are solved one after the other).
struct CompiledSegment {
  int action = 0;
  std::function<TrajectoryProblem(const Eigen::VectorXd& q_start)> make;
};

/// Result of compiling a plan: its segments, or a precise reason it cannot be executed.
struct CompileResult {
  bool ok = false;
  std::string error;  ///< names the action (index and name) and the offending parameter
  std::vector<CompiledSegment> segments;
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

  /// Compiles `actions`. The base rejects unknown action names; the plugin checks parameters.
  CompileResult Compile(const std::vector<Action>& actions, const Scene& scene) const;

 protected:
  virtual void DoCompile(const std::vector<Action>& actions, const Scene& scene, CompileResult* result) const = 0;
};

template <>
struct PluginKindOf<Environment> {
  static constexpr PluginKind value = PluginKind::kEnvironment;
};

}  // namespace mops
