// The corpus of real objects (scenes/corpus/): twelve Gazebo models, each alone on flat ground, load
// at the size their model.sdf gives them, with their licence and attribution beside them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "vantage/engine/scene.hpp"

namespace fs = std::filesystem;

namespace {

struct Expected {
  const char* name;
  std::size_t triangles;
  Eigen::Vector3d min, max;
  double area;
};

}  // namespace

TEST_CASE("the corpus objects load at their model.sdf sizes, with licence and provenance", "[integration]") {
  // Derived apart from the loader by scenes/corpus/expected_boxes.py (the raw mesh's referenced
  // vertices x its <unit> x its node matrices x the model.sdf scale and pose, parsed with Python's
  // standard library): world-frame boxes to 1 mm, triangle counts, areas to 0.1 m^2.
  const std::vector<Expected> expected = {
      {"ambulance", 1080, {-1.484, -3.849, -0.020}, {1.484, 3.686, 2.874}, 94.1},
      {"bus", 1040, {-1.354, -6.295, -0.001}, {1.354, 6.191, 3.698}, 174.0},
      {"hatchback", 788, {-1.657, -1.070, -0.011}, {2.344, 1.070, 1.557}, 28.6},
      {"polaris_ranger_ev", 7714, {-1.409, -0.746, 0.014}, {1.320, 0.746, 1.965}, 31.0},
      {"house_2", 1142, {-5.149, -4.110, -0.036}, {7.562, 5.662, 7.190}, 750.3},
      {"post_office", 1046, {-5.203, -2.183, 0.000}, {5.203, 5.125, 3.928}, 210.3},
      {"gas_station", 4940, {-10.286, -24.177, 0.000}, {10.286, 5.809, 8.983}, 1263.1},
      {"fire_station", 1682, {-10.735, -5.742, 0.000}, {10.735, 6.118, 11.359}, 1259.3},
      {"fast_food", 1066, {-14.127, -8.290, -0.061}, {11.030, 8.290, 11.018}, 1956.2},
      {"apartment", 7362, {-10.129, -11.135, -0.011}, {10.129, 11.135, 14.793}, 2713.1},
      {"reactor", 2782, {-10.536, -10.536, 0.000}, {10.536, 10.536, 25.905}, 1828.4},
      {"truss_bridge", 3404, {-4.236, -7.807, 0.000}, {4.236, 7.807, 4.882}, 551.1},
  };
  const fs::path root = vantage::test::dataDir().parent_path().parent_path() / "scenes";
  std::vector<std::string> names;
  for (const auto& e : expected) names.push_back(std::string("corpus/") + e.name);
  std::sort(names.begin(), names.end());
  CHECK(vantage::sceneCollection("corpus") == names);
  for (const auto& e : expected) {
    const fs::path file = root / "corpus" / (std::string(e.name) + ".yaml");
    const vantage::Scene scene = vantage::Scene::fromFile(file.string());
    const auto b = scene.objectBounds();
    INFO(e.name << ": min " << b.min.transpose() << " max " << b.max.transpose() << " area "
                << scene.object().area());
    CHECK(scene.name() == e.name);
    CHECK(scene.object().triangles.size() == e.triangles);
    for (int i = 0; i < 3; ++i) {
      CHECK(b.min[i] == Approx(e.min[i]).margin(0.01));
      CHECK(b.max[i] == Approx(e.max[i]).margin(0.01));
    }
    CHECK(scene.object().area() == Approx(e.area).margin(0.1));
    CHECK_THAT(scene.attribution(), Catch::Contains("CC-BY-3.0"));
    const fs::path model = root / "models" / e.name;
    CHECK(fs::is_regular_file(model / "PROVENANCE.txt"));
    CHECK(fs::is_regular_file(model / "LICENSE.gazebo_models.txt"));
    CHECK(fs::is_regular_file(model / "model.config"));
    // The start stands on open ground a few metres off the object.
    const vantage::Pose2 s = scene.startPose();
    const double dx = std::max({b.min.x() - s.x, 0.0, s.x - b.max.x()});
    const double dy = std::max({b.min.y() - s.y, 0.0, s.y - b.max.y()});
    CHECK(std::hypot(dx, dy) > 3.0);
    CHECK(std::hypot(dx, dy) < 4.0);
  }
  // By name through the scene library, as `experiments compare --scenes corpus` loads them.
  CHECK(vantage::loadScene("corpus/bus").name() == "bus");
}
