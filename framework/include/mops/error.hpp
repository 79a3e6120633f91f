// Exception types for misuse and bad configuration. Domain outcomes (an infeasible NLP, an LLM
// reply without code, a program that times out) are statuses in result structs, never these.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mops/config_node.hpp"

namespace mops {

/// Base of every exception mops throws on purpose. The message says what went wrong and what to do.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A problem with one place of a configuration: a file, line and column, and a message.
struct Diagnostic {
  SourceLocation where;
  std::string message;
  /// "file:line:column: message" (the location part is left out when it is unknown).
  std::string ToString() const;
};

/// Bad configuration: YAML syntax, unknown keys, wrong types, out-of-range or missing values,
/// unknown presets or plugins, bad overrides. Carries every diagnostic found, not just the first.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  ConfigError(SourceLocation where, const std::string& message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A plugin could not be found, loaded or constructed.
class PluginError : public Error {
 public:
  using Error::Error;
};

/// An interface was called the wrong way (a precondition of a documented method was broken).
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace mops
