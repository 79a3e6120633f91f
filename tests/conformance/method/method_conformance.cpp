// Conformance suite of the method plugins: the generic checks, and what every method must say of
// itself (the plugin kinds it needs, which validation requires).
#include <algorithm>

#include "mops/method.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(MethodConformance, Method);

class MethodNeeds : public ::testing::TestWithParam<std::string> {};

TEST_P(MethodNeeds, NamesOtherKindsOnceEach) {
  const PluginPtr<Method> method = testing::BuiltinRegistry().Create<Method>(GetParam(), nullptr, OptionsContext{});
  std::vector<PluginKind> needs = method->Needs();
  EXPECT_FALSE(needs.empty());
  EXPECT_EQ(std::count(needs.begin(), needs.end(), PluginKind::kMethod), 0);
  std::sort(needs.begin(), needs.end());
  EXPECT_EQ(std::adjacent_find(needs.begin(), needs.end()), needs.end()) << "a kind is named twice";
}

INSTANTIATE_TEST_SUITE_P(Builtin, MethodNeeds,
                         ::testing::ValuesIn(testing::BuiltinRegistry().Names(PluginKind::kMethod)),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(Methods, ThePapersMethodsAndTheTestFunctionRunnerAreBuiltIn) {
  EXPECT_EQ(testing::BuiltinRegistry().Names(PluginKind::kMethod),
            (std::vector<std::string>{"bbo", "cap", "mops", "proc3s"}));
}

}  // namespace
}  // namespace mops
