#include <gtest/gtest.h>

#include "mops/error.hpp"
#include "mops/program.hpp"
#include "mops/prompt.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
const fs::path kSquare = fs::path(MOPS_SOURCE_DIR) / "tests/fixtures/prompts/square";

TEST(Prompt, AssemblesEveryMethod) {
  const PromptTemplates t = PromptTemplates::Load(kSquare);
  EXPECT_EQ(t.Styles(), (std::vector<std::string>{"cap", "mops", "proc3s"}));  // its role_<style>.txt files
  for (const std::string& method : t.Styles()) {
    const Conversation c = t.Initial(method, "DrawState(frames=[])", "draw a star");
    ASSERT_EQ(c.size(), 4u) << method;  // system, one example pair, the user message
    EXPECT_EQ(c[0].role, "system");
    EXPECT_NE(c[0].content.find("whiteboard"), std::string::npos);
    EXPECT_NE(c[0].content.find("Action(\"draw_line\", [x0, y0, x1, y1])"), std::string::npos);
    EXPECT_EQ(c[1].role, "user");
    EXPECT_EQ(c[2].role, "assistant");
    EXPECT_EQ(c[3].role, "user");
    EXPECT_NE(c[3].content.find("draw a star"), std::string::npos);
  }
  EXPECT_EQ(t.Initial("mops", "S", "G")[3].content, "initial=S\nGoal: G");
  EXPECT_EQ(t.Initial("proc3s", "S", "G")[3].content, "State: S\nGoal: G");
  EXPECT_NE(t.Initial("mops", "S", "draw a star")[0].content.find("Keep every point inside the board. Goal: draw a star"),
            std::string::npos);
  EXPECT_THROW(t.Initial("mpos", "S", "G"), UsageError);
}

TEST(Prompt, EveryExampleIsCodeThatRuns) {
  const PromptTemplates t = PromptTemplates::Load(kSquare);
  for (const std::string& method : t.Styles()) {
    for (const auto& example : t.Examples(method)) {
      const auto code = ExtractCode(example.assistant);
      ASSERT_TRUE(code.has_value()) << method;
      ProgramSpec spec;
      spec.code = *code;
      spec.state.class_name = "DrawState";
      spec.skills = {"draw_line"};
      Program::LoadResult r = Program::Load(spec);
      ASSERT_FALSE(r.error) << method << ": " << r.error.message;
      ProgramParameters p;
      ParamPassing passing = ParamPassing::kNone;
      if (method == "mops") {
        p = r.program->InitialGuess();
        passing = ParamPassing::kPositional;
      } else if (method == "proc3s") {
        p = r.program->Domain();
        passing = ParamPassing::kKeyword;
      }
      ASSERT_FALSE(p.error) << method << ": " << p.error.message;
      const PlanResult plan = r.program->Plan(p.x0, passing);
      ASSERT_FALSE(plan.error) << method << ": " << plan.error.message;
      EXPECT_EQ(plan.actions.size(), 4u) << method;
    }
  }
}

TEST(Prompt, FeedbackCarriesTheBestAttempt) {
  const PromptTemplates t = PromptTemplates::Load(kSquare);
  FeedbackInfo info;
  info.attempt = 1;
  info.best_params = R"({"size": 0.21})";
  info.cost = 3.25;
  info.target = 0.02;
  info.cost_terms = "angle 3.25";
  info.final_state = "DrawState(frames=[])";
  info.images.push_back(ImageContent{"image/png", "AAAA"});
  const ChatMessage m = t.Feedback(info);
  EXPECT_EQ(m.role, "user");
  for (const char* part : {"Attempt 1", R"({"size": 0.21})", "3.25", "0.02", "angle 3.25", "DrawState(frames=[])"}) {
    EXPECT_NE(m.content.find(part), std::string::npos) << part << "\n" << m.content;
  }
  EXPECT_EQ(m.images.size(), 1u);
  const ChatMessage e = t.ErrorFeedback(2, "SyntaxError at program line 3");
  EXPECT_NE(e.content.find("SyntaxError at program line 3"), std::string::npos);
}

TEST(Prompt, TemplateErrorsNameTheFile) {
  testing::TempDir dir;
  for (const char* f : {"header.txt", "skills.txt"}) dir.Write(f, "text\n");
  try {
    PromptTemplates::Load(dir.path());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no prompt style: the directory needs a role_<style>.txt"), std::string::npos)
        << e.what();
  }
  for (const char* f : {"role_mops.txt", "role_proc3s.txt"}) dir.Write(f, "text\n");
  try {
    PromptTemplates::Load(dir.path()).Initial("cap", "S", "G");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown prompt style 'cap'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("role_<style>.txt for: mops, proc3s"), std::string::npos) << e.what();
  }
  dir.Write("role_cap.txt", "line one\nthe goal is {{gaol}}\n");
  try {
    PromptTemplates::Load(dir.path());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("role_cap.txt:2: unknown placeholder {{gaol}}. Did you mean 'goal'?"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mops
