// _mops: the C++ half of the Python module `mops` (python/mops/__init__.py is the other): the
// plugin registry, option schemas, config validation and in-process runs, with the GIL released
// while the host works.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <boost/dll/runtime_symbol_info.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/html.hpp"
#include "mops/log.hpp"
#include "mops/registry.hpp"
#include "mops/runner.hpp"
#include "mops/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// Where libmops_framework.so is: the anchor of the build tree and of an installed prefix.
fs::path FrameworkLibrary() {
  std::error_code ec;
  const fs::path library = boost::dll::symbol_location(mops::WriteRunPage, ec);
  if (ec) throw mops::Error("cannot locate libmops_framework: " + ec.message());
  return fs::weakly_canonical(library);
}

mops::PluginRegistry Registry(const std::vector<std::string>& plugin_dirs) {
  std::vector<fs::path> dirs(plugin_dirs.begin(), plugin_dirs.end());
  for (const fs::path& d : mops::PluginRegistry::DefaultSearchPath()) dirs.push_back(d);
  return mops::PluginRegistry::Scan(dirs);
}

// mops::ConfigError -> mops.ConfigError(message, diagnostics) with file, line, column, message.
[[noreturn]] void RaiseConfigError(const mops::ConfigError& e) {
  py::list diagnostics;
  for (const mops::Diagnostic& d : e.diagnostics()) {
    py::dict item;
    item["file"] = d.where.file;
    item["line"] = d.where.line;
    item["column"] = d.where.column;
    item["message"] = d.message;
    item["text"] = d.ToString();
    diagnostics.append(item);
  }
  const py::object cls = py::module_::import("mops").attr("ConfigError");
  const py::object error = cls(std::string(e.what()), diagnostics);
  PyErr_SetObject(cls.ptr(), error.ptr());
  throw py::error_already_set();
}

template <typename F>
auto Translating(F&& f) {
  try {
    return f();
  } catch (const mops::ConfigError& e) {
    RaiseConfigError(e);
  }
}

py::dict Schema(const mops::OptionsSchema& schema);

py::dict Field(const mops::OptionSpec& f) {
  py::dict d;
  d["name"] = f.name;
  d["type"] = f.TypeText();
  d["description"] = f.description;
  d["required"] = f.required;
  d["default"] = f.required || f.type == mops::OptionType::kSection ? py::object(py::none()) : py::str(f.default_text);
  d["allowed"] = f.RangeText();
  d["minimum"] = f.minimum ? py::object(py::float_(*f.minimum)) : py::object(py::none());
  d["maximum"] = f.maximum ? py::object(py::float_(*f.maximum)) : py::object(py::none());
  d["choices"] = f.choices;
  if (f.type == mops::OptionType::kSection && f.section) d["options"] = Schema(*f.section)["options"];
  return d;
}

py::dict Schema(const mops::OptionsSchema& schema) {
  py::list fields;
  for (const mops::OptionSpec& f : schema.fields) fields.append(Field(f));
  py::dict d;
  d["options"] = fields;
  return d;
}

py::dict Entry(const mops::PluginRegistry& registry, const mops::PluginEntry& e) {
  py::dict d;
  d["kind"] = std::string(mops::PluginKindName(e.info->kind));
  d["name"] = e.info->name;
  d["description"] = e.info->description;
  d["environment"] = e.info->environment.empty() ? py::object(py::none()) : py::object(py::str(e.info->environment));
  d["library"] = e.library_path.string();
  d["fingerprint"] = e.fingerprint;
  d["duplicate"] = !registry.Has(e.info->kind, e.info->name);
  return d;
}

mops::PluginKind Kind(const std::string& text) {
  const std::optional<mops::PluginKind> kind = mops::ParsePluginKind(text);
  if (!kind) {
    std::string kinds;
    for (mops::PluginKind k : mops::AllPluginKinds()) kinds += (kinds.empty() ? "" : ", ") + std::string(mops::PluginKindName(k));
    throw py::value_error("unknown plugin kind '" + text + "'; kinds: " + kinds);
  }
  return *kind;
}

