// `vantage coverage`: c_p (SPEC §4) of a point cloud file against a scene's object surface.
#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "vantage/engine/coverage.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/io/point_cloud_io.hpp"

namespace vantage::cli {

Command addCoverageCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("coverage", "Print the coverage c_p of a cloud against a scene's object surface");
  struct Args {
    std::string scene, cloud;
    bool json = false;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  app->add_option("--scene", args->scene, sceneArgumentHelp())->required();
  app->add_option("--cloud", args->cloud,
                  "The accumulated, processed cloud in the map frame (.ply, .pcd, x y z text)")
      ->required();
  app->add_flag("--json", args->json, "Print {\"coverage\", \"observed\", \"ground_truth\"} as JSON");
  app->add_option("--threads", args->threads,
                  "Worker threads (default: all); the result does not depend on it");
  return {app, [args] {
            const Scene scene = loadScene(args->scene);
            const PointCloud cloud = io::readPointCloud(args->cloud);
            CoverageOptions options;  // SPEC §4: 2 cm sampling, 4.3 cm radius
            options.threads = args->threads;
            CoverageEvaluator evaluator(scene.object(), options);
            evaluator.addPoints(cloud);
            const double cp = evaluator.coverage();
            if (args->json) {
              nlohmann::json j;
              j["coverage"] = cp;
              j["observed"] = evaluator.observedCount();
              j["ground_truth"] = evaluator.groundTruthCount();
              std::cout << j.dump() << '\n';
            } else {
              std::cout << std::setprecision(std::numeric_limits<double>::max_digits10) << cp << '\n';
            }
            return 0;
          }};
}

}  // namespace vantage::cli
