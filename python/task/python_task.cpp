// `python`: a task whose cost is a Python function in a file named in YAML. Trusted research code:
// unlike LLM programs it runs in the host process, unsandboxed. See README.md beside this file.
#include <dlfcn.h>

#include <boost/dll/runtime_symbol_info.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>

#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/options.hpp"
#include "mops/plugin.hpp"
#include "python_cost.hpp"

namespace mops::python_task {
namespace {

struct Options {
  std::filesystem::path file;
  std::string environment;
  std::string function = "cost";
  static void Declare(OptionsDeclaration<Options>& d) {
    d.Add("file", &Options::file,
          "The Python file that defines the task: GOAL, TARGET, optionally MAX_ERROR and ENVIRONMENT, and the cost "
          "function (relative to the config file)")
        .Required()
        .MustExist();
    d.Add("environment", &Options::environment, "The environment the task is for (checked against the experiment's)")
        .Required();
    d.Add("function", &Options::function, "The name of the cost function in the file");
  }
};

// The implementation, loaded once per process: libpython first where the process has no
// interpreter (its symbols global, as an embedding program's would be), then python_cost.so.
LoadFunction Implementation() {
  static std::once_flag once;
  static LoadFunction load = nullptr;
  static std::string problem;
  std::call_once(once, [] {
    if (dlsym(RTLD_DEFAULT, "Py_IsInitialized") == nullptr &&
        dlopen(MOPS_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL) == nullptr) {
      problem = std::string("cannot load Python (" MOPS_LIBPYTHON "): ") + dlerror();
      return;
    }
    std::error_code ec;
    const std::filesystem::path here = boost::dll::this_line_location(ec);
    const std::filesystem::path impl = here.parent_path() / "python" / "mops_python_cost.so";
    // Never unloaded: an interpreter cannot be.
    void* handle = dlopen(impl.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle == nullptr) {
      problem = "cannot load " + impl.string() + ": " + dlerror();
      return;
    }
    load = reinterpret_cast<LoadFunction>(dlsym(handle, kLoadSymbol));
    if (load == nullptr) problem = impl.string() + " has no " + kLoadSymbol;
  });
  if (load == nullptr) throw PluginError("task python: " + problem);
  return load;
}

class PythonTask final : public Task {
 public:
  explicit PythonTask(const Options& options) {
    std::string error;
    cost_.reset(Implementation()(options.file.c_str(), options.environment.c_str(), options.function.c_str(), &error));
    if (!cost_) throw Error("task python: " + error);
    goal_ = cost_->Goal();
    target_ = cost_->Target();
    max_error_ = cost_->MaxError();
  }
  std::string Goal() const override { return goal_; }
  double SuccessTarget() const override { return target_; }
  double MaxError() const override { return max_error_; }

 protected:
  void DoCost(const Outcome& outcome, CostReport* report) const override { cost_->Cost(outcome.ToJson(), report); }

 private:
  std::unique_ptr<PythonCost> cost_;
  std::string goal_;
  double target_ = 0, max_error_ = NAN;
};

}  // namespace
}  // namespace mops::python_task

MOPS_TASK_PLUGIN(mops::kAnyEnvironment, "python",
                 "A task whose cost is a Python function in a file (trusted code, run unsandboxed in the host)",
                 mops::python_task::PythonTask, mops::python_task::Options)
