#include "mops/registry.hpp"

#include <dlfcn.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <algorithm>
#include <cstdlib>
#include <map>

#include "mops/log.hpp"
#include "mops/suggest.hpp"

namespace mops {
namespace fs = std::filesystem;

std::vector<fs::path> PluginRegistry::DefaultSearchPath() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("MOPS_PLUGIN_PATH"); env != nullptr) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string_view part = rest.substr(0, colon);
      if (!part.empty()) dirs.emplace_back(std::string(part));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  std::error_code ec;
  const fs::path exe = boost::dll::program_location(ec);
  // Beside the program (<prefix>/bin/mops -> <prefix>/lib/mops/plugins), where that exists: it
  // does not for a program that is not mops (Python importing the mops module).
  if (!ec) {
    const fs::path beside = fs::weakly_canonical(exe.parent_path().parent_path() / "lib" / "mops" / "plugins", ec);
    if (!ec && fs::is_directory(beside, ec)) dirs.push_back(beside);
  }
  // Beside the framework library itself (<prefix>/lib/libmops_framework.so -> <prefix>/lib/mops/
  // plugins): what a process that is not `mops` finds, e.g. Python importing the mops module.
  const fs::path library = boost::dll::this_line_location(ec);
  if (!ec) {
    const fs::path beside = fs::weakly_canonical(library.parent_path() / "mops" / "plugins", ec);
    if (!ec && std::find(dirs.begin(), dirs.end(), beside) == dirs.end()) dirs.push_back(beside);
  }
  return dirs;
}

PluginRegistry PluginRegistry::Scan(const std::vector<fs::path>& directories) {
  PluginRegistry registry;
  registry.directories_ = directories;
  for (const fs::path& dir : directories) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      registry.problems_.push_back(LoadProblem{LoadProblem::Severity::kWarning, dir, "", "",
                                               "plugin directory does not exist"});
      continue;
    }
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".so" && (e.is_regular_file() || e.is_symlink())) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) registry.LoadFile(f);
  }
  for (const LoadProblem& p : registry.problems_) {
    const std::string text = "plugin loader: " + p.library_path.string() + ": " + p.message;
    if (p.severity == LoadProblem::Severity::kDebug) {
      LogDebug(text);
    } else {
      LogWarning(text);
    }
  }
  return registry;
}

void PluginRegistry::LoadFile(const fs::path& path) {
  auto problem = [&](LoadProblem::Severity severity, std::string message, std::string kind = {},
                     std::string name = {}) {
    problems_.push_back(LoadProblem{severity, path, std::move(kind), std::move(name), std::move(message)});
  };
  auto library = std::make_shared<boost::dll::shared_library>();
  boost::dll::fs::error_code ec;
  // Local scope: plugins must not see each other's symbols (Simbody and SUNDIALS clash).
  library->load(path, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, ec);
  if (ec) {
    // boost::dll's error code says only "Bad file descriptor"; dlerror() names the missing library
    // or the undefined symbol, which is what the author needs.
    std::string reason = ec.message();
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      dlclose(handle);
    } else if (const char* text = dlerror()) {
      reason = text;
    }
    problem(LoadProblem::Severity::kWarning, "cannot be loaded as a shared library: " + reason +
                                                 " (a missing dependency? run 'ldd " + path.string() + "')");
    return;
  }
  if (!library->has(kPluginAliasName)) {
    problem(LoadProblem::Severity::kDebug,
            "not a mops plugin (no '" + std::string(kPluginAliasName) + "' alias); skipped");
    return;
  }
  const PluginHeader* header = nullptr;
  try {
    header = library->get_alias<const PluginHeader*()>(kPluginAliasName)();
  } catch (const std::exception& e) {
    problem(LoadProblem::Severity::kError, std::string("reading its plugin header threw: ") + e.what());
    return;
  }
  if (header == nullptr || header->magic != kPluginMagic) {
    problem(LoadProblem::Severity::kError, "its 'mops_plugin' alias does not return a mops plugin header");
    return;
  }
  const std::string kind_text = header->kind ? header->kind : "";
  const std::string name_text = header->name ? header->name : "";
  if (header->api_version != kPluginApiVersion) {
    problem(LoadProblem::Severity::kError,
            "plugin " + kind_text + "/" + name_text + " was built for plugin API version " +
                std::to_string(header->api_version) + ", but this mops has API version " +
                std::to_string(kPluginApiVersion) + "; rebuild the plugin against this mops",
            kind_text, name_text);
    return;
  }
  const std::string fingerprint = header->fingerprint ? header->fingerprint : "";
  if (fingerprint != HostFingerprint()) {
    problem(LoadProblem::Severity::kError,
            "plugin " + kind_text + "/" + name_text + " was built as '" + fingerprint +
                "' but the host is '" + std::string(HostFingerprint()) +
                "'; rebuild the plugin with the same compiler and mops version",
            kind_text, name_text);
    return;
  }
  const PluginInfo* info = nullptr;
  try {
    info = &header->info();
  } catch (const std::exception& e) {
    problem(LoadProblem::Severity::kError,
            "plugin " + kind_text + "/" + name_text + " threw while describing itself: " + e.what(),
            kind_text, name_text);
    return;
  } catch (...) {
    problem(LoadProblem::Severity::kError,
            "plugin " + kind_text + "/" + name_text + " threw a non-standard exception while describing itself",
            kind_text, name_text);
    return;
  }
  if (info->name.empty() || info->schema == nullptr || !info->create || !info->parse) {
    problem(LoadProblem::Severity::kError, "plugin " + kind_text + "/" + name_text + " has an incomplete PluginInfo",
            kind_text, name_text);
    return;
  }
  plugins_.push_back(PluginEntry{info, path, fingerprint, std::static_pointer_cast<void>(library)});
}

