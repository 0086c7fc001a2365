// Subcommands of the `vantage` program. Each add*Command() declares its options on the root app
// and returns the action to run when that subcommand is chosen (its exit status).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace vantage::cli {

/// A subcommand's action: runs after parsing, returns the process exit status. It may throw
/// vantage::InputError / vantage::FileError, which the program reports in one line with status 2.
using Action = std::function<int()>;

struct Command {
  CLI::App* app = nullptr;
  Action run;
};

Command addInfoCommand(CLI::App& root);
// mapping
Command addMapCommand(CLI::App& root);
Command addCoverageCommand(CLI::App& root);

// world
Command addSceneCommand(CLI::App& root);
Command addScanCommand(CLI::App& root);
Command addSurveyCommand(CLI::App& root);

// mission
Command addSimulateCommand(CLI::App& root);
Command addExperimentsCommand(CLI::App& root);
// scoring
Command addScoreCommand(CLI::App& root);

/// Help text of a scene argument: the built-in scene names, or a scene file.
[[nodiscard]] std::string sceneArgumentHelp();

/// Exit status for bad usage or bad input (a wrong flag, a missing file, malformed data).
inline constexpr int kUsageError = 2;

}  // namespace vantage::cli
