// `vantage scan` and `vantage coverage`: one simulated scan of the car scene end to end (sweep,
// processed sweep, summary, .ot/.bt map) and its coverage; `vantage survey`: the map of several scans,
// the mission's; one-line errors with status 2.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/io/point_cloud_io.hpp"

using vantage::test::runCli;

namespace {

void checkOneLineError(const std::string& args, const std::string& tag) {
  const auto r = runCli(args, tag);
  INFO(args << " -> status " << r.status << ": " << r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Catch::StartsWith("vantage: error: "));
}

}  // namespace

TEST_CASE("vantage scan writes a car sweep, its processed sweep and map, and coverage scores it",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-scan") / "out";  // created by the command
  // 4 m from the car's right side (y = -0.9), facing it: one side of the car is seen.
  const auto r = runCli(
      "scan --scene car --pose 0,-4.9,1.5707963267948966 --seed 7 --threads 2 --out \"" + dir.string() + "\"",
      "scan-car");
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"sweep.ply", "processed.ply", "scan.json", "map.ot", "map.bt"})
    REQUIRE(std::filesystem::is_regular_file(dir / f));

  const auto j = nlohmann::json::parse(vantage::test::readFile(dir / "scan.json"));
  CHECK(j["scene"] == "car");
  CHECK(j["seed"] == 7);
  CHECK(j["pose"]["y"].get<double>() == Approx(-4.9));
  const std::int64_t rays = j["rays"], returns = j["returns"], voids = j["void_rays"],
                     processed = j["processed_points"];
  CHECK(rays == 1152000);
  CHECK(returns + voids == rays);
  CHECK(returns > 0);
  CHECK(voids > 0);  // upward beams see nothing in the car scene
  CHECK(processed > 0);
  CHECK(processed < returns);
  const auto origin = j["sensor_origin"];
  CHECK(origin[0].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(origin[1].get<double>() == Approx(-4.9));
  CHECK(origin[2].get<double>() == Approx(0.70));  // flat ground at z = 0
  // Car box 4.5 × 1.8 × 1.5 m around the origin, inflated by the 1 m margin.
  CHECK(j["roi"]["min"][0].get<double>() == Approx(-3.25).margin(0.05));
  CHECK(j["roi"]["max"][1].get<double>() == Approx(1.9).margin(0.05));

  // The files hold what the summary counts.
  CHECK(vantage::io::readPointCloud((dir / "sweep.ply").string()).size() ==
        static_cast<std::size_t>(returns));
  const auto cloud = vantage::io::readPointCloud((dir / "processed.ply").string());
  CHECK(cloud.size() == static_cast<std::size_t>(processed));

  const auto map = vantage::OccupancyMap::load((dir / "map.ot").string());
  CHECK(map.resolution() == Approx(0.05));
  CHECK(map.occupiedLeafCount() == j["map"]["occupied_leaves"].get<std::size_t>());
  // The car's facing side (y = -0.97 at this height). Straight ahead the roll scan keeps the beams'
  // elevations, so the check uses a height a beam reaches at 4 m (+3°), at a voxel centre.
  CHECK(map.probability({0.025, -0.975, 0.925}) > 0.5);
  CHECK(map.probability({0.0, -1.5, -0.025}) > 0.5);  // the ground between robot and car
  CHECK(map.probability({0.0, -1.5, 0.7}) < 0.5);     // free air in front of the car
  CHECK_FALSE(map.isKnown({0.0, 0.0, 0.7}));          // inside the car: never reached
  CHECK_FALSE(map.isKnown({0.0, -3.5, 0.7}));         // outside the ROI: never updated
  const auto bt = vantage::OccupancyMap::load((dir / "map.bt").string());
  CHECK(bt.leafCount() == map.leafCount());
  CHECK(bt.occupiedLeafCount() == map.occupiedLeafCount());

  const auto c =
      runCli("coverage --scene car --cloud \"" + (dir / "processed.ply").string() + "\"", "coverage-car");
  INFO(c.err);
  REQUIRE(c.status == 0);
  const double cp = std::stod(c.out);
  CHECK(cp > 0.05);
  CHECK(cp < 0.7);
  const auto cj = runCli("coverage --scene car --json --cloud \"" + (dir / "processed.ply").string() + "\"",
                         "coverage-car-json");
  REQUIRE(cj.status == 0);
  const auto k = nlohmann::json::parse(cj.out);
  CHECK(k["coverage"].get<double>() == cp);
  CHECK(k["ground_truth"].get<std::size_t>() > 10000);
  CHECK(k["coverage"].get<double>() ==
        Approx(static_cast<double>(k["observed"].get<std::size_t>()) / k["ground_truth"].get<double>()));
  CHECK_FALSE(k.contains("facing"));

  // Split by the way the surface faces, and what was missed written out: one side of the car is seen.
  const auto missed = dir / "missed.ply";
  const auto cf = runCli("coverage --scene car --json --by-facing --missed \"" + missed.string() +
                             "\" --cloud \"" + (dir / "processed.ply").string() + "\"",
                         "coverage-car-facing");
  INFO(cf.err);
  REQUIRE(cf.status == 0);
  const auto f = nlohmann::json::parse(cf.out);
  CHECK(f["coverage"].get<double>() == cp);
  std::size_t gt = 0, seen = 0;
  for (const char* name : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
    INFO(name);
    REQUIRE(f["facing"].contains(name));
    gt += f["facing"][name]["ground_truth"].get<std::size_t>();
    seen += f["facing"][name]["observed"].get<std::size_t>();
  }
  CHECK(gt == k["ground_truth"].get<std::size_t>());
  CHECK(seen == k["observed"].get<std::size_t>());
  // The robot stood at y = -4.9: the car's -y side is seen far better than its +y side.
  CHECK(f["facing"]["-y"]["coverage"].get<double>() > 0.5);
  CHECK(f["facing"]["-y"]["coverage"].get<double>() > 3.0 * f["facing"]["+y"]["coverage"].get<double>());
  CHECK(vantage::io::readPointCloud(missed.string()).size() ==
        k["ground_truth"].get<std::size_t>() - k["observed"].get<std::size_t>());
  const auto text = runCli("coverage --scene car --by-facing --cloud \"" + (dir / "processed.ply").string() + "\"",
                           "coverage-car-facing-text");
  REQUIRE(text.status == 0);
  CHECK(std::stod(text.out) == cp);  // the first line stays c_p
  CHECK(std::count(text.out.begin(), text.out.end(), '\n') == 7);
  CHECK(text.out.find("\n-y ") != std::string::npos);
}

