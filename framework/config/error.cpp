#include "mops/error.hpp"

namespace mops {
namespace {

std::string Join(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += d.ToString();
  }
  return out.empty() ? std::string("invalid configuration") : out;
}

}  // namespace

std::string Diagnostic::ToString() const {
  const std::string at = where.ToString();
  return at.empty() ? message : at + ": " + message;
}

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : Error(Join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

ConfigError::ConfigError(SourceLocation where, const std::string& message)
    : ConfigError(std::vector<Diagnostic>{Diagnostic{std::move(where), message}}) {}

}  // namespace mops
