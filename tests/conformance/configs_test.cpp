// Every file under configs/ validates: presets against their plugin, experiments and sweeps whole.
#include <gtest/gtest.h>

#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using testing::BuiltinRegistry;

std::vector<std::string> ConfigFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(MOPS_SOURCE_DIR) / "configs")) {
    if (e.path().extension() == ".yaml") files.push_back(fs::relative(e.path(), MOPS_SOURCE_DIR).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class ShippedConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedConfig, Validates) {
  const fs::path file = fs::path(MOPS_SOURCE_DIR) / GetParam();
  const std::string group = file.parent_path().filename().string();
  try {
    const ConfigNode root = LoadYamlFile(file);
    if (IsSweepFile(root)) {
      EXPECT_FALSE(ValidateSweep(LoadSweep(file), {}, BuiltinRegistry()).empty());
    } else if (KindOfGroup(group)) {
      const ConfigNode* plugin = root.Find("plugin");
      ASSERT_NE(plugin, nullptr) << "a preset names its plugin";
      for (const auto& entry : root.entries()) {
        EXPECT_TRUE(entry.key == "plugin" || entry.key == "options" || entry.key == "description") << entry.key;
      }
      const PluginEntry& e = BuiltinRegistry().Find(*KindOfGroup(group), plugin->scalar());
      e.info->parse(root.Find("options"), OptionsContext{group + ".options", group + "/" + plugin->scalar(), {}});
    } else {
      ValidateExperiment(ComposeExperiment(file, {}), BuiltinRegistry());
    }
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, ShippedConfig, ::testing::ValuesIn(ConfigFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace mops
