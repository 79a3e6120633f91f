// The boundary between the `python` task plugin (python_task.cpp, no Python symbols) and its
// implementation (python_cost.cpp, linked against the Python C API resolved at load time): the
// plugin loads libpython into the process only where no interpreter is there already (the `mops`
// command line), then the implementation, so a task plugin works in `mops` and inside Python alike.
#pragma once

#include <string>

#include "mops/task.hpp"

namespace mops::python_task {

/// A cost function loaded from a Python file. Every call takes the GIL; safe from any thread.
class PythonCost {
 public:
  virtual ~PythonCost() = default;
  virtual std::string Goal() const = 0;
  virtual double Target() const = 0;
  virtual double MaxError() const = 0;
  /// `outcome_json` is the environment's Outcome::ToJson(). Throws mops::Error with the Python
  /// traceback's line in the file when the function raises or returns something else than a cost.
  virtual void Cost(const std::string& outcome_json, CostReport* report) const = 0;
};

/// The implementation's entry point (extern "C", found with dlsym): loads `file`, checks it
/// declares what a task needs, returns a new PythonCost, or nullptr with `*error` set.
using LoadFunction = PythonCost* (*)(const char* file, const char* environment, const char* function, std::string* error);
inline constexpr const char* kLoadSymbol = "mops_python_cost_load";

}  // namespace mops::python_task
