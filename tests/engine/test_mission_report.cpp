// Mission report files from a hand-made result: every file is written and holds the numbers.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <regex>

#include "test_util.hpp"
#include "vantage/engine/mission_result.hpp"
#include "vantage/engine/simulation.hpp"
#include "vantage/kernels/error.hpp"

using namespace vantage;
using vantage::test::count;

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
    s.rule_held = i == 2;
    s.spread = i == 2;
    s.transit = i == 2;  // scan 2: a walk to the goal (5, 6) that stalled short of it
    if (s.transit) s.far_goal = {5.0, 6.0, 0.0};
    s.stalled = i == 2;
    s.stall_view = i == 2;  // and goals.stall_view took the view from the stop
    r.scans.push_back(s);
  }
  r.path = {{1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  r.distance_m = 2.0;
  r.coverage = 0.6;
  r.terminated_by = "utility_threshold";
  r.rays_per_candidate = 39600;
  r.frontier_far_m = 4.5;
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

/// A long mission over a small patch: 40 scans on a tight spiral 1.5 m across inside a 20 m ROI,
/// with 150 candidates round it.
MissionResult crowded() {
  MissionResult r = sample();
  r.roi = {{-10, -10, 0}, {10, 10, 3}};
  r.scans.clear();
  r.path.clear();
  for (int i = 1; i <= 40; ++i) {
    ScanRecord s;
    s.index = i;
    const double a = 0.7 * i, rad = 0.02 * i;
    s.pose = {rad * std::cos(a), rad * std::sin(a), a};
    s.coverage = 0.01 * i;
    s.decided = i < 40;
    r.scans.push_back(s);
    r.path.push_back(s.pose);
  }
  for (int k = 0; k < 150; ++k)
    r.last_candidates.push_back({{-6.0 + 0.08 * k, 4.0 * std::sin(0.3 * k), 0.0}, double(k % 7), 1.0});
  return r;
}

struct Box {
  double x0, y0, x1, y1;
};

std::vector<Box> labelBoxes(const std::string& svg) {
  std::vector<Box> out;
  const std::regex re(
      R"re(<rect class="label" x="([-0-9.]+)" y="([-0-9.]+)" width="([0-9.]+)" height="([0-9.]+)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]);
    out.push_back({x, y, x + std::stod((*it)[3]), y + std::stod((*it)[4])});
  }
  return out;
}

