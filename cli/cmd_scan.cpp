// `vantage scan`: one simulated scan action (SPEC §1 steps 1–3) at a standing pose in a scene: the
// raw sweep, the processed sweep, the map after inserting it into an empty ROI map, and a summary.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>

#include "arguments.hpp"
#include "commands.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/sweep_processing.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::cli {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

/// Creates dir (and parents) and checks that a file can be written in it, before any expensive work.
void prepareOutputDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw FileError("cannot create output directory '" + dir.string() + "'" +
                    (ec ? ": " + ec.message() : ""));
  const auto probe = dir / "scan.json";
  std::ofstream out(probe, std::ios::app);
  if (!out) throw FileError("cannot write in output directory '" + dir.string() + "'");
}

}  // namespace

Command addScanCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("scan", "Simulate one scan action at a pose: sweep, processed sweep and map");
  struct Args {
    std::string scene, pose, out;
    std::uint64_t seed = 0;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  app->add_option("--scene", args->scene, sceneArgumentHelp())->required();
  app->add_option("--pose", args->pose,
                  "Standing pose x,y,yaw (m, m, radians); the sensor is 0.70 m above the ground")
      ->required();
  app->add_option("--seed", args->seed, "Seed of the range noise (default 0)");
  app->add_option("--threads", args->threads,
                  "Worker threads (default: all); the outputs do not depend on it");
  app->add_option("--out", args->out, "Output directory: sweep.ply, processed.ply, scan.json, map.ot, map.bt")
      ->required();
  return {app, [args] {
            const Pose2 pose = parsePose(args->pose);
            auto t0 = std::chrono::steady_clock::now();
            const Scene scene = loadScene(args->scene);
            const double load_s = secondsSince(t0);

            t0 = std::chrono::steady_clock::now();
            const LidarSimulator lidar(scene, LidarOptions{}, args->threads);  // builds the BVH
            const double bvh_s = secondsSince(t0);
            const Eigen::Vector3d origin = lidar.sensorOrigin(pose);  // throws where there is no ground
            const std::filesystem::path dir(args->out);
            prepareOutputDir(dir);

            t0 = std::chrono::steady_clock::now();
            Sweep sweep = lidar.simulate(pose, args->seed);
            const double simulate_s = secondsSince(t0);

            SweepProcessingOptions processing;  // SPEC §1 step 2 defaults
            processing.threads = args->threads;
            t0 = std::chrono::steady_clock::now();
            Sweep processed;
            processed.origin = sweep.origin;
            processed.points = processSweep(sweep.points, processing);
            processed.void_directions = sweep.void_directions;
            const double process_s = secondsSince(t0);

            OccupancyMap map(0.05);  // SPEC §1 step 3
            map.setRoi(scene.roi());
            InsertOptions insert;  // SPEC defaults: void rays do not update the map
            insert.threads = args->threads;
            t0 = std::chrono::steady_clock::now();
            insertSweep(map, processed, insert);
            const double insert_s = secondsSince(t0);

            t0 = std::chrono::steady_clock::now();
            io::writePly((dir / "sweep.ply").string(), sweep.points);
            io::writePly((dir / "processed.ply").string(), processed.points);
            map.save((dir / "map.ot").string());
            map.save((dir / "map.bt").string());
            const double write_s = secondsSince(t0);

            const Aabb roi = scene.roi();
            nlohmann::json j;
            j["scene"] = scene.name();
            j["pose"] = {{"x", pose.x}, {"y", pose.y}, {"yaw", pose.yaw}};
            j["seed"] = args->seed;
            j["sensor_origin"] = vec(origin);
            j["roi"] = {{"min", vec(roi.min)}, {"max", vec(roi.max)}};
            j["rays"] = lidar.options().raysPerSweep();
            j["returns"] = sweep.points.size();
            j["void_rays"] = sweep.void_directions.size();
            j["processed_points"] = processed.points.size();
            j["map"] = {{"resolution", map.resolution()},
                        {"leaves", map.leafCount()},
                        {"occupied_leaves", map.occupiedLeafCount()}};
            j["seconds"] = {{"scene", load_s},      {"bvh", bvh_s},       {"simulate", simulate_s},
                            {"process", process_s}, {"insert", insert_s}, {"write", write_s}};
            io::writeFileAtomically((dir / "scan.json").string(), j.dump(2) + "\n");
            std::cout << j.dump(2) << '\n';
            return 0;
          }};
}

}  // namespace vantage::cli
