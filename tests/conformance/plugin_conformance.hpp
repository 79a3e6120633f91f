// The part of the conformance suite every plugin of every kind must pass: documented options,
// valid defaults, strict parsing, and a plugin that constructs from its defaults.
// Each tests/conformance/<kind>/ suite instantiates it with MOPS_GENERIC_CONFORMANCE.
#pragma once

#include <gtest/gtest.h>

#include "mops/error.hpp"
#include "mops/registry.hpp"
#include "test_support.hpp"

namespace mops::testing {

inline void CheckSchemaDocumented(PluginKind kind, const std::string& name) {
  const PluginEntry& e = BuiltinRegistry().Find(kind, name);
  EXPECT_FALSE(e.info->description.empty());
  for (const OptionSpec& f : e.info->schema->fields) {
    EXPECT_FALSE(f.description.empty()) << "option '" << f.name << "' has no description";
    EXPECT_TRUE(f.required || f.type == OptionType::kSection || !f.default_text.empty()) << f.name;
  }
  if (kind == PluginKind::kTask) {
    EXPECT_FALSE(e.info->environment.empty()) << "a task must name its environment";
  }
}

inline bool HasRequired(const OptionsSchema& schema) {
  for (const OptionSpec& f : schema.fields) {
    if (f.required) return true;
  }
  return false;
}

inline void CheckDefaultsValid(PluginKind kind, const std::string& name) {
  const PluginEntry& e = BuiltinRegistry().Find(kind, name);
  if (HasRequired(*e.info->schema)) GTEST_SKIP() << "the plugin has required options";
  const OptionsContext ctx{"options", std::string(PluginKindName(kind)) + "/" + name, {}};
  const ConfigNode resolved = e.info->resolve(nullptr, ctx);
  // The defaults, written out and read back, are accepted and unchanged.
  EXPECT_EQ(ToYaml(e.info->resolve(&resolved, ctx)), ToYaml(resolved));
  for (const OptionSpec& f : e.info->schema->fields) EXPECT_NE(resolved.Find(f.name), nullptr) << f.name;
}

inline void CheckRejectsUnknownOption(PluginKind kind, const std::string& name) {
  const PluginEntry& e = BuiltinRegistry().Find(kind, name);
  const ConfigNode options = ParseYaml("definitely_not_an_option: 1\n", "conformance.yaml");
  try {
    e.info->resolve(&options, OptionsContext{"options", name, {}});
    FAIL() << "an unknown option was accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("conformance.yaml:1:1: unknown key 'definitely_not_an_option'"),
              std::string::npos)
        << error.what();
  }
}

template <class Interface>
void CheckConstructsFromDefaults(const std::string& name) {
  const PluginEntry& e = BuiltinRegistry().Find(PluginKindOf<Interface>::value, name);
  if (HasRequired(*e.info->schema)) GTEST_SKIP() << "the plugin has required options";
  PluginPtr<Interface> object = BuiltinRegistry().Create<Interface>(name, nullptr, OptionsContext{});
  EXPECT_NE(object, nullptr);
}

}  // namespace mops::testing

#define MOPS_GENERIC_CONFORMANCE(SUITE, INTERFACE)                                                        \
  class SUITE : public ::testing::TestWithParam<std::string> {};                                          \
  TEST_P(SUITE, SchemaIsDocumented) {                                                                     \
    ::mops::testing::CheckSchemaDocumented(::mops::PluginKindOf<INTERFACE>::value, GetParam());           \
  }                                                                                                       \
  TEST_P(SUITE, DefaultsAreValid) {                                                                       \
    ::mops::testing::CheckDefaultsValid(::mops::PluginKindOf<INTERFACE>::value, GetParam());              \
  }                                                                                                       \
  TEST_P(SUITE, RejectsUnknownOption) {                                                                   \
    ::mops::testing::CheckRejectsUnknownOption(::mops::PluginKindOf<INTERFACE>::value, GetParam());       \
  }                                                                                                       \
  TEST_P(SUITE, ConstructsFromDefaults) { ::mops::testing::CheckConstructsFromDefaults<INTERFACE>(GetParam()); } \
  GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SUITE);                                                   \
  INSTANTIATE_TEST_SUITE_P(                                                                               \
      Builtin, SUITE,                                                                                     \
      ::testing::ValuesIn(::mops::testing::BuiltinRegistry().Names(::mops::PluginKindOf<INTERFACE>::value)), \
      [](const ::testing::TestParamInfo<std::string>& info) { return info.param; })
