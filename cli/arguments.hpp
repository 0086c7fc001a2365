// Small parsing and timing helpers shared by the `vantage` subcommands.
#pragma once

#include <chrono>
#include <string>

#include "vantage/kernels/geometry.hpp"

namespace vantage::cli {

/// Parses a standing pose given as "x,y,yaw" (metres, metres, radians); throws InputError naming the
/// option (--pose) when it is not three finite numbers.
[[nodiscard]] Pose2 parsePose(const std::string& text);

/// Seconds of steady-clock time since t0.
[[nodiscard]] inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vantage::cli
