// libFuzzer harness: configs and overrides. The input's first line is an override
// (key.path=value), the rest a YAML document read as an experiment's settings and as a plugin's
// options of every type.
#include <cstdint>
#include <string>

#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/options.hpp"

namespace {

struct Sample {
  double real = 1;
  int count = 2;
  bool flag = false;
  std::string text = "t";
  std::vector<double> reals;
  std::vector<std::string> texts;
  std::optional<double> maybe;
  enum class Mode { kA, kB } mode = Mode::kA;
  mops::RunSettings run;
  static void Declare(mops::OptionsDeclaration<Sample>& d) {
    d.Add("real", &Sample::real, "r").Above(0);
    d.Add("count", &Sample::count, "c").InRange(0, 10);
    d.Add("flag", &Sample::flag, "f");
    d.Add("text", &Sample::text, "t");
    d.Add("reals", &Sample::reals, "rs");
    d.Add("texts", &Sample::texts, "ts");
    d.Add("maybe", &Sample::maybe, "m");
    d.Add("mode", &Sample::mode, {{"a", Mode::kA}, {"b", Mode::kB}}, "mode");
    d.Add("run", &Sample::run, "run");
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  try {
    (void)mops::ParseOverride(input.substr(0, newline));
  } catch (const mops::ConfigError&) {
  }
  if (newline == std::string::npos) return 0;
  try {
    const mops::ConfigNode node = mops::ParseYaml(input.substr(newline + 1), "fuzz.yaml");
    (void)mops::ToYaml(node);
    try {
      (void)mops::ParseOptions<Sample>(&node, mops::OptionsContext{"x", "fuzz/x", {}});
    } catch (const mops::ConfigError&) {
    }
    try {
      (void)mops::ParseOptions<mops::ExperimentSettings>(&node, mops::OptionsContext{"", "", {}},
                                                         mops::ConfigGroups());
    } catch (const mops::ConfigError&) {
    }
  } catch (const mops::ConfigError&) {
  }
  return 0;
}
