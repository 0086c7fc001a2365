// Every input the fuzzers (tests/fuzz) once broke a loader with, kept in tests/data/fuzz/<target>/:
// each must now be refused with vantage's own one-line error, naming the file.
#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <map>

#include "test_util.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/io/candidates_csv.hpp"
#include "vantage/io/config_tree.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/io/scene_file.hpp"
#include "vantage/kernels/error.hpp"

namespace {

namespace fs = std::filesystem;

void loadConfig(const std::string& path) {
  const auto tree = vantage::io::ConfigTree::fromFile(path);
  for (const auto& key : tree.keys()) (void)tree.getDouble(key);  // what applyMissionConfig does first
}

const std::map<std::string, std::function<void(const std::string&)>>& loaders() {
  static const std::map<std::string, std::function<void(const std::string&)>> table = {
      {"fuzz_octree_bt", [](const std::string& p) { (void)vantage::OccupancyMap::load(p); }},
      {"fuzz_octree_ot", [](const std::string& p) { (void)vantage::OccupancyMap::load(p); }},
      {"fuzz_pcd", [](const std::string& p) { (void)vantage::io::readPointCloud(p); }},
      {"fuzz_ply", [](const std::string& p) { (void)vantage::io::readPointCloud(p); }},
      {"fuzz_xyz", [](const std::string& p) { (void)vantage::io::readPointCloud(p); }},
      {"fuzz_bz2", [](const std::string& p) { (void)vantage::io::readPointCloud(p); }},
      {"fuzz_candidates_csv", [](const std::string& p) { (void)vantage::io::readCandidatesCsv(p); }},
      {"fuzz_scene_file", [](const std::string& p) { (void)vantage::io::readSceneFile(p); }},
      {"fuzz_config_tree", loadConfig},
  };
  return table;
}

}  // namespace

TEST_CASE("inputs that once broke a loader under fuzzing now get a clean one-line error", "[unit]") {
  const fs::path root = vantage::test::dataDir() / "fuzz";
  REQUIRE(fs::is_directory(root));
  std::size_t files = 0;
  for (const auto& dir : fs::directory_iterator(root)) {
    const std::string target = dir.path().filename().string();
    INFO("target " << target);
    REQUIRE(loaders().count(target) == 1);
    for (const auto& entry : fs::directory_iterator(dir.path())) {
      // Files a scene names (mesh.obj) sit beside the scenes and are not inputs themselves.
      if (entry.path().extension() == ".obj") continue;
      const std::string path = entry.path().string();
      INFO("input " << path);
      ++files;
      std::string message;
      try {
        loaders().at(target)(path);
      } catch (const vantage::InputError& e) {
        message = e.what();
      } catch (const vantage::FileError& e) {
        message = e.what();
      }
      CHECK_THAT(message, Catch::Contains(entry.path().filename().string()));
      CHECK(message.find('\n') == std::string::npos);
    }
  }
  CHECK(files > 0);
}
