// `vantage coverage`: c_p (SPEC §4) of a point cloud file against a scene's object surface.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "vantage/engine/coverage.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::cli {

Command addCoverageCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("coverage", "Print the coverage c_p of a cloud against a scene's object surface");
  struct Args {
    std::string scene, cloud, missed;
    bool json = false, by_facing = false;
    int threads = 0;
    std::uint64_t seed = 0;
  };
  auto args = std::make_shared<Args>();
  app->add_option("--scene", args->scene, sceneArgumentHelp())->required();
  app->add_option("--cloud", args->cloud,
                  "The accumulated, processed cloud in the map frame (.ply, .pcd, x y z text)")
      ->required();
  app->add_flag("--json", args->json, "Print {\"coverage\", \"observed\", \"ground_truth\"} as JSON");
  app->add_flag("--by-facing", args->by_facing,
                "Also split the coverage by the way the surface faces (+x, -x, +y, -y, +z, -z: the largest "
                "component of its triangle's normal); JSON: a \"facing\" object");
  app->add_option("--missed", args->missed,
                  "Write the ground-truth samples the cloud does not observe to this file (.ply): what was "
                  "missed, to look at beside the cloud");
  app->add_option("--seed", args->seed,
                  "Seed of the ground truth's sampling (default 0). A mission samples with its own seed: "
                  "give a run's seed to get its metrics.json coverage from its cloud.ply");
  app->add_option("--threads", args->threads,
                  "Worker threads (default: all); the result does not depend on it");
  return {app, [args] {
            if (!args->missed.empty() && std::filesystem::path(args->missed).extension() != ".ply")
              throw InputError("--missed writes a PLY file: give it a .ply name (got '" + args->missed + "')");
            const Scene scene = loadScene(args->scene);
            const PointCloud cloud = io::readPointCloud(args->cloud);
            CoverageOptions options;  // SPEC §4: 2 cm sampling, 4.3 cm radius
            options.threads = args->threads;
            options.seed = args->seed;
            CoverageEvaluator evaluator(scene.object(), options);
            evaluator.addPoints(cloud);
            const double cp = evaluator.coverage();
            if (!args->missed.empty()) io::writePly(args->missed, evaluator.unobserved());
            const auto facings = evaluator.coverageByFacing();
            auto share = [](const FacingCoverage& f) {
              return f.ground_truth ? static_cast<double>(f.observed) / static_cast<double>(f.ground_truth)
                                    : 0.0;
            };
            if (args->json) {
              nlohmann::json j;
              j["coverage"] = cp;
              j["observed"] = evaluator.observedCount();
              j["ground_truth"] = evaluator.groundTruthCount();
              if (args->by_facing) {
                nlohmann::json f = nlohmann::json::object();
                for (std::size_t k = 0; k < kFacings; ++k)
                  f[facingName(static_cast<Facing>(k))] = {{"coverage", share(facings[k])},
                                                           {"observed", facings[k].observed},
                                                           {"ground_truth", facings[k].ground_truth}};
                j["facing"] = std::move(f);
              }
              std::cout << j.dump() << '\n';
            } else {
              std::cout << std::setprecision(std::numeric_limits<double>::max_digits10) << cp << '\n';
              if (args->by_facing) {
                std::cout << std::setprecision(4);
                for (std::size_t k = 0; k < kFacings; ++k)
                  std::cout << facingName(static_cast<Facing>(k)) << ' ' << share(facings[k]) << ' '
                            << facings[k].observed << '/' << facings[k].ground_truth << '\n';
              }
            }
            return 0;
          }};
}

}  // namespace vantage::cli
