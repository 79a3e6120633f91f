#include <gtest/gtest.h>

#include <fstream>

#include "mops/conformance.hpp"
#include "mops/error.hpp"
#include "mops/optimizer.hpp"
#include "mops/registry.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

fs::path Fixture(const std::string& name) { return fs::path(MOPS_FIXTURE_DIR) / name; }

std::string FindError(const PluginRegistry& r, PluginKind kind, const std::string& name) {
  try {
    r.Find(kind, name);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

bool Mapped(const fs::path& library) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find(library.string()) != std::string::npos) return true;
  }
  return false;
}

TEST(Loader, LoadsAWorkingPlugin) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("good")});
  ASSERT_EQ(r.plugins().size(), 1u);
  const PluginEntry& e = r.Find(PluginKind::kOptimizer, "fixture_good");
  EXPECT_EQ(e.info->description, "loader test fixture");
  EXPECT_EQ(e.fingerprint, HostFingerprint());
  EXPECT_EQ(e.info->schema->fields.size(), 3u);
}

TEST(Loader, FileWithoutAliasIsSkippedWithADebugNote) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("no_alias")});
  EXPECT_TRUE(r.plugins().empty());
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_EQ(r.problems()[0].severity, LoadProblem::Severity::kDebug);
  EXPECT_NE(r.problems()[0].message.find("not a mops plugin"), std::string::npos);
}

TEST(Loader, FileThatIsNotALibraryIsAWarningNotACrash) {
  TempDir dir;
  dir.Write("garbage.so", "this is not an ELF file");
  fs::copy_file(Fixture("good") / "fixture_good.so", dir.path() / "fixture_good.so");
  const PluginRegistry r = PluginRegistry::Scan({dir.path()});
  EXPECT_TRUE(r.Has(PluginKind::kOptimizer, "fixture_good"));
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_EQ(r.problems()[0].severity, LoadProblem::Severity::kWarning);
  EXPECT_NE(r.problems()[0].message.find("cannot be loaded as a shared library"), std::string::npos);
}

TEST(Loader, MissingDependencyNamesTheLibraryThatIsMissing) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("missing_dependency")});
  EXPECT_FALSE(r.Has(PluginKind::kOptimizer, "fixture_missing_dependency"));
  ASSERT_EQ(r.problems().size(), 1u);
  const std::string m = r.problems()[0].message;
  EXPECT_NE(m.find("libfixture_dependency.so: cannot open shared object file"), std::string::npos) << m;
  EXPECT_NE(m.find("run 'ldd "), std::string::npos) << m;
}

TEST(Loader, DuplicateNameNamesBothFiles) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("dup")});
  EXPECT_FALSE(r.Has(PluginKind::kOptimizer, "fixture_dup"));
  const std::string m = FindError(r, PluginKind::kOptimizer, "fixture_dup");
  EXPECT_NE(m.find("plugin optimizer/fixture_dup is provided by 2 files"), std::string::npos) << m;
  EXPECT_NE(m.find("fixture_dup_a.so"), std::string::npos) << m;
  EXPECT_NE(m.find("fixture_dup_b.so"), std::string::npos) << m;
}

TEST(Loader, WrongApiVersionIsRejectedWithTheReason) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("wrong_api"), Fixture("good")});
  EXPECT_FALSE(r.Has(PluginKind::kOptimizer, "fixture_wrong_api"));
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_EQ(r.problems()[0].severity, LoadProblem::Severity::kError);
  const std::string m = FindError(r, PluginKind::kOptimizer, "fixture_wrong_api");
  EXPECT_NE(m.find("unknown optimizer plugin 'fixture_wrong_api'"), std::string::npos) << m;
  EXPECT_NE(m.find("fixture_wrong_api.so provides it but was not loaded"), std::string::npos) << m;
  EXPECT_NE(m.find("built for plugin API version 999, but this mops has API version"), std::string::npos) << m;
  EXPECT_NE(m.find("Available optimizer plugins: fixture_good"), std::string::npos) << m;
}

TEST(Loader, ForeignFingerprintIsRejected) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("wrong_print")});
  const std::string m = FindError(r, PluginKind::kOptimizer, "fixture_wrong_print");
  EXPECT_NE(m.find("was built as 'mops 0.0.1 by another compiler' but the host is"), std::string::npos) << m;
}

