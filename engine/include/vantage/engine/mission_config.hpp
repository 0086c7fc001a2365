// The mission's configuration file: every default of the specification in one documented YAML
// document, generated from the option structs themselves (so it can never drift from the code), and
// applied key by key over the defaults by `--config`.
#pragma once

#include <string>

#include "vantage/engine/lidar.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/io/config_tree.hpp"

namespace vantage {

/// Everything a simulated mission is configured by.
struct MissionConfig {
  MissionOptions mission;
  LidarOptions lidar;
};

/// Overwrites the options named in `tree`; keys not present keep their value. Throws
/// vantage::InputError naming the file and key for an unknown key or a value of the wrong type.
void applyMissionConfig(const io::ConfigTree& tree, MissionConfig& config);

/// The documented YAML of the current values (a comment per key saying what it is and where the
/// default comes from).
[[nodiscard]] std::string describeMissionConfig(const MissionConfig& config);

}  // namespace vantage
