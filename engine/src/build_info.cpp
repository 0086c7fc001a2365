// Versions of Vantage and its dependencies, captured at compile time.
#include "vantage/engine/build_info.hpp"

#include <embree3/rtcore_config.h>
#include <oneapi/tbb/version.h>

#include <Eigen/Core>

#include "vantage/version.hpp"

#define VANTAGE_STR2(x) #x
#define VANTAGE_STR(x) VANTAGE_STR2(x)

namespace vantage {

BuildInfo buildInfo() {
  BuildInfo info;
  info.version = VANTAGE_VERSION_STRING;
  info.octomap = VANTAGE_OCTOMAP_VERSION;  // from CMake: OctoMap has no version macro
  info.embree = RTC_VERSION_STRING;
  info.tbb = TBB_VERSION_STRING;
  info.ompl = VANTAGE_OMPL_VERSION;  // OMPL 1.5.2 defines OMPL_VERSION as ""
  info.eigen = VANTAGE_STR(EIGEN_WORLD_VERSION) "." VANTAGE_STR(EIGEN_MAJOR_VERSION) "." VANTAGE_STR(
      EIGEN_MINOR_VERSION);
#if defined(__clang__)
  info.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  info.compiler = "gcc " __VERSION__;
#else
  info.compiler = "unknown";
#endif
#ifdef NDEBUG
  info.build_type = "optimised (NDEBUG)";
#else
  info.build_type = "debug (assertions on)";
#endif
  return info;
}

}  // namespace vantage
