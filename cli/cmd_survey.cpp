// `vantage survey`: the map a mission builds from scans at given standing poses, without planning: each
// pose's simulated sweep (SPEC §1 step 1), processed and inserted into the scene's ROI map as the mission
// does (steps 2–3: void rays clearing, the robot's own volume), written as .ot (log-odds) or .bt (its
// maximum likelihood, pruned, as OctoMap's writeBinary writes it). What a batch scoring job starts from,
// for a site too large to map by running missions on it.
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "mission_run.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/sweep_processing.hpp"
#include "vantage/io/config_tree.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::cli {

Command addSurveyCommand(CLI::App& root) {
  auto* app = root.add_subcommand(
      "survey", "Map a scene from simulated scans at given poses, as a mission maps them (.ot or .bt)");
  struct Args {
    std::string scene, config, out;
    std::vector<std::string> poses;
    long long seed = -1;
    int threads = -1;
  };
  auto args = std::make_shared<Args>();
  app->add_option("--scene", args->scene, sceneArgumentHelp())->required();
  app->add_option("--pose", args->poses,
                  "Standing pose x,y,yaw (m, m, radians), repeated: one scan at each, in order")
      ->required()
      ->take_all();
  app->add_option("--seed", args->seed,
                  "Mission seed (default the configuration's, 1): scan k's noise is drawn from (seed, k), as "
                  "in a mission")
      ->check(kNonNegative);
  app->add_option("--config", args->config,
                  "YAML file overriding configuration keys (map.*, processing.*, lidar.*, mission.seed; see "
                  "'vantage simulate --print-config')");
  app->add_option("--threads", args->threads, "Worker threads (default: all); the map does not depend on it")
      ->check(CLI::Range(0, 1024));
  app->add_option("--out", args->out, "Output map, .ot (log-odds kept) or .bt (compact)")->required();
  return {app, [args] {
            const std::string ext = args->out.size() >= 3 ? args->out.substr(args->out.size() - 3) : "";
            if (ext != ".ot" && ext != ".bt")
              throw InputError("--out must end in .ot or .bt, got '" + args->out + "'");
            // Checked before the work: a map of a site takes minutes to build.
            const std::filesystem::path parent = std::filesystem::path(args->out).parent_path();
            std::error_code ec;
            if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
              throw FileError("cannot write '" + args->out + "': '" + parent.string() + "' is not a directory");
            std::vector<Pose2> poses;
            for (const auto& p : args->poses) poses.push_back(parsePose(p));
            MissionConfig c;
            if (!args->config.empty()) applyMissionConfig(io::ConfigTree::fromFile(args->config), c);
            if (args->seed >= 0) c.mission.seed = static_cast<std::uint64_t>(args->seed);
            if (args->threads >= 0) c.mission.threads = args->threads;
            const MissionOptions& o = c.mission;

            auto t0 = std::chrono::steady_clock::now();
            const Scene scene = loadScene(args->scene);
            const LidarSimulator lidar(scene, c.lidar, o.threads);  // builds the BVH
            for (const auto& p : poses) (void)lidar.sensorOrigin(p);  // throws where there is no ground
            const double scene_s = secondsSince(t0);

            // Mission::Impl::integrate's map update (the sensor stands at the LiDAR's mount height).
            OccupancyMap map(o.map_resolution);
            map.setRoi(scene.roi());
            SweepProcessingOptions processing = o.processing;
            processing.threads = o.threads;
            InsertOptions insert = o.insert;
            insert.threads = o.threads;
            double simulate_s = 0.0, process_s = 0.0, insert_s = 0.0;
            std::size_t returns = 0, voids = 0, processed = 0;
            for (std::size_t k = 0; k < poses.size(); ++k) {
              t0 = std::chrono::steady_clock::now();
              Sweep sweep = lidar.simulate(poses[k], o.seed, static_cast<std::uint64_t>(k));
              simulate_s += secondsSince(t0);
              returns += sweep.points.size();
              voids += sweep.void_directions.size();
              t0 = std::chrono::steady_clock::now();
              sweep.points = processSweep(sweep.points, processing);
              process_s += secondsSince(t0);
              processed += sweep.points.size();
              t0 = std::chrono::steady_clock::now();
              insertSweep(map, sweep, insert);
              if (o.clear_robot_volume) {
                const double ground = sweep.origin.z() - c.lidar.mount_height;
                insertFreeCylinder(map, sweep.origin.x(), sweep.origin.y(), ground + o.robot_volume_floor,
                                   sweep.origin.z() + map.resolution(), o.traversability.footprint_radius);
              }
              insert_s += secondsSince(t0);
            }
            t0 = std::chrono::steady_clock::now();
            const std::size_t leaves = map.leafCount();
            if (ext == ".bt") {
              // As OctoMap's writeBinary writes a tree: its maximum likelihood, pruned. The compact
              // format keeps only free and occupied, and without pruning it would keep the log-odds
              // tree's structure: on a site map, twice the leaves a reader has to hold.
              map.tree().toMaxLikelihood();
              map.tree().prune();
            }
            map.save(args->out);
            const double write_s = secondsSince(t0);

            const Aabb roi = scene.roi();
            nlohmann::json j;
            j["scene"] = scene.name();
            j["scans"] = poses.size();
            j["seed"] = o.seed;
            j["roi"] = {{"min", {roi.min.x(), roi.min.y(), roi.min.z()}},
                        {"max", {roi.max.x(), roi.max.y(), roi.max.z()}}};
            j["rays"] = static_cast<std::uint64_t>(c.lidar.raysPerSweep()) * poses.size();
            j["returns"] = returns;
            j["void_rays"] = voids;
            j["processed_points"] = processed;
            j["map"] = {{"resolution", map.resolution()},
                        {"leaves", leaves},
                        {"leaves_written", map.leafCount()},
                        {"occupied_leaves_written", map.occupiedLeafCount()}};
            j["seconds"] = {{"scene", scene_s},    {"simulate", simulate_s}, {"process", process_s},
                            {"insert", insert_s}, {"write", write_s}};
            j["out"] = args->out;
            std::cout << j.dump(2) << '\n';
            return 0;
          }};
}

}  // namespace vantage::cli
