// `vantage map`: builds an occupancy map from a real scan (PCD, PLY, x y z text, optionally .bz2)
// with the fast insertion (OctoMap's insertPointCloud semantics) and writes it as .ot or .bt.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::cli {
namespace {

Eigen::Vector3d parseTriple(const std::string& text, const std::string& what) {
  std::stringstream in(text);
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0;
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof() ||
      !v.allFinite())
    throw InputError(what + " must be three finite numbers 'x,y,z', got '" + text + "'");
  return v;
}

}  // namespace

Command addMapCommand(CLI::App& root) {
  auto* app = root.add_subcommand("map", "Build an occupancy map (.ot or .bt) from a point cloud file");
  struct Args {
    std::string cloud, origin = "0,0,0", out;
    double resolution = 0.05;  // SPEC §1 step 3
    double max_range = -1.0;   // OctoMap default: unlimited
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  app->add_option("--cloud", args->cloud, "Point cloud: .pcd, .ply or x y z text, optionally .bz2")
      ->required();
  app->add_option("--origin", args->origin, "Sensor origin x,y,z in the cloud's frame (default 0,0,0)");
  app->add_option("--resolution", args->resolution, "Map resolution in metres (default 0.05)");
  app->add_option("--max-range", args->max_range,
                  "Beyond this range only free space is inserted (default: unlimited)");
  app->add_option("--threads", args->threads, "Worker threads (default: all); the map does not depend on it");
  app->add_option("--out", args->out, "Output map, .ot (log-odds kept) or .bt (compact)")->required();
  return {app, [args] {
            const std::string ext = args->out.size() >= 3 ? args->out.substr(args->out.size() - 3) : "";
            if (ext != ".ot" && ext != ".bt")
              throw InputError("--out must end in .ot or .bt, got '" + args->out + "'");
            if (!std::isfinite(args->resolution) || args->resolution <= 0)
              throw InputError("--resolution must be a positive number of metres");
            if (std::isnan(args->max_range)) throw InputError("--max-range must be a number");
            Sweep sweep;
            sweep.origin = parseTriple(args->origin, "--origin");
            sweep.points = io::readPointCloud(args->cloud);
            OccupancyMap map(args->resolution);
            InsertOptions options;
            options.max_range = args->max_range;
            options.threads = args->threads;
            const auto t0 = std::chrono::steady_clock::now();
            insertSweep(map, sweep, options);
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            map.save(args->out);
            nlohmann::json j;
            j["points"] = sweep.points.size();
            j["resolution"] = args->resolution;
            j["leaves"] = map.leafCount();
            j["occupied_leaves"] = map.occupiedLeafCount();
            j["insert_seconds"] = seconds;
            j["out"] = args->out;
            std::cout << j.dump(2) << '\n';
            return 0;
          }};
}

}  // namespace vantage::cli