py::list Plugins(const std::optional<std::string>& kind, const std::vector<std::string>& plugin_dirs) {
  const std::optional<mops::PluginKind> only = kind ? std::optional(Kind(*kind)) : std::nullopt;
  const mops::PluginRegistry registry = Registry(plugin_dirs);
  py::list out;
  for (const mops::PluginEntry& e : registry.plugins()) {
    if (!only || e.info->kind == *only) out.append(Entry(registry, e));
  }
  return out;
}

py::dict Describe(const std::string& id, const std::vector<std::string>& plugin_dirs) {
  const std::size_t slash = id.find('/');
  if (slash == std::string::npos) throw py::value_error("name the plugin as <kind>/<name>, e.g. optimizer/cmaes");
  const mops::PluginKind kind = Kind(id.substr(0, slash));
  const mops::PluginRegistry registry = Registry(plugin_dirs);
  const mops::PluginEntry& e = registry.Find(kind, id.substr(slash + 1));
  py::dict d = Entry(registry, e);
  d["options"] = Schema(*e.info->schema)["options"];
  return d;
}

py::dict Validate(const std::string& path, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& plugin_dirs) {
  return Translating([&] {
    const mops::PluginRegistry registry = Registry(plugin_dirs);
    const mops::Experiment e =
        mops::ValidateExperiment(mops::ComposeExperiment(path, mops::ParseOverrides(overrides)), registry);
    py::dict d;
    d["name"] = e.settings.name;
    d["method"] = e.method();
    d["seed"] = e.settings.seed;
    py::dict plugins;
    for (const auto& [kind, selection] : e.plugins) plugins[py::str(std::string(mops::PluginKindName(kind)))] = selection.name;
    d["plugins"] = plugins;
    d["config"] = mops::ToYaml(e.resolved);
    return d;
  });
}

py::dict Run(const std::string& path, const std::vector<std::string>& overrides, const std::string& out,
             bool progress, const std::vector<std::string>& plugin_dirs, const std::string& command_line) {
  return Translating([&] {
    const mops::PluginRegistry registry = Registry(plugin_dirs);
    const mops::Experiment e =
        mops::ValidateExperiment(mops::ComposeExperiment(path, mops::ParseOverrides(overrides)), registry);
    mops::RunOutcome outcome;
    {
      const mops::LogLevel level = mops::GetLogLevel();
      if (!progress) mops::SetLogLevel(mops::LogLevel::kWarning);
      py::gil_scoped_release release;  // evaluation threads (a Python task among them) take it as they need it
      try {
        // SIGINT/SIGTERM stop the run between evaluations; Python's handlers are back afterwards.
        outcome = mops::RunExperiment(e, registry, mops::RunRequest{out, command_line, true});
      } catch (...) {
        mops::SetLogLevel(level);
        throw;
      }
      mops::SetLogLevel(level);
    }
    py::dict d;
    d["directory"] = outcome.directory;
    d["status"] = outcome.status;
    d["message"] = outcome.message;
    d["success"] = outcome.success;
    d["best_cost"] = outcome.best_cost;
    d["interrupted"] = outcome.interrupted;
    return d;
  });
}

}  // namespace

PYBIND11_MODULE(_mops, m) {
  m.doc() = "The C++ half of mops (use the mops package)";
  py::register_exception<mops::Error>(m, "Error", PyExc_RuntimeError);
  m.attr("__version__") = MOPS_VERSION_STRING;
  m.def("framework_library", [] { return FrameworkLibrary(); }, "The path of libmops_framework.so in use");
  m.def("plugins", &Plugins, py::arg("kind") = py::none(), py::arg("plugin_dirs") = std::vector<std::string>{});
  m.def("describe", &Describe, py::arg("id"), py::arg("plugin_dirs") = std::vector<std::string>{});
  m.def("validate", &Validate, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
        py::arg("plugin_dirs") = std::vector<std::string>{});
  m.def("run", &Run, py::arg("path"), py::arg("overrides"), py::arg("out"), py::arg("progress"), py::arg("plugin_dirs"),
        py::arg("command_line"));
  m.def("write_run_page", [](const fs::path& dir) { return mops::WriteRunPage(dir); }, py::arg("directory"));
}