TEST_CASE("vantage scan and coverage reject bad input in one line with status 2", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-scan-bad");
  vantage::test::writeFile(dir / "file", "not a directory\n");
  vantage::test::writeFile(dir / "empty.ply", "");
  vantage::test::writeFile(dir / "ok.txt", "0 -0.9 0.7\n");
  const std::string out = " --out \"" + (dir / "out").string() + "\"";
  for (const std::string& args : std::vector<std::string>{
           "scan --scene nosuchscene --pose 0,-4,0" + out,
           "scan --scene car --pose 1,2" + out,
           "scan --scene car --pose a,b,c" + out,
           "scan --scene car --pose nan,0,0" + out,
           "scan --scene car --pose 0,0,inf" + out,
           "scan --scene facade --pose 100,0,0" + out,  // off the facade's terrain (no plane): no ground
           "scan --scene car --pose 0,-4,0 --out \"" + (dir / "file" / "sub").string() + "\"",
           "scan --scene car --pose 0,-4,0",
           "coverage --scene nosuchscene --cloud \"" + (dir / "ok.txt").string() + "\"",
           "coverage --scene car --cloud \"" + (dir / "missing.ply").string() + "\"",
           "coverage --scene car --cloud \"" + (dir / "empty.ply").string() + "\"",
           "coverage --scene car",
           "coverage --scene car --cloud \"" + (dir / "ok.txt").string() + "\" --missed \"" +
               (dir / "missed.xyz").string() + "\"",
       })
    checkOneLineError(args, "scan-bad");
  CHECK_FALSE(std::filesystem::exists(dir / "out"));  // nothing written before the input was checked

  const auto ok =
      runCli("coverage --scene car --cloud \"" + (dir / "ok.txt").string() + "\"", "coverage-one");
  REQUIRE(ok.status == 0);
  const double cp = std::stod(ok.out);
  CHECK(cp > 0.0);  // one point on the car's side observes the samples around it
  CHECK(cp < 0.001);
}