std::vector<std::string> PluginRegistry::Names(PluginKind kind) const {
  std::vector<std::string> names;
  for (const PluginEntry& e : plugins_) {
    if (e.info->kind == kind && std::find(names.begin(), names.end(), e.info->name) == names.end()) {
      names.push_back(e.info->name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool PluginRegistry::Has(PluginKind kind, std::string_view name) const {
  int count = 0;
  for (const PluginEntry& e : plugins_) count += e.info->kind == kind && e.info->name == name;
  return count == 1;
}

const PluginEntry& PluginRegistry::Find(PluginKind kind, std::string_view name) const {
  std::vector<const PluginEntry*> matches;
  for (const PluginEntry& e : plugins_) {
    if (e.info->kind == kind && e.info->name == name) matches.push_back(&e);
  }
  const std::string id = std::string(PluginKindName(kind)) + "/" + std::string(name);
  if (matches.size() == 1) return *matches.front();
  if (matches.size() > 1) {
    std::string message = "plugin " + id + " is provided by " + std::to_string(matches.size()) + " files: ";
    for (std::size_t i = 0; i < matches.size(); ++i) {
      message += (i ? " and " : "") + matches[i]->library_path.string();
    }
    message += "; remove one of them or take its directory off MOPS_PLUGIN_PATH";
    throw PluginError(message);
  }
  const std::vector<std::string> available = Names(kind);
  std::string message = "unknown " + std::string(PluginKindName(kind)) + " plugin '" + std::string(name) +
                        "'. Available " + std::string(PluginKindName(kind)) + " plugins: " + JoinNames(available) + ".";
  message += DidYouMean(name, available);
  for (const LoadProblem& p : problems_) {
    if (p.severity == LoadProblem::Severity::kError && p.kind == PluginKindName(kind) && p.name == name) {
      message += "\n  " + p.library_path.string() + " provides it but was not loaded: " + p.message;
    }
  }
  std::string dirs;
  for (const fs::path& d : directories_) dirs += (dirs.empty() ? "" : ":") + d.string();
  message += "\n  (searched: " + (dirs.empty() ? std::string("no directories") : dirs) +
             "; add directories with MOPS_PLUGIN_PATH)";
  throw PluginError(message);
}

std::unique_ptr<PluginObject> PluginRegistry::CreateObject(const PluginEntry& entry,
                                                           const ParsedOptions& options) const {
  const std::string id = std::string(PluginKindName(entry.info->kind)) + "/" + entry.info->name;
  if (!options.value) throw PluginError("plugin " + id + ": its options were not parsed (validate the experiment first)");
  try {
    std::unique_ptr<PluginObject> object = entry.info->create(options);
    if (!object) throw PluginError("plugin " + id + " (" + entry.library_path.string() + ") made no object");
    return object;
  } catch (const ConfigError&) {
    throw;
  } catch (const PluginError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError("plugin " + id + " (" + entry.library_path.string() + ") failed to construct: " + e.what());
  } catch (...) {
    throw PluginError("plugin " + id + " (" + entry.library_path.string() +
                      ") failed to construct: a non-standard exception");
  }
}

void PluginRegistry::ThrowWrongInterface(const PluginEntry& entry) {
  throw PluginError("plugin " + std::string(PluginKindName(entry.info->kind)) + "/" + entry.info->name + " (" +
                    entry.library_path.string() + ") made an object that does not implement its interface");
}

}  // namespace mops
