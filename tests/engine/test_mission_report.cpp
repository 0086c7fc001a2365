// Mission report files from a hand-made result: every file is written and holds the numbers.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "vantage/engine/mission_result.hpp"

using namespace vantage;

namespace {
MissionResult sample() {
  MissionResult r;
  r.scene = "box";
  r.gain = "oa";
  r.planner = "nbv";
  r.seed = 3;
  r.threads = 2;
  r.roi = {{-2, -2, 0}, {2, 2, 2}};
  r.object.vertices = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 1}};
  r.object.triangles = {{0, 1, 2}};
  for (int i = 1; i <= 3; ++i) {
    ScanRecord s;
    s.index = i;
    s.pose = {double(i), 0.0, 0.0};
    s.coverage = 0.2 * i;
    s.decided = i < 3;
    s.u_best = 10.0 / i;
    r.scans.push_back(s);
  }
  r.path = {{1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  r.distance_m = 2.0;
  r.coverage = 0.6;
  r.terminated_by = "utility_threshold";
  r.rays_per_candidate = 39600;
  r.candidates = 150;
  r.terrain.nx = 4;
  r.terrain.ny = 3;
  r.terrain.x0 = -2;
  r.terrain.y0 = -2;
  r.terrain.cell = 1.0;
  r.terrain.height.assign(12, 0.0f);
  r.terrain.height[5] = NAN;
  r.terrain.state.assign(12, 1);
  return r;
}
}  // namespace

TEST_CASE("mission report writes every file with the result's numbers", "[unit]") {
  const auto dir = test::scratchDir("mission-report");
  writeMissionReport(sample(), dir.string());
  for (const char* f :
       {"metrics.json", "scans.csv", "path.csv", "path.ply", "coverage.svg", "topdown.svg", "report.html"})
    CHECK(std::filesystem::file_size(dir / f) > 0);
  const auto j = nlohmann::json::parse(test::readFile(dir / "metrics.json"));
  CHECK(j["scene"] == "box");
  CHECK(j["scans"] == 3);
  CHECK(j["coverage"] == 0.6);
  CHECK(j["terminated_by"] == "utility_threshold");
  CHECK(j["rays_per_candidate"] == 39600);
  CHECK(j["coverage_per_scan"].size() == 3);
  const std::string csv = test::readFile(dir / "scans.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 4);  // header + 3 scans
  CHECK_THAT(test::readFile(dir / "path.ply"), Catch::Contains("element edge 2"));
  CHECK_THAT(test::readFile(dir / "report.html"), Catch::Contains("utility_threshold"));
  CHECK_THAT(test::readFile(dir / "topdown.svg"), Catch::Contains("data:image/png;base64,"));
}

TEST_CASE("mission report refuses an unwritable directory", "[unit]") {
  CHECK_THROWS(writeMissionReport(sample(), "/proc/vantage-cannot-write-here"));
}
