// Helpers shared by the test suites.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mops/registry.hpp"

namespace mops::testing {

/// The built-in plugins of this build tree.
const PluginRegistry& BuiltinRegistry();

/// A fresh, empty directory under the system temp dir; removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  /// Writes `content` to path()/name and returns the full path.
  std::filesystem::path Write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the mops CLI with `args` (each passed as one argument), capturing stdout and stderr.
CommandResult RunCli(const std::vector<std::string>& args, const std::filesystem::path& cwd = {});

}  // namespace mops::testing
