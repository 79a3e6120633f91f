#include "mops/plugin.hpp"

namespace mops {

std::string_view PluginKindName(PluginKind kind) {
  switch (kind) {
    case PluginKind::kMethod: return "method";
    case PluginKind::kLlm: return "llm";
    case PluginKind::kOptimizer: return "optimizer";
    case PluginKind::kSolver: return "solver";
    case PluginKind::kSimulator: return "simulator";
    case PluginKind::kEnvironment: return "environment";
    case PluginKind::kTask: return "task";
  }
  return "unknown";
}

std::optional<PluginKind> ParsePluginKind(std::string_view name) {
  for (PluginKind kind : AllPluginKinds()) {
    if (PluginKindName(kind) == name) return kind;
  }
  return std::nullopt;
}

const std::vector<PluginKind>& AllPluginKinds() {
  static const std::vector<PluginKind> kinds = {PluginKind::kMethod,    PluginKind::kLlm,       PluginKind::kOptimizer,
                                                PluginKind::kSolver,    PluginKind::kSimulator,
                                                PluginKind::kEnvironment, PluginKind::kTask};
  return kinds;
}

std::string_view HostFingerprint() { return MOPS_BUILD_FINGERPRINT; }

}  // namespace mops
