// `vantage scene`: information about a scene (built-in or a scene file) and export of a built-in
// scene as a scene file with its meshes.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ground_bound_cache.hpp"
#include "vantage/engine/scene.hpp"

namespace vantage::cli {
namespace {

nlohmann::json box(const Aabb& b) {
  return {{"min", {b.min.x(), b.min.y(), b.min.z()}},
          {"max", {b.max.x(), b.max.y(), b.max.z()}},
          {"size", {b.size().x(), b.size().y(), b.size().z()}}};
}

}  // namespace

std::string sceneArgumentHelp() {
  std::string builtin;
  for (const auto& n : builtinSceneNames()) builtin += (builtin.empty() ? "" : ", ") + n;
  return "A built-in scene (" + builtin + "), a collection's scene (corpus/bus; `vantage scene list`) or a "
         "scene file (.yaml)";
}

Command addSceneCommand(CLI::App& root) {
  auto* app = root.add_subcommand("scene", "Inspect or export simulated worlds (scenes)");
  app->require_subcommand(1);
  const std::string help = sceneArgumentHelp();

  auto* info =
      app->add_subcommand("info", "Print a scene's name, object box (m), triangle counts and ROI as JSON");
  auto info_scene = std::make_shared<std::string>();
  info->add_option("scene", *info_scene, help)->required();

  auto* exp = app->add_subcommand("export", "Write a scene as a scene file plus its meshes (binary PLY)");
  auto exp_scene = std::make_shared<std::string>();
  auto exp_out = std::make_shared<std::string>();
  exp->add_option("scene", *exp_scene, help)->required();
  exp->add_option("--out", *exp_out, "Scene file to write (.yaml); meshes go beside it")->required();

  auto* bound = app->add_subcommand(
      "bound", "Print the ground-visible bound (SPEC §4b) as JSON: the share of the object's coverage samples that "
               "some standing pose can see; cached per scene and parameters");
  auto bound_scene = std::make_shared<std::string>();
  auto bound_opts = std::make_shared<GroundBoundOptions>();
  auto bound_no_cache = std::make_shared<bool>(false);
  bound->add_option("scene", *bound_scene, help)->required();
  bound->add_option("--grid", bound_opts->grid, "Pose grid spacing, m")->capture_default_str();
  bound->add_option("--reach", bound_opts->reach,
                    "Reach beyond the ROI's footprint, m (0: max(8 m, 1.5 x the object's height))")
      ->capture_default_str();
  bound->add_option("--noise-margin", bound_opts->noise_margin,
                    "Range noise allowed beyond the 4.3 cm, m (3 sigma of the LiDAR's; 0: SPEC 4b's strict figure)")
      ->capture_default_str();
  bound->add_option("--max-samples", bound_opts->max_samples,
                    "Samples tried at most: every k-th of the coverage sampling (0: all)")
      ->capture_default_str();
  bound->add_option("--threads", bound_opts->threads, "Threads (0: all); the result does not depend on it")
      ->capture_default_str();
  bound->add_flag("--no-cache", *bound_no_cache, "Compute even when a cached result exists, and do not write one");

  auto* list = app->add_subcommand(
      "list", "List the built-in scenes, then each collection's scenes as collection/name (corpus, held_out)");

  return {app, [=] {
            if (list->parsed()) {
              for (const auto& n : builtinSceneNames()) std::cout << n << '\n';
              for (const auto& c : sceneCollectionNames())
                for (const auto& n : sceneCollection(c)) std::cout << n << '\n';
              return 0;
            }
            if (bound->parsed()) {
              const Scene scene = loadScene(*bound_scene);
              std::cout << groundBoundJson(scene, *bound_opts, !*bound_no_cache).dump(2) << '\n';
              return 0;
            }
            if (exp->parsed()) {
              const Scene scene = loadScene(*exp_scene);
              const auto files = exportScene(scene, *exp_out);
              nlohmann::json j;
              j["scene"] = scene.name();
              j["files"] = files;
              std::cout << j.dump(2) << '\n';
              return 0;
            }
            const Scene scene = loadScene(*info_scene);
            nlohmann::json j;
            j["name"] = scene.name();
            if (!scene.attribution().empty()) j["attribution"] = scene.attribution();
            j["object_bbox"] = box(scene.objectBounds());
            j["triangles"] = {{"object", scene.object().triangles.size()},
                              {"environment", scene.environment().triangles.size()}};
            j["object_area_m2"] = scene.object().area();
            j["roi"] = box(scene.roi());
            j["roi_margin"] = scene.roiMargin();
            const Pose2 s = scene.startPose();
            j["start"] = {{"x", s.x}, {"y", s.y}, {"yaw", s.yaw}, {"ground_z", scene.groundHeight(s.x, s.y)}};
            if (scene.groundPlaneHeight()) j["ground_plane_z"] = *scene.groundPlaneHeight();
            std::cout << j.dump(2) << '\n';
            return 0;
          }};
}

}  // namespace vantage::cli
