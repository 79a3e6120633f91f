// The part of the conformance suite every plugin of every kind must pass. The checks themselves
// live in the framework (mops/conformance.hpp) so that `mops check` runs the very same ones on an
// out-of-tree plugin; here each becomes one GoogleTest case per built-in plugin.
// Each tests/conformance/<kind>/ suite instantiates it with MOPS_GENERIC_CONFORMANCE.
#pragma once

#include <gtest/gtest.h>

#include "mops/conformance.hpp"
#include "mops/registry.hpp"
#include "test_support.hpp"

namespace mops::testing {

/// Runs the framework's checks on (kind, name) and reports the one called `check`.
inline void ExpectConformance(PluginKind kind, const std::string& name, const std::string& check) {
  for (const ConformanceCheck& c : CheckConformance(BuiltinRegistry(), kind, name)) {
    if (c.name != check) continue;
    if (c.outcome == ConformanceCheck::Outcome::kSkip) GTEST_SKIP() << c.detail;
    EXPECT_EQ(c.outcome, ConformanceCheck::Outcome::kPass) << c.what << ": " << c.detail;
    return;
  }
  ADD_FAILURE() << "no conformance check called '" << check << "' for this kind";
}

}  // namespace mops::testing

#define MOPS_DETAIL_CONFORMANCE_CASE(SUITE, INTERFACE, CASE, CHECK)                                 \
  TEST_P(SUITE, CASE) {                                                                             \
    ::mops::testing::ExpectConformance(::mops::PluginKindOf<INTERFACE>::value, GetParam(), CHECK); \
  }

#define MOPS_GENERIC_CONFORMANCE(SUITE, INTERFACE)                                                        \
  class SUITE : public ::testing::TestWithParam<std::string> {};                                          \
  MOPS_DETAIL_CONFORMANCE_CASE(SUITE, INTERFACE, SchemaIsDocumented, "schema_documented")                 \
  MOPS_DETAIL_CONFORMANCE_CASE(SUITE, INTERFACE, DefaultsAreValid, "defaults_valid")                      \
  MOPS_DETAIL_CONFORMANCE_CASE(SUITE, INTERFACE, RejectsUnknownOption, "rejects_unknown_option")          \
  MOPS_DETAIL_CONFORMANCE_CASE(SUITE, INTERFACE, ConstructsFromDefaults, "constructs_from_defaults")      \
  GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SUITE);                                                   \
  INSTANTIATE_TEST_SUITE_P(                                                                               \
      Builtin, SUITE,                                                                                     \
      ::testing::ValuesIn(::mops::testing::BuiltinRegistry().Names(::mops::PluginKindOf<INTERFACE>::value)), \
      [](const ::testing::TestParamInfo<std::string>& info) { return info.param; })
