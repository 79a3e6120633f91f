// Prompt assembly from an environment's template directory, per prompt style (one per method kind
// of program: mops, proc3s, cap; a new method may bring its own style, or reuse one).
//
//   <dir>/header.txt            who the robot is and what the scene looks like (every method)
//   <dir>/skills.txt            the skills, with their exact signatures
//   <dir>/role_<method>.txt     what the program must define for this style (one file per style)
//   <dir>/rules_<method>.txt    further rules (optional)
//   <dir>/examples_<method>.yaml   in-context examples: a list of {user: …, assistant: …}
//   <dir>/user_<method>.txt     the first user message (default "initial={{state}}\nGoal: {{goal}}")
//   <dir>/feedback.txt          after an attempt (default written here); placeholders below
//   <dir>/error_feedback.txt    after a program error (default written here)
//
// Placeholders are {{name}}; an unknown name is an error naming the file and line (the reference's
// templating silently rendered missing parts as empty text).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mops/llm_backend.hpp"

namespace mops {

/// What a feedback message reports about the best evaluation of an attempt.
struct FeedbackInfo {
  int attempt = 0;              ///< 1-based
  std::string best_params;      ///< e.g. the program's parameter structure as JSON
  double cost = 0;
  double target = 0;
  std::string cost_terms;       ///< "connectivity 0.0, angle 21.2, …"
  std::string final_state;
  std::string errors;           ///< failures seen during the attempt ("" when none)
  std::vector<ImageContent> images;
};

class PromptTemplates {
 public:
  struct Example {
    std::string user;
    std::string assistant;
  };

  /// Reads the directory. Throws ConfigError naming a missing required file or a bad placeholder.
  static PromptTemplates Load(const std::filesystem::path& directory);

  const std::filesystem::path& directory() const { return directory_; }
  /// The prompt styles of the directory (its role_<style>.txt files), sorted.
  const std::vector<std::string>& Styles() const { return styles_; }
  const std::vector<Example>& Examples(const std::string& method) const;

  /// System message, the examples as user/assistant turns, then the user message with the state and
  /// the goal. Throws UsageError for a style the directory has no role file for.
  Conversation Initial(const std::string& method, const std::string& state_text, const std::string& goal) const;
  /// The message sent after an attempt that did not reach its target.
  ChatMessage Feedback(const FeedbackInfo& info) const;
  /// The message sent after the program failed (syntax error, exception, limit, …).
  ChatMessage ErrorFeedback(int attempt, const std::string& error) const;

 private:
  std::filesystem::path directory_;
  std::vector<std::string> styles_;
  std::map<std::string, std::string> text_;  // file stem -> text
  std::map<std::string, std::vector<Example>> examples_;
};

/// Replaces every {{name}} of `text` with values.at(name). Throws ConfigError naming `source` and
/// the line of an unknown placeholder.
std::string RenderTemplate(const std::string& text, const std::map<std::string, std::string>& values,
                           const std::string& source);

}  // namespace mops
