#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mops/options.hpp"
#include "mops/suggest.hpp"

namespace mops {
namespace {

struct Inner {
  int depth = 2;
  static void Declare(OptionsDeclaration<Inner>& d) { d.Add("depth", &Inner::depth, "Depth.").InRange(1, 5); }
};

struct Sample {
  double sigma0 = 0.1;
  int popsize = 0;
  bool active = true;
  enum class Mode { kFast, kExact } mode = Mode::kFast;
  std::vector<double> weights = {1, 2};
  std::optional<double> target;
  std::string path;
  Inner inner;
  static void Declare(OptionsDeclaration<Sample>& d) {
    d.Add("sigma0", &Sample::sigma0, "Step size.").Above(0);
    d.Add("popsize", &Sample::popsize, "Population.").AtLeast(0);
    d.Add("active", &Sample::active, "Active update.");
    d.Add("mode", &Sample::mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}}, "Mode.");
    d.Add("weights", &Sample::weights, "Weights.").AtLeast(0);
    d.Add("target", &Sample::target, "Target or null.");
    d.Add("path", &Sample::path, "A required path.").Required();
    d.Add("inner", &Sample::inner, "A section.");
  }
  void Validate(OptionChecks& checks) const {
    if (popsize == 1) checks.Fail("popsize", "popsize 1 cannot recombine; use 0 or at least 2");
  }
};

Sample Parse(const std::string& yaml) {
  const ConfigNode node = ParseYaml(yaml, "opts.yaml");
  return ParseOptions<Sample>(&node, OptionsContext{"optimizer.options", "optimizer/sample", {}});
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Options, ParsesEveryTypeAndKeepsDefaults) {
  const Sample s = Parse("path: /tmp/x\nsigma0: 0.5\nmode: exact\nweights: [3, 4.5]\ntarget: 1e-8\ninner: {depth: 4}\n");
  EXPECT_DOUBLE_EQ(s.sigma0, 0.5);
  EXPECT_EQ(s.popsize, 0);
  EXPECT_TRUE(s.active);
  EXPECT_EQ(s.mode, Sample::Mode::kExact);
  EXPECT_EQ(OptionsToNode(s).Find("mode")->scalar(), "exact");  // recorded by name
  EXPECT_EQ(s.weights, (std::vector<double>{3, 4.5}));
  ASSERT_TRUE(s.target.has_value());
  EXPECT_DOUBLE_EQ(*s.target, 1e-8);
  EXPECT_EQ(s.path, "/tmp/x");
  EXPECT_EQ(s.inner.depth, 4);
}

struct Files {
  std::filesystem::path data;
  static void Declare(OptionsDeclaration<Files>& d) { d.Add("data", &Files::data, "A file.").MustExist(); }
};