TEST_CASE("vantage scan writes the same files for 1 and 2 threads", "[determinism]") {
  const auto dir = vantage::test::scratchDir("cli-scan-threads");
  for (const char* t : {"1", "2"}) {
    const auto r = runCli(std::string("scan --scene car --pose -4.5,1,-0.3 --seed 3 --threads ") + t +
                              " --out \"" + (dir / t).string() + "\"",
                          std::string("scan-threads-") + t);
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  for (const char* f : {"sweep.ply", "processed.ply", "map.ot", "map.bt"}) {
    INFO(f);
    const std::string one = vantage::test::readFile(dir / "1" / f);
    CHECK(one.size() > 1000);
    CHECK(one == vantage::test::readFile(dir / "2" / f));
  }
}

TEST_CASE("vantage survey maps a scene from several poses as a mission maps its scans", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-survey");
  const std::vector<vantage::Pose2> poses{{-5.0, 0.5, 0.0}, {0.3, 4.0, -1.5}, {5.5, -1.0, 3.0}};
  std::string flags;
  for (const auto& p : poses)
    flags += " --pose=" + std::to_string(p.x) + "," + std::to_string(p.y) + "," + std::to_string(p.yaw);
  for (const char* t : {"1", "2"}) {
    const auto r = runCli("survey --scene car" + flags + " --seed 3 --threads " + t + " --out \"" +
                              (dir / (std::string("survey") + t + ".ot")).string() + "\"",
                          std::string("survey-car-") + t);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["scene"] == "car");
    CHECK(j["scans"] == 3);
    CHECK(j["seed"] == 3);
    const std::int64_t rays = j["rays"], returns = j["returns"], voids = j["void_rays"];
    CHECK(rays == 3 * 1152000);
    CHECK(returns + voids == rays);
    CHECK(j["processed_points"].get<std::int64_t>() < returns);
    CHECK(j["map"]["leaves"].get<std::size_t>() > 0);
  }
  // The same bytes on any thread count, and the map of a mission that took those scans (its sweeps
  // are functions of pose, seed and scan number), void rays, robot volume and all.
  const std::string one = vantage::test::readFile(dir / "survey1.ot");
  CHECK(vantage::test::readFile(dir / "survey2.ot") == one);
  const vantage::Scene scene = vantage::builtinScene("car");
  const vantage::LidarSimulator lidar(scene, vantage::LidarOptions{}, 2);
  vantage::MissionOptions o;
  o.threads = 2;
  o.sensor_height = vantage::LidarOptions{}.mount_height;
  vantage::Mission mission(o, scene.roi());
  for (std::size_t k = 0; k < poses.size(); ++k) mission.replayScan(lidar.simulate(poses[k], 3, k), poses[k]);
  mission.map().save((dir / "mission.ot").string());
  CHECK(vantage::test::readFile(dir / "mission.ot") == one);
  // As .bt: what OctoMap's writeBinary writes of that map (its maximum likelihood, pruned).
  const auto bt = runCli("survey --scene car" + flags + " --seed 3 --out \"" + (dir / "survey.bt").string() + "\"",
                         "survey-car-bt");
  INFO(bt.err);
  REQUIRE(bt.status == 0);
  octomap::OcTree ml(mission.map().tree());
  std::ostringstream expected;
  REQUIRE(ml.writeBinary(expected));
  CHECK(vantage::test::readFile(dir / "survey.bt") == expected.str());
  const auto jb = nlohmann::json::parse(bt.out);
  CHECK(jb["map"]["leaves"].get<std::size_t>() == mission.map().leafCount());
  CHECK(jb["map"]["leaves_written"].get<std::size_t>() == ml.getNumLeafNodes());
  CHECK(jb["map"]["leaves_written"].get<std::size_t>() < mission.map().leafCount());
  // A configuration file's map keys apply: without void rays clearing, less is known.
  vantage::test::writeFile(dir / "no-void.yaml", "map:\n  clear_void_rays: false\n");
  const auto r = runCli("survey --scene car" + flags + " --seed 3 --config \"" + (dir / "no-void.yaml").string() +
                            "\" --out \"" + (dir / "no-void.bt").string() + "\"",
                        "survey-car-no-void");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto all = vantage::OccupancyMap::load((dir / "survey1.ot").string());
  const auto fewer = vantage::OccupancyMap::load((dir / "no-void.bt").string());
  CHECK(fewer.leafCount() < all.leafCount());
}

TEST_CASE("vantage survey rejects bad input in one line with status 2, before any work", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-survey-bad");
  vantage::test::writeFile(dir / "file", "not a directory\n");
  vantage::test::writeFile(dir / "bad.yaml", "map:\n  resolution: fine\n");
  const std::string out = " --out \"" + (dir / "map.bt").string() + "\"";
  for (const std::string& args : std::vector<std::string>{
           "survey --scene nosuchscene --pose 0,-4,0" + out,
           "survey --scene car" + out,
           "survey --scene car --pose 1,2" + out,
           "survey --scene car --pose 0,-4,0 --pose nan,0,0" + out,
           "survey --scene facade --pose 0,-5,0 --pose 100,0,0" + out,  // off the facade's terrain: no ground
           "survey --scene car --pose 0,-4,0 --seed -1" + out,
           "survey --scene car --pose 0,-4,0 --config \"" + (dir / "bad.yaml").string() + "\"" + out,
           "survey --scene car --pose 0,-4,0 --config \"" + (dir / "missing.yaml").string() + "\"" + out,
           "survey --scene car --pose 0,-4,0 --out \"" + (dir / "map.ply").string() + "\"",
           "survey --scene car --pose 0,-4,0 --out \"" + (dir / "file" / "map.bt").string() + "\"",
           "survey --scene car --pose 0,-4,0",
       })
    checkOneLineError(args, "survey-bad");
  CHECK_FALSE(std::filesystem::exists(dir / "map.bt"));
}
