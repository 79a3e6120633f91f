// The `python` task's implementation: the file loaded as a module, its cost function called under
// the GIL with the outcome as Python objects (every list of numbers a numpy array).
#include <pybind11/embed.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>

#include "mops/error.hpp"
#include "python_cost.hpp"

namespace py = pybind11;

namespace mops::python_task {
namespace {

// The Python half: loading the file, turning the outcome's JSON into arrays, checking what the
// function returns, and naming the line of the file where an exception came from.
const char* kHelpers = R"py(
import json, math, traceback, types
import numpy as np

def _convert(x):
    if isinstance(x, dict):
        return {k: _convert(v) for k, v in x.items()}
    if isinstance(x, list):
        if x and all((isinstance(v, (int, float)) and not isinstance(v, bool)) or v is None for v in x):
            return np.array([np.nan if v is None else v for v in x], dtype=np.float64)
        items = [_convert(v) for v in x]
        if items and all(isinstance(i, np.ndarray) for i in items) and len({i.shape for i in items}) == 1:
            return np.stack(items)
        return items
    return x

def load(path, function):
    with open(path) as f:
        source = f.read()
    module = types.ModuleType("mops_task_" + "".join(c if c.isalnum() else "_" for c in path))
    module.__file__ = path
    exec(compile(source, path, "exec"), module.__dict__)
    problems = []
    fn = getattr(module, function, None)
    if not callable(fn):
        problems.append("defines no function %s(outcome)" % function)
    goal = getattr(module, "GOAL", None)
    if not isinstance(goal, str) or not goal.strip():
        problems.append("defines no GOAL (the text the LLM is asked to achieve)")
    target = getattr(module, "TARGET", None)
    if isinstance(target, bool) or not isinstance(target, (int, float)) or not math.isfinite(target) or target < 0:
        problems.append("defines no TARGET (a finite cost >= 0 at or below which a run succeeds)")
    max_error = getattr(module, "MAX_ERROR", float("nan"))
    if isinstance(max_error, bool) or not isinstance(max_error, (int, float)):
        problems.append("MAX_ERROR must be a number")
    elif isinstance(target, (int, float)) and not math.isnan(max_error) and not max_error > target:
        problems.append("MAX_ERROR must exceed TARGET")
    environment = getattr(module, "ENVIRONMENT", None)
    if problems:
        raise ValueError("%s %s" % (path, "; ".join(problems)))
    return fn, goal, float(target), float(max_error), environment

def call(fn, text):
    out = fn(_convert(json.loads(text)))
    note = ""
    if isinstance(out, dict):
        if "cost" not in out:
            raise TypeError("the cost function returned a dict without 'cost'")
        total, terms, note = out["cost"], out.get("terms", {}), out.get("note", "")
    elif isinstance(out, tuple) and len(out) == 2:
        total, terms = out
    else:
        total, terms = out, {}
    if isinstance(total, bool) or not isinstance(total, (int, float, np.floating, np.integer)):
        raise TypeError("the cost function must return a number, (number, {term: number}) or "
                        "{'cost': number, 'terms': {...}}; it returned %s" % type(out).__name__)
    if not isinstance(terms, dict):
        raise TypeError("the cost terms must be a dict of name -> number, not %s" % type(terms).__name__)
    return float(total), [(str(k), float(v)) for k, v in terms.items()], str(note)

def describe(e, tb, path):
    head = "%s: %s" % (type(e).__name__, e)
    if isinstance(e, SyntaxError) and e.filename == path:
        return "%s:%s: %s" % (path, e.lineno, head)
    frames = traceback.extract_tb(tb if tb is not None else e.__traceback__)
    mine = [f for f in frames if f.filename == path]
    where = mine[-1] if mine else None
    if where is None:
        return head
    return "%s:%d in %s: %s  [%s]" % (where.filename, where.lineno, where.name, head, (where.line or "").strip())
)py";

// The interpreter: the process's own (Python importing mops), or one started here (the mops
// command line) and left running with the GIL released, so any evaluation thread can take it.
void EnsureInterpreter() {
  if (Py_IsInitialized()) return;
  py::initialize_interpreter(false);  // Python's signal handlers stay off: Ctrl-C is the host's
  PyEval_SaveThread();
}

py::dict& Helpers() {
  static py::dict* helpers = [] {
    auto* d = new py::dict();  // never destroyed: the interpreter outlives every static destructor
    (*d)["__builtins__"] = py::module_::import("builtins");
    py::exec(kHelpers, *d);
    return d;
  }();
  return *helpers;
}

std::string Describe(py::error_already_set& e, const std::string& file) {
  try {
    return Helpers()["describe"](e.value(), e.trace(), file).cast<std::string>();
  } catch (const std::exception&) {
    return e.what();
  }
}

class FileCost final : public PythonCost {
 public:
  FileCost(std::string file, py::object function, std::string goal, double target, double max_error)
      : file_(std::move(file)), function_(std::move(function)), goal_(std::move(goal)), target_(target), max_error_(max_error) {}
  ~FileCost() override {
    py::gil_scoped_acquire gil;
    function_ = py::object();
  }
  std::string Goal() const override { return goal_; }
  double Target() const override { return target_; }
  double MaxError() const override { return max_error_; }
  void Cost(const std::string& outcome_json, CostReport* report) const override {
    py::gil_scoped_acquire gil;
    try {
      const py::tuple r = Helpers()["call"](function_, py::str(outcome_json));
      report->total = r[0].cast<double>();
      for (const py::handle& term : r[1].cast<py::list>()) {
        const py::tuple t = term.cast<py::tuple>();
        report->terms.emplace_back(t[0].cast<std::string>(), t[1].cast<double>());
      }
      report->note = r[2].cast<std::string>();
    } catch (py::error_already_set& e) {
      const std::string what = Describe(e, file_);
      throw Error("python task: " + what);
    }
  }

 private:
  std::string file_;
  py::object function_;
  std::string goal_;
  double target_, max_error_;
};

}  // namespace
}  // namespace mops::python_task

extern "C" __attribute__((visibility("default"))) mops::python_task::PythonCost* mops_python_cost_load(
    const char* file, const char* environment, const char* function, std::string* error) {
  using namespace mops::python_task;
  try {
    EnsureInterpreter();
    py::gil_scoped_acquire gil;
    try {
      const py::tuple t = Helpers()["load"](py::str(file), py::str(function));
      const py::object declared = t[4];
      if (!declared.is_none() && py::str(declared).cast<std::string>() != environment) {
        *error = std::string(file) + " declares ENVIRONMENT = '" + py::str(declared).cast<std::string>() +
                 "', but its options say '" + environment + "'";
        return nullptr;
      }
      return new FileCost(file, t[0], t[1].cast<std::string>(), t[2].cast<double>(), t[3].cast<double>());
    } catch (py::error_already_set& e) {
      *error = Describe(e, file);
      return nullptr;
    }
  } catch (const std::exception& e) {
    *error = e.what();
    return nullptr;
  }
}
