// Subcommands of the mops CLI that live in their own files.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace mops::cli {

/// Global flags every subcommand understands.
struct GlobalFlags {
  std::vector<std::string> plugin_dirs;  ///< --plugin-path, searched before the defaults
  bool verbose = false;
  bool quiet = false;
};

/// Registers `mops bench …` on `app`; the callback runs it and sets `*exit_code`.
void AddBenchCommand(CLI::App& app, const GlobalFlags& flags, int* exit_code);

/// Registers `mops sweep` and `mops report`.
void AddSweepCommands(CLI::App& app, const GlobalFlags& flags, int* exit_code);

/// `mops report <sweep_dir>`: report.md, report.csv and figures/; 1 when a run is missing or failed.
int RunReport(const std::string& sweep_dir);

/// Registers `mops program run`.
void AddProgramCommand(CLI::App& app, const GlobalFlags& flags, int* exit_code);

/// The q-quantile (0..1) of `v`, linear between order statistics; NaN for an empty `v`.
double Quantile(std::vector<double> v, double q);

/// The plugin search path: --plugin-path directories, then $MOPS_PLUGIN_PATH and the default.
std::vector<std::string> SearchPath(const GlobalFlags& flags);

}  // namespace mops::cli
