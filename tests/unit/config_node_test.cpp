#include <gtest/gtest.h>

#include "mops/config_node.hpp"
#include "mops/error.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

TEST(ConfigNode, ParsesWithLocations) {
  const ConfigNode root = ParseYaml("a: 1\nb:\n  c: [x, 'y']\n  d: null\n", "f.yaml");
  ASSERT_TRUE(root.IsMap());
  const ConfigNode* a = root.Find("a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->scalar(), "1");
  EXPECT_EQ(a->location().ToString(), "f.yaml:1:4");
  const ConfigNode* c = root.Find("b")->Find("c");
  ASSERT_TRUE(c->IsSequence());
  EXPECT_FALSE(c->items()[0].quoted());
  EXPECT_TRUE(c->items()[1].quoted());
  EXPECT_EQ(c->items()[1].location().line, 3);
  EXPECT_TRUE(root.Find("b")->Find("d")->IsNull());
  EXPECT_EQ(root.FindEntry("b")->key_location.ToString(), "f.yaml:2:1");
}

TEST(ConfigNode, SyntaxErrorNamesLineAndColumn) {
  try {
    ParseYaml("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("YAML syntax error"), std::string::npos) << m;
    EXPECT_GT(e.diagnostics().front().where.line, 1);
  }
}

TEST(ConfigNode, DuplicateKeyIsAnError) {
  try {
    ParseYaml("seed: 1\nname: x\nseed: 2\n", "dup.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().front().where.ToString(), "dup.yaml:3:1");
    EXPECT_NE(std::string(e.what()).find("first given at dup.yaml:1:1"), std::string::npos) << e.what();
  }
}

TEST(ConfigNode, MergeIsDeepForMapsAndReplacesOtherwise) {
  ConfigNode base = ParseYaml("a: {x: 1, y: 2}\nl: [1, 2]\n", "base");
  base.MergeFrom(ParseYaml("a: {y: 3, z: 4}\nl: [9]\n", "delta"));
  EXPECT_EQ(base.Find("a")->Find("x")->scalar(), "1");
  EXPECT_EQ(base.Find("a")->Find("y")->scalar(), "3");
  EXPECT_EQ(base.Find("a")->Find("y")->location().file, "delta");
  EXPECT_EQ(base.Find("a")->Find("z")->scalar(), "4");
  EXPECT_EQ(base.Find("l")->items().size(), 1u);
}

TEST(ConfigNode, YamlRoundTrip) {
  const ConfigNode root = ParseYaml("name: \"007\"\nlist: [1, 2.5]\nnested: {k: v}\nempty: {}\n", "rt");
  const ConfigNode again = ParseYaml(ToYaml(root), "rt2");
  EXPECT_TRUE(again.Find("name")->quoted());
  EXPECT_EQ(again.Find("name")->scalar(), "007");
  EXPECT_EQ(again.Find("list")->items()[1].scalar(), "2.5");
  EXPECT_EQ(again.Find("nested")->Find("k")->scalar(), "v");
  EXPECT_TRUE(again.Find("empty")->IsMap());
  EXPECT_EQ(ToFlowYaml(*root.Find("list")), "[1, 2.5]");
}

TEST(ConfigNode, MissingFileIsAClearError) {
  try {
    LoadYamlFile("/nonexistent/dir/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.yaml: no such file"), std::string::npos) << e.what();
  }
  try {
    LoadYamlFile("/tmp");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp: is a directory, not a YAML file"), std::string::npos) << e.what();
  }
}

// Hostile YAML: aliases that expand exponentially ("billion laughs") and deep nesting are refused
// with the file and line, in bounded memory and time.
TEST(ConfigNode, AliasBombsAndDeepNestingAreRefused) {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'j'; ++c) {
    const char prev = static_cast<char>(c - 1);
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", *" : "*") + prev;
    bomb += "]\n";
  }
  try {
    ParseYaml(bomb, "bomb.yaml");
    FAIL() << "10^10 values were accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nested YAML aliases"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseYaml(std::string(100000, '[') + std::string(100000, ']'), "deep.yaml"), ConfigError);
  EXPECT_THROW(ParseYaml(std::string(300, '[') + std::string(300, ']'), "deep.yaml"), ConfigError);
}

}  // namespace
}  // namespace mops