/// Centres of the scan markers (white or green discs with a dark outline) drawn before `end`.
std::vector<std::pair<double, double>> scanMarkers(const std::string& svg, std::size_t end) {
  std::vector<std::pair<double, double>> out;
  const std::regex re(
      R"re(<circle cx="([-0-9.]+)" cy="([-0-9.]+)" r="[0-9.]+" fill="#[0-9a-f]+" stroke="#222222")re");
  const std::string head = svg.substr(0, end);
  for (auto it = std::sregex_iterator(head.begin(), head.end(), re); it != std::sregex_iterator(); ++it)
    out.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  return out;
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
  CHECK(j["frontier_far_m"] == 4.5);
  CHECK(j["coverage_per_scan"].size() == 3);
  const std::string csv = test::readFile(dir / "scans.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 4);  // header + 3 scans
  CHECK_THAT(test::readFile(dir / "path.ply"), Catch::Contains("element edge 2"));
  CHECK_THAT(test::readFile(dir / "report.html"), Catch::Contains("utility_threshold"));
  // How each view was chosen: by its utility, by its bearing once the rule held, or on a walk that
  // stalled.
  CHECK_THAT(test::readFile(dir / "report.html"), Catch::Contains("<td>utility</td>"));
  CHECK_THAT(test::readFile(dir / "report.html"),
             Catch::Contains("<td>spread, stalled, viewed, rule held</td>"));
  CHECK_THAT(csv, Catch::Contains(",0,,,0,0,0,0,0,0\n2,"));  // scan 1: no transit, no goal, none of the rules
  // scan 2: transit to (5, 6), rule held, spread, stalled, the stall's view taken
  CHECK_THAT(csv, Catch::Contains(",1,5,6,1,1,1,1,0,0\n3,"));
  CHECK_THAT(test::readFile(dir / "topdown.svg"), Catch::Contains("data:image/png;base64,"));
}

TEST_CASE("mission report refuses an unwritable directory", "[unit]") {
  CHECK_THROWS(writeMissionReport(sample(), "/proc/vantage-cannot-write-here"));
}

TEST_CASE("top-down view labels every scan of a short mission, with a legend", "[unit]") {
  const auto dir = test::scratchDir("mission-report-short");
  writeMissionReport(sample(), dir.string());
  const std::string svg = test::readFile(dir / "topdown.svg");
  const auto boxes = labelBoxes(svg);
  CHECK(boxes.size() == 3);
  for (const char* n : {">1</text>", ">2</text>", ">3</text>"}) CHECK(count(svg, n) == 1);
  CHECK_THAT(svg, Catch::Contains("after 3 scans, 2.0 m walked"));
  CHECK_THAT(svg, !Catch::Contains("would overlap"));
  for (const char* item : {"path walked", "scans, numbered", "object (projected)", "region of interest",
                           "last candidates, utility low to high", "elevation low to high"})
    CHECK_THAT(svg, Catch::Contains(item));
}

TEST_CASE(
    "top-down view of a crowded 40-scan mission: no label overlaps another or a marker, and the "
    "path is drawn over the markers",
    "[unit]") {
  const auto dir = test::scratchDir("mission-report-crowded");
  const MissionResult r = crowded();
  writeMissionReport(r, dir.string());
  const std::string svg = test::readFile(dir / "topdown.svg");

  const auto boxes = labelBoxes(svg);
  REQUIRE(boxes.size() >= 2);
  CHECK(boxes.size() < 40);  // so crowded that some labels must go
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      INFO("labels " << i << " and " << j);
      const Box &a = boxes[i], &b = boxes[j];
      CHECK_FALSE((a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1));
    }
  // The first and the last scans are always numbered, and the title says how many are.
  CHECK(count(svg, ">1</text>") == 1);
  CHECK(count(svg, ">40</text>") == 1);
  CHECK_THAT(svg, Catch::Contains("(" + std::to_string(boxes.size()) +
                                  " scans numbered, the others would overlap)"));

  // Drawing order: candidates, then scan markers, then the path, then the labels.
  const std::size_t first_label = svg.find("<rect class=\"label\"");
  const std::size_t path = svg.find("<polyline points=");
  REQUIRE(path != std::string::npos);
  CHECK_THAT(svg.substr(path, svg.find('>', path) - path), Catch::Contains("stroke=\"#ff7f0e\""));
  CHECK(path < first_label);
  CHECK(count(svg, "<circle", path) == r.last_candidates.size() + r.scans.size());
  CHECK(count(svg, "<circle", first_label) == count(svg, "<circle", path));
  const auto markers = scanMarkers(svg, path);
  REQUIRE(markers.size() == r.scans.size());
  for (const auto& [cx, cy] : markers)
    for (const Box& b : boxes) CHECK_FALSE((cx > b.x0 && cx < b.x1 && cy > b.y0 && cy < b.y1));
}

TEST_CASE("simulation checkpoint: JSON reads back bit for bit; anything else is an InputError", "[unit]") {
  vantage::SimulationCheckpoint c;
  c.scene = "/data/my scene.yaml";
  c.configuration = "mission:\n  seed: 7\n";
  vantage::ScanRecord s;
  s.index = 1;
  s.pose = {0.1, -2.0 / 3.0, 3.141592653589793};
  s.coverage = 0.30066740965630323;
  s.returns = 597034;
  s.processed = 319131;
  s.decided = true;
  s.candidates = 150;
  s.u_best = 487.92591228869293;
  s.gain = 1e-300;
  s.next = {-1.8051928002854147, 4.8115554982224378, -2.9345250017014122};
  s.path_length = 5.7791712208205812;
  s.t_nbv_s = 0.339;
  s.transit = true;
  s.far_goal = {0.10862067650104379, -6.8999999761581421, 0.0};
  c.scans = {s, s};
  c.scans[1].index = 2;
  c.scans[1].coverage = std::numeric_limits<double>::quiet_NaN();  // not evaluated
  c.path = {{-5, 0, 0}, {-1.8051928002854147, 4.8115554982224378, 2.9}};
  c.distance_m = 5.7791712208205812;
  c.next = c.path.back();
  c.decisions = 2;
  c.last_candidates = {{{1, 2, 3}, 4.5, 6.25}};
  c.mission.first_best_utility = 487.92591228869293;
  c.mission.low_decisions = 1;
  c.mission.committed_goal = Eigen::Vector2d(0.1, -6.9);
  c.mission.circle_next = 3;
  c.mission.unresolved = {{{-32768, 5, 32767}, 0.25}, {{1, 2, 3}, 0.0625}};
  c.mission.transit_records = {{0.1, -6.9, 4.0000000000000009}, {-3.5, 2.0, 1e-3}};
  const std::string text = vantage::checkpointJson(c);
  const auto back = vantage::parseCheckpoint(text, "cp.json");
  CHECK(vantage::checkpointJson(back) == text);
  CHECK(back.scene == c.scene);
  REQUIRE(back.scans.size() == 2);
  CHECK(back.scans[0].u_best == s.u_best);
  CHECK(back.scans[0].gain == 1e-300);
  CHECK(back.scans[0].pose.y == -2.0 / 3.0);
  CHECK(std::isnan(back.scans[1].coverage));
  CHECK(back.mission.committed_goal->y() == -6.9);
  CHECK(back.mission.unresolved == c.mission.unresolved);
  CHECK(back.mission.transit_records == c.mission.transit_records);
  vantage::SimulationCheckpoint empty;
  empty.path = {{0, 0, 0}};
  CHECK_FALSE(vantage::parseCheckpoint(vantage::checkpointJson(empty), "empty.json").mission.first_best_utility);

  for (const std::string& bad : {std::string(""), text.substr(0, text.size() / 2), std::string("[1, 2]"),
                                std::string("{\"format\": \"vantage-simulation-checkpoint\", \"version\": 2}"),
                                std::string("{\"format\": \"vantage-simulation-checkpoint\", \"version\": 1}")}) {
    INFO(bad.substr(0, 80));
    CHECK_THROWS_AS(vantage::parseCheckpoint(bad, "bad.json"), vantage::InputError);
  }
  std::string negative = text;
  negative.replace(negative.find("\"low_decisions\":1"), 17, "\"low_decisions\":-1");
  CHECK_THROWS_WITH(vantage::parseCheckpoint(negative, "neg.json"), Catch::Contains("neg.json"));
}