// A path that must exist is checked when the config is read (so `mops validate` and a sweep's
// validation catch it before any run), relative to the file it is written in.
TEST(Options, MustExistPathIsCheckedRelativeToItsFile) {
  const std::filesystem::path here = std::filesystem::temp_directory_path() / "mops_options_test";
  std::filesystem::create_directories(here);
  { std::ofstream(here / "present.txt") << "x"; }
  { std::ofstream(here / "opts.yaml") << "data: present.txt\n"; }
  const ConfigNode good = LoadYamlFile(here / "opts.yaml");
  EXPECT_EQ(ParseOptions<Files>(&good, OptionsContext{"llm.options", "llm/x", {}}).data, here / "present.txt");
  { std::ofstream(here / "bad.yaml") << "data: absent.txt\n"; }
  const ConfigNode bad = LoadYamlFile(here / "bad.yaml");
  try {
    ParseOptions<Files>(&bad, OptionsContext{"llm.options", "llm/x", {}});
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:1:7: 'llm.options.data' (llm/x): 'absent.txt' does not exist "
                                         "(resolved to " + (here / "absent.txt").string() + ")"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(here);
}

TEST(Options, UnknownKeySuggestsClosestAndNamesLocation) {
  const std::string m = ErrorOf("path: p\nsigma: 0.5\n");
  EXPECT_NE(m.find("opts.yaml:2:1"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key 'sigma'"), std::string::npos) << m;
  EXPECT_NE(m.find("Did you mean 'sigma0'?"), std::string::npos) << m;
  EXPECT_NE(m.find("optimizer/sample"), std::string::npos) << m;
}

TEST(Options, WrongTypeNamesKeyAndLocation) {
  const std::string m = ErrorOf("path: p\npopsize: lots\n");
  EXPECT_NE(m.find("opts.yaml:2:10"), std::string::npos) << m;
  EXPECT_NE(m.find("'optimizer.options.popsize'"), std::string::npos) << m;
  EXPECT_NE(m.find("expected an integer"), std::string::npos) << m;
  EXPECT_NE(ErrorOf("path: p\nactive: maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(ErrorOf("path: p\nweights: 3\n").find("expected a list"), std::string::npos);
  EXPECT_NE(ErrorOf("path: p\nsigma0: '0.5'\n").find("(quoted)"), std::string::npos);
  EXPECT_NE(ErrorOf("path: p\npopsize: 2.5\n").find("expected an integer"), std::string::npos);
}

TEST(Options, OutOfRangeShowsAllowedRange) {
  const std::string m = ErrorOf("path: p\nsigma0: -1\n");
  EXPECT_NE(m.find("out of range; allowed: (0, inf)"), std::string::npos) << m;
  EXPECT_NE(ErrorOf("path: p\ninner: {depth: 9}\n").find("'optimizer.options.inner.depth'"), std::string::npos);
  EXPECT_NE(ErrorOf("path: p\nweights: [1, -2]\n").find("out of range"), std::string::npos);
  const std::string choice = ErrorOf("path: p\nmode: exakt\n");
  EXPECT_NE(choice.find("allowed: fast, exact"), std::string::npos) << choice;
  EXPECT_NE(choice.find("Did you mean 'exact'?"), std::string::npos) << choice;
}

TEST(Options, MissingRequiredKeyIsReported) {
  const std::string m = ErrorOf("sigma0: 1\n");
  EXPECT_NE(m.find("missing required key 'optimizer.options.path'"), std::string::npos) << m;
  EXPECT_NE(m.find("opts.yaml:1:1"), std::string::npos) << m;
}

TEST(Options, ReportsEveryProblemAtOnce) {
  try {
    Parse("sigma0: -1\nmode: slow\nbogus: 1\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().size(), 4u) << e.what();  // range, choice, unknown key, missing path
  }
}

TEST(Options, CrossFieldValidation) {
  const std::string m = ErrorOf("path: p\npopsize: 1\n");
  EXPECT_NE(m.find("opts.yaml:2:10"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot recombine"), std::string::npos) << m;
}

TEST(Options, SchemaAndResolvedNode) {
  const OptionsSchema& schema = SchemaOf<Sample>();
  ASSERT_EQ(schema.fields.size(), 8u);
  EXPECT_EQ(schema.Find("sigma0")->default_text, "0.1");
  EXPECT_EQ(schema.Find("sigma0")->RangeText(), "(0, inf)");
  EXPECT_EQ(schema.Find("weights")->TypeText(), "list of double");
  EXPECT_EQ(schema.Find("target")->default_text, "null");
  EXPECT_TRUE(schema.Find("path")->required);
  EXPECT_EQ(schema.Find("inner")->type, OptionType::kSection);
  ASSERT_TRUE(schema.Find("inner")->section);
  EXPECT_EQ(schema.Find("inner")->section->Find("depth")->RangeText(), "[1, 5]");

  const Sample s = Parse("path: p\n");
  const ConfigNode node = OptionsToNode(s);
  const Sample again = ParseOptions<Sample>(&node, OptionsContext{});
  EXPECT_DOUBLE_EQ(again.sigma0, s.sigma0);
  EXPECT_EQ(again.weights, s.weights);
  EXPECT_EQ(again.inner.depth, 2);
}

TEST(Suggest, ClosestMatch) {
  EXPECT_EQ(ClosestMatch("sigam0", {"sigma0", "popsize"}), "sigma0");
  EXPECT_EQ(ClosestMatch("cmaez", {"cmaes", "hill_climbing"}), "cmaes");
  EXPECT_EQ(ClosestMatch("zzzzzz", {"cmaes", "hill_climbing"}), "");
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

TEST(Options, NonFiniteNumbersAreRefused) {
  struct One {
    double sigma0 = 1;
    std::vector<double> weights;
    static void Declare(OptionsDeclaration<One>& d) {
      d.Add("sigma0", &One::sigma0, "Step.");
      d.Add("weights", &One::weights, "Weights.");
    }
  };
  for (const char* text : {"sigma0: .inf", "sigma0: -.inf", "sigma0: .nan", "weights: [1, .inf]"}) {
    const ConfigNode node = ParseYaml(text, "x.yaml");
    try {
      ParseOptions<One>(&node, OptionsContext{"o", "t/o", {}});
      FAIL() << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(text).find("nan") != std::string::npos ? "expected a number" : "expected a finite number"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mops