TEST(Loader, ThrowingFactoryIsAClearErrorNamingTheFile) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("throwing_factory")});
  try {
    r.Create<Optimizer>("fixture_throwing", nullptr, OptionsContext{});
    FAIL();
  } catch (const PluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plugin optimizer/fixture_throwing"), std::string::npos) << m;
    EXPECT_NE(m.find("fixture_throwing_factory.so"), std::string::npos) << m;
    EXPECT_NE(m.find("failed to construct: fixture constructor refuses to work"), std::string::npos) << m;
  }
}

// The checks `mops check` runs: the good fixture passes them all; the throwing one fails exactly
// the construction check, with the constructor's message, and the others still run.
TEST(Conformance, GoodPassesAndThrowingFactoryFailsOnlyConstruction) {
  const PluginRegistry good = PluginRegistry::Scan({Fixture("good")});
  const std::vector<ConformanceCheck> passed = CheckConformance(good, PluginKind::kOptimizer, "fixture_good");
  ASSERT_EQ(passed.size(), 4u);
  for (const ConformanceCheck& c : passed) EXPECT_EQ(c.outcome, ConformanceCheck::Outcome::kPass) << c.name << c.detail;

  const PluginRegistry bad = PluginRegistry::Scan({Fixture("throwing_factory")});
  int failures = 0;
  for (const ConformanceCheck& c : CheckConformance(bad, PluginKind::kOptimizer, "fixture_throwing")) {
    if (c.outcome != ConformanceCheck::Outcome::kFail) continue;
    ++failures;
    EXPECT_EQ(c.name, "constructs_from_defaults");
    EXPECT_NE(c.detail.find("fixture constructor refuses to work"), std::string::npos) << c.detail;
  }
  EXPECT_EQ(failures, 1);
  EXPECT_THROW(CheckConformance(good, PluginKind::kOptimizer, "fixture_goo"), PluginError);
}

TEST(Loader, ThrowingInfoIsRecordedNotFatal) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("throwing_info")});
  EXPECT_TRUE(r.plugins().empty());
  const std::string m = FindError(r, PluginKind::kOptimizer, "fixture_throwing_info");
  EXPECT_NE(m.find("threw while describing itself: fixture info() refuses to describe itself"), std::string::npos) << m;
}

TEST(Loader, UnknownNameListsAvailableAndSuggests) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("good"), MOPS_BUILD_PLUGIN_DIR});
  const std::string m = FindError(r, PluginKind::kOptimizer, "fixture_godo");
  EXPECT_NE(m.find("Available optimizer plugins: cmaes, fixture_good, hill_climbing, random_search."), std::string::npos)
      << m;
  EXPECT_NE(m.find("Did you mean 'fixture_good'?"), std::string::npos) << m;
  EXPECT_NE(FindError(PluginRegistry::Scan({Fixture("good")}), PluginKind::kSolver, "aula").find("Available solver plugins: (none)"),
            std::string::npos);
}

TEST(Loader, BadOptionsAreConfigErrors) {
  const PluginRegistry r = PluginRegistry::Scan({Fixture("good")});
  const ConfigNode options = ParseYaml("step: -1\ncuont: 2\n", "o.yaml");
  try {
    r.Create<Optimizer>("fixture_good", &options, OptionsContext{"optimizer.options", "optimizer/fixture_good", {}});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u);
    EXPECT_NE(std::string(e.what()).find("Did you mean 'count'?"), std::string::npos) << e.what();
  }
}

TEST(Loader, ObjectKeepsItsLibraryLoaded) {
  const fs::path library = Fixture("lifetime") / "fixture_lifetime.so";
  ASSERT_FALSE(Mapped(library));
  PluginPtr<Optimizer> object;
  {
    const PluginRegistry r = PluginRegistry::Scan({Fixture("lifetime")});
    ASSERT_TRUE(Mapped(library));
    object = r.Create<Optimizer>("fixture_lifetime", nullptr, OptionsContext{});
  }
  // The registry is gone; the object still works because it holds its library.
  ASSERT_TRUE(Mapped(library));
  OptimizerProblem p;
  p.x0 = {1.0, 2.0};
  p.budget = 3;
  object->Initialize(p, Rng(1));
  EXPECT_EQ(object->Ask().front(), p.x0);
  object.reset();
  EXPECT_FALSE(Mapped(library));
}

TEST(Loader, MissingDirectoryIsAWarning) {
  const PluginRegistry r = PluginRegistry::Scan({"/nonexistent/plugins"});
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_EQ(r.problems()[0].severity, LoadProblem::Severity::kWarning);
}

}  // namespace
}  // namespace mops
