// The plugin loader: scans plugin directories, checks every shared object it finds, and makes
// plugin objects that keep their library loaded for as long as they live.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mops/error.hpp"
#include "mops/plugin.hpp"

namespace mops {

/// Deleter of plugin objects: destroys the object, then releases its library.
template <class T>
struct PluginDeleter {
  mutable std::shared_ptr<void> library;  ///< keeps the shared object loaded
  void operator()(T* object) const {
    delete object;  // runs the plugin's destructor while its code is still mapped
    library.reset();
  }
};

/// An object made by a plugin. Its library stays loaded until the object is destroyed, even when
/// the registry that made it is gone.
template <class T>
using PluginPtr = std::unique_ptr<T, PluginDeleter<T>>;

/// One plugin found by a scan.
struct PluginEntry {
  const PluginInfo* info = nullptr;
  std::filesystem::path library_path;
  std::string fingerprint;
  std::shared_ptr<void> library;  ///< the loaded shared object
};

/// Something the scan noticed about a file. Errors make the named plugin unusable.
struct LoadProblem {
  enum class Severity { kDebug, kWarning, kError };
  Severity severity = Severity::kDebug;
  std::filesystem::path library_path;
  std::string kind;  ///< when the header could be read
  std::string name;  ///< when the header could be read
  std::string message;
};

/// A plugin picked by an experiment, with its options parsed once at validation.
struct PluginSelection {
  PluginKind kind = PluginKind::kTask;
  std::string name;
  std::shared_ptr<void> library;  ///< keeps the plugin's code (and the options' destructor) loaded
  ParsedOptions parsed;           ///< the typed options and their complete map
  ConfigNode given;               ///< the options as composed
  SourceLocation where;
  std::filesystem::path library_path;
  std::string fingerprint;
  const ConfigNode& options() const { return parsed.resolved; }
};

class PluginRegistry {
 public:
  /// Directories scanned by default: those in $MOPS_PLUGIN_PATH (colon-separated, first), then
  /// <directory of the running executable>/../lib/mops/plugins (the build tree and the install
  /// tree have the same layout).
  static std::vector<std::filesystem::path> DefaultSearchPath();

  /// Loads every "*.so" in `directories` (not recursive, sorted by name). Never throws because of a
  /// file: what cannot be used is recorded in problems().
  static PluginRegistry Scan(const std::vector<std::filesystem::path>& directories);

  PluginRegistry() = default;
  PluginRegistry(PluginRegistry&&) noexcept = default;
  PluginRegistry& operator=(PluginRegistry&&) noexcept = default;

  const std::vector<PluginEntry>& plugins() const { return plugins_; }
  const std::vector<LoadProblem>& problems() const { return problems_; }
  const std::vector<std::filesystem::path>& directories() const { return directories_; }

  /// Names of the usable plugins of `kind`, sorted.
  std::vector<std::string> Names(PluginKind kind) const;

  /// The plugin (kind, name). Throws PluginError when it is unknown (the message lists the
  /// available names of that kind, the closest match, and any file of that name that failed to
  /// load), or when two files provide it (the message names both).
  const PluginEntry& Find(PluginKind kind, std::string_view name) const;

  /// Whether (kind, name) is usable.
  bool Has(PluginKind kind, std::string_view name) const;

  /// Makes plugin `name` of the interface's kind from `options` (nullptr = defaults).
  /// Throws ConfigError for bad options and PluginError when the factory throws.
  template <class Interface>
  PluginPtr<Interface> Create(std::string_view name, const ConfigNode* options,
                              const OptionsContext& ctx) const {
    const PluginEntry& entry = Find(PluginKindOf<Interface>::value, name);
    return Typed<Interface>(entry, CreateObject(entry, entry.info->parse(options, ctx)));
  }

  /// Makes the plugin an experiment selected, from the options validation parsed (not again).
  template <class Interface>
  PluginPtr<Interface> Create(const PluginSelection& selection) const {
    const PluginEntry& entry = Find(PluginKindOf<Interface>::value, selection.name);
    return Typed<Interface>(entry, CreateObject(entry, selection.parsed));
  }

 private:
  template <class Interface>
  static PluginPtr<Interface> Typed(const PluginEntry& entry, std::unique_ptr<PluginObject> object) {
    auto* typed = dynamic_cast<Interface*>(object.get());
    if (typed == nullptr) ThrowWrongInterface(entry);
    object.release();
    return PluginPtr<Interface>(typed, PluginDeleter<Interface>{entry.library});
  }
  std::unique_ptr<PluginObject> CreateObject(const PluginEntry& entry, const ParsedOptions& options) const;
  [[noreturn]] static void ThrowWrongInterface(const PluginEntry& entry);
  void LoadFile(const std::filesystem::path& path);

  std::vector<std::filesystem::path> directories_;
  std::vector<PluginEntry> plugins_;
  std::vector<LoadProblem> problems_;
};

}  // namespace mops
