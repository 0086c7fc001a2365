// What this build of Vantage is made of: its version and the versions of the libraries it links.
#pragma once

#include <string>

namespace vantage {

struct BuildInfo {
  std::string version;   ///< Vantage's own version, e.g. "0.1.0"
  std::string octomap;   ///< OctoMap version found at build time
  std::string embree;    ///< Embree version found at build time
  std::string tbb;       ///< oneTBB interface version found at build time
  std::string ompl;      ///< OMPL version found at build time
  std::string eigen;     ///< Eigen version found at build time
  std::string compiler;  ///< compiler identification
  std::string build_type;
};

/// Versions compiled into this build. Thread-safe.
[[nodiscard]] BuildInfo buildInfo();

}  // namespace vantage
