// Internal to the `vantage` program: what `simulate` and `experiments` share to run one mission and
// keep its report folder.
#pragma once

#include <CLI/CLI.hpp>
#include <csignal>
#include <limits>
#include <string>

#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/mission_result.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/simulation.hpp"

namespace vantage::cli {

/// Accepts a non-negative integer option (CLI11's Range would accept "-0" and print a range).
extern const CLI::Validator kNonNegative;

/// printf-style formatting of one number.
[[nodiscard]] std::string fmt(const char* format, double value);

/// Runs one simulated mission and writes its report, map (map.ot, map.bt), cloud (cloud.ply) and
/// configuration (config.yaml) into dir (created). With `verbose`, prints one line per scan. When
/// `interrupted` is given and becomes non-zero (a signal handler's flag), the mission ends after the
/// scan in progress (`terminated_by` "interrupted") and its outputs are still written.
/// `ground_bound` (the scene's B, SPEC §4b; NaN: unknown) goes into the report and metrics.json.
/// Returns the result.
MissionResult runOne(const Scene& scene, const MissionConfig& config, const std::string& dir, bool verbose,
                     const volatile std::sig_atomic_t* interrupted = nullptr,
                     double ground_bound = std::numeric_limits<double>::quiet_NaN());

/// Where `vantage simulate` keeps a mission's checkpoint: dir/checkpoint.json.
inline constexpr const char* kCheckpointFile = "checkpoint.json";

/// runOne() for `vantage simulate`: also writes dir/checkpoint.json (atomically) after every scan the
/// mission continues from, naming the scene by `scene_source` (a built-in name or an absolute file
/// path), and continues from `resume` when given (SimulatedMission::run).
MissionResult runCheckpointed(const Scene& scene, const std::string& scene_source, const MissionConfig& config,
                              const std::string& dir, bool verbose, const volatile std::sig_atomic_t* interrupted,
                              const SimulationCheckpoint* resume,
                              double ground_bound = std::numeric_limits<double>::quiet_NaN());

}  // namespace vantage::cli
