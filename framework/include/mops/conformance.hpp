// The plugin conformance checks, shared by the in-tree GoogleTest suite (tests/conformance/) and
// `mops check <kind>/<name>`, which is how an out-of-tree author runs them on a built plugin.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mops/plugin.hpp"

namespace mops {

class PluginRegistry;

struct ConformanceCheck {
  enum class Outcome { kPass, kFail, kSkip };
  std::string name;    ///< e.g. "schema_documented"
  std::string what;    ///< one line: what the check asks of a plugin
  Outcome outcome = Outcome::kPass;
  std::string detail;  ///< why it failed or was skipped
};

/// Runs every check that applies to plugin (kind, name) of `registry`: generic ones (options
/// documented, defaults valid and stable, unknown options rejected with file:line, constructs from
/// its defaults) and kind-specific ones (a task names a loaded environment, has a goal and a
/// finite success target, and costs an empty rollout without throwing). Never throws for a
/// misbehaving plugin; throws PluginError when (kind, name) is not found.
std::vector<ConformanceCheck> CheckConformance(const PluginRegistry& registry, PluginKind kind,
                                               std::string_view name);

}  // namespace mops
