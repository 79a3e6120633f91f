// A deliberately broken copy of the triangle plugin: its header claims plugin API version 999, so
// the host refuses it with a message that says so (the loader test of .ci/run builds it with
// -DTRIANGLE_BROKEN_COPY=ON).
#include <mops/plugin.hpp>

namespace {
const mops::PluginInfo& Info() {
  static mops::PluginInfo info;
  return info;
}
const mops::PluginHeader* Header() {
  static const mops::PluginHeader header{mops::kPluginMagic, 999u, "task", "triangle", "a broken copy",
                                         MOPS_BUILD_FINGERPRINT, &Info};
  return &header;
}
}  // namespace

BOOST_DLL_ALIAS(Header, mops_plugin)
