#include "mops/prompt.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "mops/error.hpp"
#include "mops/run_record.hpp"
#include "mops/suggest.hpp"

namespace mops {
namespace fs = std::filesystem;

namespace {

// Defaults in our own words, used when an environment ships no file of that name.
constexpr const char* kDefaultUser = "initial={{state}}\nGoal: {{goal}}";
constexpr const char* kDefaultFeedback =
    "Attempt {{attempt}} did not reach the target.\n"
    "Best parameters found: {{best_params}}\n"
    "Their cost: {{cost}} (target: at most {{target}}); cost terms: {{cost_terms}}\n"
    "Final state: {{final_state}}\n"
    "Problems seen while optimising: {{errors}}\n"
    "Revise the program so that it can reach the target. Reply with the complete program.";
constexpr const char* kDefaultErrorFeedback =
    "Attempt {{attempt}}: the program could not be used.\n{{error}}\n"
    "Fix the program and reply with the complete corrected program.";

std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

std::string RenderTemplate(const std::string& text, const std::map<std::string, std::string>& values,
                           const std::string& source) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = text.find("{{", pos);
    if (open == std::string::npos) {
      out.append(text, pos, std::string::npos);
      return out;
    }
    const std::size_t close = text.find("}}", open + 2);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(open), '\n'));
    if (close == std::string::npos) throw ConfigError(SourceLocation{source, line, 0}, "unclosed placeholder '{{'");
    const std::string name = text.substr(open + 2, close - open - 2);
    const auto it = values.find(name);
    if (it == values.end()) {
      std::vector<std::string> names;
      for (const auto& [k, v] : values) names.push_back(k);
      throw ConfigError(SourceLocation{source, line, 0}, "unknown placeholder {{" + name + "}}." +
                                                             DidYouMean(name, names) + " Known here: " + JoinNames(names));
    }
    out.append(text, pos, open - pos);
    out += it->second;
    pos = close + 2;
  }
}

PromptTemplates PromptTemplates::Load(const fs::path& directory) {
  PromptTemplates t;
  t.directory_ = directory;
  if (!fs::is_directory(directory)) {
    throw ConfigError(SourceLocation{directory.string(), 0, 0}, "prompt template directory not found");
  }
  auto read = [&](const std::string& stem, bool required) -> bool {
    const fs::path p = directory / (stem + ".txt");
    if (!fs::is_regular_file(p)) {
      if (required) throw ConfigError(SourceLocation{p.string(), 0, 0}, "missing prompt template (required)");
      return false;
    }
    std::string text = ReadFile(p);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    t.text_[stem] = text;
    return true;
  };
  read("header", true);
  read("skills", true);
  // The prompt styles are the role files the environment ships (role_mops.txt, …).
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(directory, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 9 && name.rfind("role_", 0) == 0 && e.path().extension() == ".txt") {
      t.styles_.push_back(e.path().stem().string().substr(5));
    }
  }
  std::sort(t.styles_.begin(), t.styles_.end());
  if (t.styles_.empty()) {
    throw ConfigError(SourceLocation{directory.string(), 0, 0},
                      "no prompt style: the directory needs a role_<style>.txt per method style (role_mops.txt, …)");
  }
  for (const std::string& m : t.styles_) {
    read("role_" + m, true);
    read("rules_" + m, false);
    if (!read("user_" + m, false)) t.text_["user_" + m] = kDefaultUser;
    const fs::path examples = directory / ("examples_" + m + ".yaml");
    if (fs::is_regular_file(examples)) {
      const ConfigNode root = LoadYamlFile(examples);
      if (!root.IsSequence()) throw ConfigError(root.location(), "examples must be a list of {user: …, assistant: …}");
      for (const ConfigNode& e : root.items()) {
        const ConfigNode* user = e.IsMap() ? e.Find("user") : nullptr;
        const ConfigNode* assistant = e.IsMap() ? e.Find("assistant") : nullptr;
        if (user == nullptr || assistant == nullptr || !user->IsScalar() || !assistant->IsScalar()) {
          throw ConfigError(e.location(), "an example needs 'user' and 'assistant' texts");
        }
        t.examples_[m].push_back(Example{user->scalar(), assistant->scalar()});
      }
    }
  }
  if (!read("feedback", false)) t.text_["feedback"] = kDefaultFeedback;
  if (!read("error_feedback", false)) t.text_["error_feedback"] = kDefaultErrorFeedback;
  // Check every placeholder now, not in the middle of a run.
  const std::map<std::string, std::string> initial = {{"state", ""}, {"goal", ""}};
  const std::map<std::string, std::string> feedback = {{"attempt", ""}, {"best_params", ""}, {"cost", ""},
                                                       {"target", ""},  {"cost_terms", ""},  {"final_state", ""},
                                                       {"errors", ""}};
  for (const auto& [stem, text] : t.text_) {
    const std::string source = (directory / (stem + ".txt")).string();
    if (stem == "feedback") {
      RenderTemplate(text, feedback, source);
    } else if (stem == "error_feedback") {
      RenderTemplate(text, {{"attempt", ""}, {"error", ""}}, source);
    } else {
      RenderTemplate(text, initial, source);
    }
  }
  return t;
}

const std::vector<PromptTemplates::Example>& PromptTemplates::Examples(const std::string& method) const {
  static const std::vector<Example> none;
  const auto it = examples_.find(method);
  return it == examples_.end() ? none : it->second;
}

Conversation PromptTemplates::Initial(const std::string& method, const std::string& state_text,
                                      const std::string& goal) const {
  if (std::find(styles_.begin(), styles_.end(), method) == styles_.end()) {
    throw UsageError("unknown prompt style '" + method + "' for " + directory_.string() + " (it has role_<style>.txt for: " +
                     JoinNames(styles_) + ")");
  }
  const std::map<std::string, std::string> values = {{"state", state_text}, {"goal", goal}};
  auto part = [&](const std::string& stem) {
    const auto it = text_.find(stem);
    return it == text_.end() ? std::string() : RenderTemplate(it->second, values, (directory_ / stem).string());
  };
  std::string system = part("header") + "\n\n" + part("skills") + "\n\n" + part("role_" + method);
  const std::string rules = part("rules_" + method);
  if (!rules.empty()) system += "\n\n" + rules;
  Conversation c = {{"system", system, {}}};
  for (const Example& e : Examples(method)) {
    c.push_back({"user", e.user, {}});
    c.push_back({"assistant", e.assistant, {}});
  }
  c.push_back({"user", part("user_" + method), {}});
  return c;
}

ChatMessage PromptTemplates::Feedback(const FeedbackInfo& info) const {
  const std::map<std::string, std::string> values = {
      {"attempt", std::to_string(info.attempt)}, {"best_params", info.best_params}, {"cost", Number(info.cost)},
      {"target", Number(info.target)},           {"cost_terms", info.cost_terms.empty() ? "(none)" : info.cost_terms},
      {"final_state", info.final_state},         {"errors", info.errors.empty() ? "none" : info.errors}};
  return {"user", RenderTemplate(text_.at("feedback"), values, (directory_ / "feedback.txt").string()), info.images};
}

ChatMessage PromptTemplates::ErrorFeedback(int attempt, const std::string& error) const {
  return {"user",
          RenderTemplate(text_.at("error_feedback"), {{"attempt", std::to_string(attempt)}, {"error", error}},
                         (directory_ / "error_feedback.txt").string()),
          {}};
}

}  // namespace mops
