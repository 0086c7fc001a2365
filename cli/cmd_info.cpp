// `vantage info`: what this build is made of and the defaults it runs with, as JSON.
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "vantage/vantage.hpp"

namespace vantage::cli {

Command addInfoCommand(CLI::App& root) {
  auto* app = root.add_subcommand("info", "Print the build's versions and the default ray pattern as JSON");
  return {app, [] {
            const BuildInfo b = buildInfo();
            const kernels::RayPattern pattern;  // SPEC §2 defaults
            nlohmann::json j;
            j["version"] = b.version;
            j["build_type"] = b.build_type;
            j["compiler"] = b.compiler;
            j["dependencies"] = {{"octomap", b.octomap},
                                 {"embree", b.embree},
                                 {"tbb", b.tbb},
                                 {"ompl", b.ompl},
                                 {"eigen", b.eigen}};
            j["hardware_threads"] = std::thread::hardware_concurrency();
            j["ray_pattern"] = {{"angular_step_deg", pattern.options().angular_step_deg},
                                {"elevations", pattern.elevationCount()},
                                {"azimuths", pattern.azimuthCount()},
                                {"rays", pattern.size()},
                                {"max_range_m", pattern.options().max_range}};
            std::cout << j.dump(2) << '\n';
            return 0;
          }};
}

}  // namespace vantage::cli
