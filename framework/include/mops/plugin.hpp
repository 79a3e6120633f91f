// What a plugin shared object exports, and the one macro that exports it.
//
// Every plugin .so carries exactly one registration:
//
//   MOPS_PLUGIN(mops::Optimizer, "cmaes", "CMA-ES with active covariance update",
//               CmaesOptimizer, CmaesOptions)
//
// `CmaesOptimizer` derives from the interface and has a constructor taking `const CmaesOptions&`.
// Task plugins also name their environment: MOPS_TASK_PLUGIN("draw", "star", "…", Star, StarOptions).
//
// The macro exports, through BOOST_DLL_ALIAS, a function returning a PluginHeader: a plain struct
// whose layout never changes, so the host can read the API version and build fingerprint of any
// plugin — even one built against another mops — before it touches anything else.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include <boost/dll/alias.hpp>

#include "mops/config_node.hpp"
#include "mops/options.hpp"
#include "mops/version.hpp"

namespace mops {

/// Bumped whenever an interface, PluginInfo or a value type crossing the plugin boundary changes.
inline constexpr std::uint32_t kPluginApiVersion = 6;
/// "MOPS" in ASCII: tells a mops plugin header from random memory.
inline constexpr std::uint32_t kPluginMagic = 0x4D4F5053u;

enum class PluginKind { kMethod, kLlm, kOptimizer, kSolver, kSimulator, kEnvironment, kTask };

/// "method", "llm", "optimizer", "solver", "simulator", "environment", "task".
std::string_view PluginKindName(PluginKind kind);
/// Inverse of PluginKindName.
std::optional<PluginKind> ParsePluginKind(std::string_view name);
/// All kinds, in the order above.
const std::vector<PluginKind>& AllPluginKinds();

/// Root of every object a plugin makes.
class PluginObject {
 public:
  virtual ~PluginObject() = default;
};

/// A plugin's options after parsing: the typed struct (owned by the plugin's code, so keep the
/// plugin's library loaded while it lives) and the same options as a complete map for records.
struct ParsedOptions {
  std::shared_ptr<const void> value;
  ConfigNode resolved;
};

/// The environment of a task plugin that serves any environment: its options must name the one
/// it is for (`environment: draw`), which the host checks against the experiment's.
inline constexpr const char* kAnyEnvironment = "*";

/// Everything the host knows about one plugin. Lives in the plugin's static storage.
struct PluginInfo {
  PluginKind kind = PluginKind::kTask;
  std::string name;
  std::string description;
  std::string environment;  ///< tasks only: the environment plugin this task belongs to (or kAnyEnvironment)
  const OptionsSchema* schema = nullptr;
  /// Parses `options` strictly (once): the typed struct and the complete map (defaults filled in).
  /// Throws ConfigError.
  std::function<ParsedOptions(const ConfigNode* options, const OptionsContext& ctx)> parse;
  /// Constructs the plugin object from options made by `parse`. Throws anything the constructor
  /// throws.
  std::function<std::unique_ptr<PluginObject>(const ParsedOptions& options)> create;
};

/// Fixed-layout header exported by every plugin (never reorder or change these fields).
struct PluginHeader {
  std::uint32_t magic;
  std::uint32_t api_version;
  const char* kind;
  const char* name;
  const char* description;
  const char* fingerprint;
  const PluginInfo& (*info)();
};

/// Name of the exported alias the loader looks for.
inline constexpr const char* kPluginAliasName = "mops_plugin";

/// Build fingerprint of the code including this header: mops version, compiler, language standard
/// and library ABI. Host and plugin must agree on it.
#define MOPS_DETAIL_STR2(x) #x
#define MOPS_DETAIL_STR(x) MOPS_DETAIL_STR2(x)
#if defined(__clang__)
#define MOPS_DETAIL_COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define MOPS_DETAIL_COMPILER "gcc " __VERSION__
#else
#define MOPS_DETAIL_COMPILER "unknown compiler"
#endif
#define MOPS_BUILD_FINGERPRINT                                              \
  "mops " MOPS_VERSION_STRING "; " MOPS_DETAIL_COMPILER "; c++ " MOPS_DETAIL_STR( \
      __cplusplus) "; cxx11abi " MOPS_DETAIL_STR(_GLIBCXX_USE_CXX11_ABI)

/// The fingerprint the host was built with.
std::string_view HostFingerprint();

template <class Interface>
struct PluginKindOf;

namespace detail {

template <class Interface, class Impl, class Options>
PluginInfo MakePluginInfo(const char* name, const char* description, const char* environment) {
  static_assert(std::is_base_of_v<Interface, Impl>, "the plugin class must derive from its interface");
  static_assert(std::is_constructible_v<Impl, const Options&>,
                "the plugin class needs a constructor taking its options struct");
  PluginInfo info;
  info.kind = PluginKindOf<Interface>::value;
  info.name = name;
  info.description = description;
  info.environment = environment;
  info.schema = &SchemaOf<Options>();
  info.parse = [](const ConfigNode* node, const OptionsContext& ctx) {
    auto options = std::make_shared<const Options>(ParseOptions<Options>(node, ctx));
    ConfigNode resolved = OptionsToNode(*options);
    return ParsedOptions{std::move(options), std::move(resolved)};
  };
  info.create = [](const ParsedOptions& options) -> std::unique_ptr<PluginObject> {
    return std::make_unique<Impl>(*static_cast<const Options*>(options.value.get()));
  };
  return info;
}

}  // namespace detail
}  // namespace mops

#define MOPS_DETAIL_PLUGIN(INTERFACE, NAME, DESCRIPTION, ENVIRONMENT, IMPL, OPTIONS)           \
  namespace {                                                                                  \
  const ::mops::PluginInfo& MopsPluginInfo() {                                                 \
    static const ::mops::PluginInfo info =                                                     \
        ::mops::detail::MakePluginInfo<INTERFACE, IMPL, OPTIONS>(NAME, DESCRIPTION, ENVIRONMENT); \
    return info;                                                                               \
  }                                                                                            \
  const ::mops::PluginHeader* MopsPluginHeader() {                                             \
    static const ::mops::PluginHeader header{                                                  \
        ::mops::kPluginMagic,                                                                  \
        ::mops::kPluginApiVersion,                                                             \
        ::mops::PluginKindName(::mops::PluginKindOf<INTERFACE>::value).data(),                 \
        NAME,                                                                                  \
        DESCRIPTION,                                                                           \
        MOPS_BUILD_FINGERPRINT,                                                                \
        &MopsPluginInfo};                                                                      \
    return &header;                                                                            \
  }                                                                                            \
  }                                                                                            \
  BOOST_DLL_ALIAS(MopsPluginHeader, mops_plugin)

/// Registers the plugin of this shared object (exactly one per shared object).
#define MOPS_PLUGIN(INTERFACE, NAME, DESCRIPTION, IMPL, OPTIONS) \
  MOPS_DETAIL_PLUGIN(INTERFACE, NAME, DESCRIPTION, "", IMPL, OPTIONS)

/// Registers a task plugin belonging to environment ENVIRONMENT.
#define MOPS_TASK_PLUGIN(ENVIRONMENT, NAME, DESCRIPTION, IMPL, OPTIONS) \
  MOPS_DETAIL_PLUGIN(::mops::Task, NAME, DESCRIPTION, ENVIRONMENT, IMPL, OPTIONS)
