// `vantage scene`: information about a scene (built-in or a scene file) and export of a built-in
// scene as a scene file with its meshes.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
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
  return "A built-in scene (" + builtin + ") or a scene file (.yaml)";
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

  auto* list = app->add_subcommand("list", "List the built-in scenes");

  return {app, [=] {
            if (list->parsed()) {
              for (const auto& n : builtinSceneNames()) std::cout << n << '\n';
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
