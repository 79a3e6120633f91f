// A domain (drawing, pushing): its scene, the skills it offers the LLM, and how a plan of actions
// compiles into a trajectory problem.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mops/action.hpp"
#include "mops/plugin.hpp"

namespace mops {

class Scene;              // mops/scene.hpp
class TrajectoryProblem;  // mops/trajectory_problem.hpp

/// One skill the LLM may call, with its exact signature and meaning (for the prompt).
struct SkillInfo {
  std::string name;
  std::string signature;
  std::string description;
};

/// Result of compiling a plan: a problem, or a precise reason it cannot be executed.
struct CompileResult {
  bool ok = false;
  std::string error;  ///< names the action (index and name) and the offending parameter
  std::shared_ptr<const TrajectoryProblem> problem;
};

class Environment : public PluginObject {
 public:
  /// Skills offered to the program.
  virtual std::vector<SkillInfo> Skills() const = 0;
  /// The scene at the start of every rollout.
  virtual const Scene& InitialScene() const = 0;
  /// The state as the LLM sees it (the reference's `initial=` string).
  virtual std::string StateText(const Scene& scene) const = 0;
  /// Compiles `actions`; thread-safe. The base rejects unknown action names.
  CompileResult Compile(const std::vector<Action>& actions, const Scene& scene) const;

 protected:
  virtual void DoCompile(const std::vector<Action>& actions, const Scene& scene,
                         CompileResult* result) const = 0;
};

template <>
struct PluginKindOf<Environment> {
  static constexpr PluginKind value = PluginKind::kEnvironment;
};

}  // namespace mops
