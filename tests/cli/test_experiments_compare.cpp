// `vantage experiments compare` end to end on tiny missions: runs.csv (one row per run, baselines at
// the NBV run's number of scans, coverage per scan), summary.md against runs.csv, one coverage chart
// per scene with a line per planner, fixed budgets against circles of as many scans, repeated
// configurations, the same outputs for any thread count, and bad input refused before any run.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace fs = std::filesystem;
using vantage::test::count;
using vantage::test::quoted;

namespace {

/// A cheaper mission than the defaults (6° rays, 10 candidates, a coarse LiDAR) so a run takes a
/// fraction of a second; the loop and decision rules are the same.
/// `ig_extra` and `extra` are more YAML lines inside `ig:` and at the top level.
std::string tinyConfig(const std::string& ig_extra = "", const std::string& extra = "") {
  return "ig:\n  angular_step_deg: 6\n" + ig_extra +
         "rrt:\n  candidates: 10\n  path_iterations: 50\n"
         "lidar:\n  revolutions: 4\n  firings_per_revolution: 600\n" +
         extra;
}

/// A scene file whose object is a 1.2 x 0.8 x 0.8 m box (a crate): a small ROI, so runs are quick.
fs::path writeCrateScene(const fs::path& dir) {
  vantage::test::writeFile(dir / "crate.obj",
                           "v -0.6 -0.4 0\nv 0.6 -0.4 0\nv 0.6 0.4 0\nv -0.6 0.4 0\n"
                           "v -0.6 -0.4 0.8\nv 0.6 -0.4 0.8\nv 0.6 0.4 0.8\nv -0.6 0.4 0.8\n"
                           "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                           "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  vantage::test::writeFile(dir / "crate.yaml",
                           "name: crate\nobject:\n  mesh: crate.obj\nstart: [-3, 0, 0]\n");
  return dir / "crate.yaml";
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

struct Run {
  std::string scene, config, gain, planner, terminated_by;
  int seed = 0, scans = 0;
  double coverage = 0, distance = 0, t_nbv = 0, bound = 0;
  std::vector<double> per_scan;
};

const char* kHeader =
    "scene,config,gain,planner,seed,coverage_pct,distance_m,scans,terminated_by,t_nbv_s,t_planning_s,t_all_s,"
    "rays_per_candidate,collisions,min_clearance_m,coverage_per_scan_pct,bound_pct,normalised_pct,"
    "walked_per_scan_m";

std::vector<Run> readRuns(const fs::path& csv) {
  const auto ls = lines(vantage::test::readFile(csv));
  REQUIRE(!ls.empty());
  CHECK(ls.front() == kHeader);
  std::vector<Run> runs;
  for (std::size_t i = 1; i < ls.size(); ++i) {
    const auto f = split(ls[i], ',');
    REQUIRE(f.size() == 19);
    Run r;
    r.scene = f[0], r.config = f[1], r.gain = f[2], r.planner = f[3];
    r.seed = std::stoi(f[4]);
    r.coverage = std::stod(f[5]);
    r.distance = std::stod(f[6]);
    r.scans = std::stoi(f[7]);
    r.terminated_by = f[8];
    r.t_nbv = std::stod(f[9]);
    CHECK(std::stoi(f[12]) > 0);  // rays per candidate
    CHECK(f[13] == "0");  // no walked state touches the scene
    CHECK(std::stod(f[14]) >= 0.0);
    for (const auto& c : split(f[15], ';')) r.per_scan.push_back(std::stod(c));
    // The scene's ground-visible bound, the normalised coverage, the distance walked before each scan.
    const double bound = r.bound = std::stod(f[16]);
    CHECK(bound > 0.0);
    CHECK(bound <= 100.0);
    CHECK(std::stod(f[17]) == Approx(100.0 * r.coverage / bound).margin(1e-3));
    std::vector<double> walked;
    for (const auto& d : split(f[18], ';')) walked.push_back(std::stod(d));
    CHECK(walked.size() == r.per_scan.size());
    CHECK(walked.front() == 0.0);
    CHECK(std::is_sorted(walked.begin(), walked.end()));
    CHECK(walked.back() <= r.distance + 1e-3);
    runs.push_back(r);
  }
  return runs;
}

/// Cells of the Markdown table rows (lines starting with "| ") with `cells` cells, in order.
std::vector<std::vector<std::string>> tableRows(const std::string& md, std::size_t cells) {
  std::vector<std::vector<std::string>> out;
  for (const auto& line : lines(md)) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> row;
    for (const auto& c : split(line.substr(1, line.size() - 2), '|')) {
      const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      row.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    if (row.size() == cells && row[0] != "scene") out.push_back(row);
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

TEST_CASE("vantage experiments compare runs every combination and summarises it against its runs",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-compare");
  vantage::test::writeFile(dir / "tiny.yaml", tinyConfig());
  const fs::path crate = writeCrateScene(dir);
  const fs::path out = dir / "c";
  const auto r = vantage::test::runCli("experiments compare --scenes car," + quoted(crate) +
                                           " --seeds 1,2 --max-scans 2 --ceiling 3 --threads 2 --config " +
                                           quoted(dir / "tiny.yaml") + " --out " + quoted(out),
                                       "compare");
  INFO(r.err);
  REQUIRE(r.status == 0);
  // One progress line per run: 2 scenes x 2 seeds x (nbv, circle, random, circle3).
  CHECK_THAT(r.out, Catch::Contains("[1/16] car tiny oa nbv seed 1: c_p ") &&
                        Catch::Contains("[16/16] crate tiny oa circle3 seed 2: c_p "));
  CHECK(count(r.out, "/16] ") == 16);

  // runs.csv: every combination once, in the configuration's own gain (oa by default).
  const auto runs = readRuns(out / "runs.csv");
  REQUIRE(runs.size() == 16);
  std::set<std::string> ids;
  std::map<std::string, int> nbv_scans;
  for (const auto& run : runs) {
    ids.insert(run.scene + "/" + run.planner + "/" + std::to_string(run.seed));
    CHECK(run.config == "tiny");
    CHECK(run.gain == "oa");
    if (run.planner == "nbv") nbv_scans[run.scene + std::to_string(run.seed)] = run.scans;
  }
  CHECK(ids.size() == 16);
  for (const auto& run : runs) {
    INFO(run.scene << " " << run.planner << " seed " << run.seed);
    CHECK((run.scene == "car" || run.scene == "crate"));
    CHECK((run.seed == 1 || run.seed == 2));
    CHECK(run.coverage > 0.0);
    CHECK(run.coverage <= 100.0);
    CHECK(run.distance >= 0.0);
    REQUIRE(run.per_scan.size() == static_cast<std::size_t>(run.scans));
    CHECK(run.per_scan.back() == Approx(run.coverage).margin(1e-9));
    CHECK(std::is_sorted(run.per_scan.begin(), run.per_scan.end()));  // the cloud only grows
    if (run.planner == "nbv") CHECK(run.scans <= 2);
    if (run.planner == "circle" || run.planner == "random")
      CHECK(run.scans == nbv_scans.at(run.scene + std::to_string(run.seed)));
    if (run.planner == "circle3") CHECK(run.scans == 3);
    // Each run keeps its report folder; its metrics are the row's.
    const fs::path folder =
        out / "runs" / (run.scene + "-tiny-oa-" + run.planner + "-s" + std::to_string(run.seed));
    REQUIRE(fs::is_regular_file(folder / "metrics.json"));
    CHECK(fs::is_regular_file(folder / "report.html"));
    const auto m = nlohmann::json::parse(vantage::test::readFile(folder / "metrics.json"));
    CHECK(100.0 * m["coverage"].get<double>() == Approx(run.coverage).margin(1e-4));
    CHECK(m["scans"].get<int>() == run.scans);
    CHECK(m["planner"] == (run.planner == "circle3" ? "circle" : run.planner));
    CHECK(100.0 * m["ground_bound"].get<double>() == Approx(run.bound).margin(1e-3));
    CHECK(m["normalised_coverage"].get<double>() == Approx(run.coverage / run.bound).margin(1e-5));
  }

  // summary.md: one row per (scene, planner) in the documented order, with mean / min / max that
  // follow from runs.csv.
  const std::string summary = vantage::test::readFile(out / "summary.md");
  const auto rows = tableRows(summary, 17);
  REQUIRE(rows.size() == 8);
  const std::vector<std::string> planners = {"nbv", "circle", "random", "circle3"};
  std::map<std::string, double> mean_cp;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    INFO(summary);
    CHECK(row[0] == (i < 4 ? "car" : "crate"));
    CHECK(row[1] == planners[i % 4]);
    CHECK(row[2] == "oa");
    CHECK(row[3] == "tiny");
    CHECK(row[4] == "2");
    std::vector<double> cp, dt, ns, tn;
    for (const auto& run : runs)
      if (run.scene == row[0] && run.planner == row[1]) {
        cp.push_back(run.coverage);
        dt.push_back(run.distance);
        ns.push_back(run.scans);
        tn.push_back(run.t_nbv);
      }
    REQUIRE(cp.size() == 2);
    mean_cp[row[0] + row[1]] = mean(cp);
    auto near = [&](std::size_t cell, double v, double tol) {
      CHECK(std::stod(row[cell]) == Approx(v).margin(tol));
    };
    near(5, mean(cp), 0.006);
    near(6, *std::min_element(cp.begin(), cp.end()), 0.006);
    near(7, *std::max_element(cp.begin(), cp.end()), 0.006);
    near(8, mean(dt), 0.006);
    near(9, *std::min_element(dt.begin(), dt.end()), 0.006);
    near(10, *std::max_element(dt.begin(), dt.end()), 0.006);
    near(11, mean(ns), 1e-9);
    near(12, *std::min_element(ns.begin(), ns.end()), 1e-9);
    near(13, *std::max_element(ns.begin(), ns.end()), 1e-9);
    near(14, mean(tn), 0.0011);
    near(15, *std::min_element(tn.begin(), tn.end()), 0.0006);
    near(16, *std::max_element(tn.begin(), tn.end()), 0.0006);
  }
  // The verdict: NBV against the circle, and its place between random and the ceiling.
  const auto verdict = tableRows(summary, 9);
  REQUIRE(verdict.size() == 2);
  for (const auto& row : verdict) {
    const std::string& s = row[0];
    CHECK(row[1] == "tiny");
    CHECK(row[2] == "oa");
    CHECK(std::stod(row[3]) == Approx(mean_cp[s + "nbv"]).margin(0.006));
    CHECK(std::stod(row[4]) == Approx(mean_cp[s + "circle"]).margin(0.006));
    CHECK(std::stod(row[5]) == Approx(mean_cp[s + "random"]).margin(0.006));
    CHECK(std::stod(row[6]) == Approx(mean_cp[s + "circle3"]).margin(0.006));
    CHECK(std::stod(row[7]) == Approx(mean_cp[s + "nbv"] - mean_cp[s + "circle"]).margin(0.006));
    const double fraction =
        (mean_cp[s + "nbv"] - mean_cp[s + "random"]) / (mean_cp[s + "circle3"] - mean_cp[s + "random"]);
    CHECK(std::stod(row[8]) == Approx(fraction).margin(0.006 + 0.01 * std::abs(fraction)));
  }
  CHECK(verdict[0][0] == "car");
  CHECK(verdict[1][0] == "crate");

  // The normalised coverage and the cost: B from runs.csv's bound, distances and mission times
  // (0.5 m/s, 20 s a scan) from its runs; no budgets, so no time to reach.
  const auto cost = tableRows(summary, 13);
  REQUIRE(cost.size() == 2);
  for (const auto& row : cost) {
    const std::string& s = row[0];
    INFO(s);
    std::vector<double> d_nbv, d_circle, t_nbv, t_circle;
    double bound = 0.0;
    for (const auto& run : runs) {
      if (run.scene != s) continue;
      bound = run.bound;
      const double t = run.distance / 0.5 + 20.0 * run.scans;
      if (run.planner == "nbv") d_nbv.push_back(run.distance), t_nbv.push_back(t);
      if (run.planner == "circle") d_circle.push_back(run.distance), t_circle.push_back(t);
    }
    CHECK(std::stod(row[3]) == Approx(bound).margin(0.006));
    CHECK(std::stod(row[4]) == Approx(100.0 * mean_cp[s + "nbv"] / bound).margin(0.01));
    CHECK(std::stod(row[5]) == Approx(100.0 * mean_cp[s + "circle"] / bound).margin(0.01));
    CHECK(std::stod(row[6]) == Approx(mean(d_nbv)).margin(0.06));
    CHECK(std::stod(row[7]) == Approx(mean(d_circle)).margin(0.06));
    if (mean(d_circle) > 0.5) CHECK(std::stod(row[8]) == Approx(mean(d_nbv) / mean(d_circle)).margin(0.01));
    const auto seconds = [](const std::string& hms) {
      return 3600.0 * std::stod(hms.substr(0, hms.find(':'))) + 60.0 * std::stod(hms.substr(hms.find(':') + 1, 2)) +
             std::stod(hms.substr(hms.rfind(':') + 1));
    };
    CHECK(seconds(row[9]) == Approx(mean(t_nbv)).margin(1.0));
    CHECK(seconds(row[10]) == Approx(mean(t_circle)).margin(1.0));
    CHECK(row[12] == "—");
  }
  // Each scene's chart against mission time, beside the one against scans.
  for (const char* scene : {"car", "crate"}) {
    const std::string svg = vantage::test::readFile(out / ("coverage_time_" + std::string(scene) + ".svg"));
    CHECK(count(svg, "<polyline") == 4);
    CHECK_THAT(svg, Catch::Contains("mission time"));
  }

  // One chart per scene, one line per planner, the averaging said in the note.
  for (const char* scene : {"car", "crate"}) {
    const std::string svg = vantage::test::readFile(out / ("coverage_" + std::string(scene) + ".svg"));
    INFO(scene);
    CHECK_THAT(svg, Catch::StartsWith("<svg"));
    CHECK(count(svg, "<polyline") == 4);
    for (const char* label : {">nbv<", ">circle<", ">random<", ">circle3 (ceiling)<"})
      CHECK_THAT(svg, Catch::Contains(label));
    CHECK_THAT(svg, Catch::Contains("keeps its final coverage"));
  }
}

TEST_CASE("vantage experiments compare --budgets sets circles of N scans against the NBV's first N",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-compare-budgets");
  vantage::test::writeFile(dir / "tiny.yaml", tinyConfig());
  const fs::path crate = writeCrateScene(dir);
  const fs::path out = dir / "c";
  // The budgets out of order and one of them the ceiling: each circle runs once.
  const auto r = vantage::test::runCli("experiments compare --quiet --scenes " + quoted(crate) +
                                           " --planners nbv,circle --seeds 1,2 --max-scans 3 --budgets 2,1 "
                                           "--ceiling 2 --threads 2 --config " +
                                           quoted(dir / "tiny.yaml") + " --out " + quoted(out),
                                       "compare-budgets");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto runs = readRuns(out / "runs.csv");
  REQUIRE(runs.size() == 8);  // 2 seeds x (nbv, circle, circle1, circle2)
  std::map<std::string, const Run*> by;
  for (const auto& run : runs) by[run.planner + "/" + std::to_string(run.seed)] = &run;
  REQUIRE(by.size() == 8);
  for (int seed : {1, 2})
    for (int n : {1, 2}) {
      const Run& c = *by.at("circle" + std::to_string(n) + "/" + std::to_string(seed));
      CHECK(c.scans == n);
      // A circle's first scan is the start's, as the NBV's is.
      CHECK(c.per_scan.front() ==
            Approx(by.at("nbv/" + std::to_string(seed))->per_scan.front()).margin(1e-9));
    }

  const std::string summary = vantage::test::readFile(out / "summary.md");
  INFO(summary);
  CHECK_THAT(summary, Catch::Contains("## Fixed budgets"));
  const auto rows = tableRows(summary, 10);
  REQUIRE(rows.size() == 2);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const int budget = static_cast<int>(i) + 1;  // in increasing order
    CHECK(row[0] == "crate");
    CHECK(row[1] == "tiny");
    CHECK(row[2] == "oa");
    CHECK(row[3] == std::to_string(budget));
    CHECK(row[4] == "2");
    std::vector<double> nbv, circle;
    int wins = 0, ended = 0;
    for (int seed : {1, 2}) {
      const Run& n = *by.at("nbv/" + std::to_string(seed));
      const Run& c = *by.at("circle" + std::to_string(budget) + "/" + std::to_string(seed));
      const double at = n.per_scan[static_cast<std::size_t>(std::min(budget, n.scans)) - 1];
      nbv.push_back(at);
      circle.push_back(c.coverage);
      wins += at > c.coverage ? 1 : 0;
      ended += n.scans < budget ? 1 : 0;
    }
    CHECK(std::stod(row[5]) == Approx(mean(nbv)).margin(0.006));
    CHECK(std::stod(row[6]) == Approx(mean(circle)).margin(0.006));
    CHECK(std::stod(row[7]) == Approx(mean(nbv) - mean(circle)).margin(0.011));
    CHECK(row[8] == std::to_string(wins));
    CHECK(row[9] == std::to_string(ended));
  }

  // The circles' time to the NBV's final coverage, linear between the budgets around it.
  const auto cost = tableRows(summary, 13);
  REQUIRE(cost.size() == 1);
  {
    auto meanOf = [&](const std::string& planner, bool time) {
      double sum = 0.0;
      for (int seed : {1, 2}) {
        const Run& run = *by.at(planner + "/" + std::to_string(seed));
        sum += time ? run.distance / 0.5 + 20.0 * run.scans : run.coverage;
      }
      return sum / 2.0;
    };
    const double target = meanOf("nbv", false);
    const double c1 = meanOf("circle1", false), c2 = meanOf("circle2", false);
    const double t1 = meanOf("circle1", true), t2 = meanOf("circle2", true);
    std::string expected = "not reached";
    const auto hms = [](double t) {
      const long v = std::lround(t);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", v / 3600, (v / 60) % 60, v % 60);
      return std::string(buf);
    };
    if (c1 >= target) expected = hms(t1);
    else if (c2 >= target) expected = hms(t1 + (target - c1) / (c2 - c1) * (t2 - t1));
    INFO("target " << target << " circles " << c1 << " " << c2);
    // Within a second: the cells are the means of the printed runs.
    if (expected == "not reached" || cost[0][12] == "not reached") {
      CHECK(cost[0][12] == expected);
    } else {
      const auto seconds = [](const std::string& h) {
        return 3600.0 * std::stod(h.substr(0, h.find(':'))) + 60.0 * std::stod(h.substr(h.find(':') + 1, 2)) +
               std::stod(h.substr(h.rfind(':') + 1));
      };
      CHECK(seconds(cost[0][12]) == Approx(seconds(expected)).margin(1.0));
    }
  }

  // The chart: the NBV, the circle, the ceiling's curve, and the budgets' circles as one line.
  const std::string svg = vantage::test::readFile(out / "coverage_crate.svg");
  CHECK(count(svg, "<polyline") == 4);
  for (const char* label :
       {">nbv<", ">circle<", ">circle2 (ceiling)<", ">circle of N scans (N = the budget)<"})
    CHECK_THAT(svg, Catch::Contains(label));
}

TEST_CASE("vantage experiments compare: configuration columns, and baselines without NBV", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-compare-columns");
  // Two columns with their own gains (not forced to oa) and scan budgets: oa and 2 scans, rse and 3.
  vantage::test::writeFile(dir / "tiny_oa.yaml", tinyConfig("", "mission:\n  max_scans: 2\n"));
  vantage::test::writeFile(dir / "tiny_rse.yaml", tinyConfig("  gain: rse\n", "mission:\n  max_scans: 3\n"));
  const fs::path crate = writeCrateScene(dir);
  const fs::path out = dir / "c";
  const auto r = vantage::test::runCli("experiments compare --quiet --scenes " + quoted(crate) +
                                           " --planners random,circle --seeds 4 --config " +
                                           quoted(dir / "tiny_oa.yaml") + " --config " +
                                           quoted(dir / "tiny_rse.yaml") + " --out " + quoted(out),
                                       "compare-columns");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(count(r.out, "] crate ") == 0);  // --quiet: no progress lines
  const auto runs = readRuns(out / "runs.csv");
  REQUIRE(runs.size() == 4);
  // Planners in the fixed order, configurations as given; without NBV (and without --max-scans) the
  // baselines spend their configuration's scan budget.
  const std::vector<std::string> expected = {"tiny_oa/oa/circle", "tiny_oa/oa/random", "tiny_rse/rse/circle",
                                             "tiny_rse/rse/random"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    INFO(i);
    CHECK(runs[i].config + "/" + runs[i].gain + "/" + runs[i].planner == expected[i]);
    CHECK(runs[i].seed == 4);
    CHECK(runs[i].scans == (runs[i].config == "tiny_oa" ? 2 : 3));
    CHECK(runs[i].terminated_by == "scan_budget");
  }
  const std::string summary = vantage::test::readFile(out / "summary.md");
  CHECK(tableRows(summary, 17).size() == 4);
  CHECK_THAT(summary, !Catch::Contains("## Verdict"));  // needs both nbv and circle
  for (const char* chart : {"coverage_crate-tiny_oa-oa.svg", "coverage_crate-tiny_rse-rse.svg"}) {
    INFO(chart);
    CHECK(count(vantage::test::readFile(out / chart), "<polyline") == 2);
  }
}

TEST_CASE("vantage experiments compare runs the baselines at the NBV run's scans when it stops early",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-compare-early");
  // A utility threshold no candidate reaches, the growth rule off: NBV stops after its first scan,
  // well inside --max-scans.
  vantage::test::writeFile(dir / "stop.yaml",
                           tinyConfig("", "termination:\n  absolute: 1e12\n  patience: 1\n  growth: 0\n"));
  const fs::path crate = writeCrateScene(dir);
  const auto r = vantage::test::runCli("experiments compare --quiet --scenes " + quoted(crate) +
                                           " --seeds 1 --max-scans 3 --config " + quoted(dir / "stop.yaml") +
                                           " --out " + quoted(dir / "c"),
                                       "compare-early");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto runs = readRuns(dir / "c" / "runs.csv");
  REQUIRE(runs.size() == 3);
  CHECK(runs[0].planner == "nbv");
  CHECK(runs[0].terminated_by == "utility_threshold");
  CHECK(runs[0].scans == 1);
  for (std::size_t i = 1; i < 3; ++i) {
    CHECK(runs[i].planner == (i == 1 ? "circle" : "random"));
    CHECK(runs[i].scans == 1);
    CHECK(runs[i].terminated_by == "scan_budget");
  }
}

TEST_CASE("vantage experiments compare gives the same outputs for any thread count", "[determinism]") {
  const auto dir = vantage::test::scratchDir("cli-compare-threads");
  vantage::test::writeFile(dir / "tiny.yaml", tinyConfig());
  const fs::path crate = writeCrateScene(dir);
  for (const char* threads : {"1", "2"}) {
    const auto r = vantage::test::runCli("experiments compare --quiet --scenes " + quoted(crate) +
                                             " --planners nbv,circle --seeds 3 --max-scans 2 --ceiling 2 "
                                             "--config " +
                                             quoted(dir / "tiny.yaml") + " --threads " + threads + " --out " +
                                             quoted(dir / threads),
                                         std::string("compare-threads-") + threads);
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  // runs.csv without the t_* columns (10-12), summary.md without the t_nbv columns (the last three).
  auto untimedRuns = [&](const char* t) {
    std::string s;
    for (const auto& line : lines(vantage::test::readFile(dir / t / "runs.csv"))) {
      auto f = split(line, ',');
      REQUIRE(f.size() == 19);
      f.erase(f.begin() + 9, f.begin() + 12);
      for (const auto& x : f) s += x + ",";
      s += "\n";
    }
    return s;
  };
  auto untimedSummary = [&](const char* t) {
    std::string s;
    for (auto line : lines(vantage::test::readFile(dir / t / "summary.md"))) {
      if (line.rfind("| ", 0) == 0 && count(line, "|") == 18)
        for (int k = 0; k < 3; ++k) line = line.substr(0, line.rfind(" |", line.size() - 3));
      s += line + "\n";
    }
    return s;
  };
  CHECK(untimedRuns("1") == untimedRuns("2"));
  CHECK(count(untimedRuns("1"), "\n") == 4);  // header, nbv, circle, circle2
  CHECK(untimedSummary("1") == untimedSummary("2"));
  CHECK(vantage::test::readFile(dir / "1" / "coverage_crate.svg") ==
        vantage::test::readFile(dir / "2" / "coverage_crate.svg"));
#if defined(VANTAGE_CLI_MPI) && defined(VANTAGE_MPIEXEC)
  // mpirun -np 2: the (scene, configuration, gain, seed) groups shared out over two ranks, rank 0
  // writing the tables: the same as one process (two seeds, so each rank has runs).
  const std::string flags = " experiments compare --quiet --scenes " + quoted(crate) +
                            " --planners nbv,circle --seeds 3-4 --max-scans 2 --ceiling 2 --config " +
                            quoted(dir / "tiny.yaml") + " --threads 1 --out ";
  const auto one = vantage::test::runCli(flags + quoted(dir / "one"), "compare-mpi-one");
  REQUIRE(one.status == 0);
  const std::string cmd = std::string("\"") + VANTAGE_MPIEXEC + "\" --oversubscribe" +
                          (::geteuid() == 0 ? " --allow-run-as-root" : "") + " -np 2 \"" + VANTAGE_CLI_PATH +
                          "\"" + flags + quoted(dir / "mpi") + " >/dev/null 2>" + quoted(dir / "mpi-err.txt");
  const int raw = std::system(cmd.c_str());
  INFO(vantage::test::readFile(dir / "mpi-err.txt"));
  REQUIRE(WIFEXITED(raw));
  REQUIRE(WEXITSTATUS(raw) == 0);
  CHECK(untimedRuns("mpi") == untimedRuns("one"));
  CHECK(count(untimedRuns("mpi"), "\n") == 7);  // header, and nbv, circle, circle2 for each seed
  CHECK(untimedSummary("mpi") == untimedSummary("one"));
  CHECK(vantage::test::readFile(dir / "mpi" / "coverage_crate.svg") ==
        vantage::test::readFile(dir / "one" / "coverage_crate.svg"));
  for (const char* run : {"crate-tiny-oa-nbv-s3", "crate-tiny-oa-nbv-s4"})
    CHECK(vantage::test::readFile(dir / "mpi" / "runs" / run / "path.csv") ==
          vantage::test::readFile(dir / "one" / "runs" / run / "path.csv"));
#endif
}

TEST_CASE("vantage experiments compare refuses bad input in one line before any run", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-compare-bad");
  vantage::test::writeFile(dir / "tiny.yaml", tinyConfig());
  fs::create_directories(dir / "other");
  vantage::test::writeFile(dir / "other" / "tiny.yaml", tinyConfig());
  vantage::test::writeFile(dir / "zero.yaml", "mission:\n  max_scans: 0\n");
  const std::string tiny = " --config " + quoted(dir / "tiny.yaml");
  // Each case would run cheap missions on the car if it were accepted.
  const std::string ok_scenes = " --scenes car --seeds 1 --max-scans 1";
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {" --scenes atlantis" + tiny, "atlantis"},
      {" --scenes car,atlantis" + tiny, "atlantis"},
      {" --scenes car,car" + tiny, "car"},
      {ok_scenes + " --planners nbv,greedy" + tiny, "greedy"},
      {ok_scenes + " --planners nbv,nbv" + tiny, "nbv"},
      {ok_scenes + " --gains oa,xyz" + tiny, "xyz"},
      {" --scenes car --seeds 5-1 --max-scans 1" + tiny, "5-1"},
      {" --scenes car --seeds x --max-scans 1" + tiny, "'x'"},
      {" --scenes car --seeds 1-2,x --max-scans 1" + tiny, "'x'"},
      {" --scenes car --seeds 1,,2 --max-scans 1" + tiny, "--seeds"},
      {" --scenes car --seeds -1 --max-scans 1" + tiny, "-1"},
      {" --scenes car --seeds 1,1 --max-scans 1" + tiny, "given twice"},
      {ok_scenes + " --config " + quoted(dir / "missing.yaml"), "missing.yaml"},
      {ok_scenes + tiny + " --config " + quoted(dir / "other" / "tiny.yaml"), "tiny"},
      {" --scenes car --seeds 1 --config " + quoted(dir / "zero.yaml"), "max_scans"},
      {ok_scenes + " --ceiling 0" + tiny, "--ceiling"},
      {ok_scenes + " --budgets 0" + tiny, "--budgets: '0'"},
      {ok_scenes + " --budgets 2,x" + tiny, "--budgets: 'x'"},
      {ok_scenes + " --budgets 3,2,3" + tiny, "given twice"},
      {" --scenes car --seeds 1 --max-scans 0" + tiny, "--max-scans"},
      {ok_scenes + " --threads -2" + tiny, "--threads"},
  };
  for (const auto& c : cases) {
    const fs::path out = dir / "out";
    const auto r =
        vantage::test::runCli("experiments compare" + c.args + " --out " + quoted(out), "compare-bad");
    INFO(c.args << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Catch::StartsWith("vantage: error: ") && Catch::Contains(c.says));
    CHECK(r.out.empty());
    CHECK(!fs::exists(out));  // nothing written, nothing run
  }
}

TEST_CASE("vantage experiments compare --resume reuses the runs it finished and runs the rest", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-compare-resume");
  vantage::test::writeFile(dir / "tiny.yaml", tinyConfig());
  const fs::path crate = writeCrateScene(dir);
  const auto flagsWith = [&](int max_scans) {
    return "experiments compare --scenes " + quoted(crate) + " --planners nbv,circle --seeds 3 --max-scans " +
           std::to_string(max_scans) + " --config " + quoted(dir / "tiny.yaml") + " --threads 1 --out " +
           quoted(dir / "c");
  };
  const std::string flags = flagsWith(2);
  const auto first = vantage::test::runCli(flags, "compare-resume-1");
  INFO(first.err);
  REQUIRE(first.status == 0);
  const std::string runs = vantage::test::readFile(dir / "c" / "runs.csv");
  // Every run reused: the same rows, measured times included.
  const auto again = vantage::test::runCli(flags + " --resume", "compare-resume-2");
  INFO(again.err);
  REQUIRE(again.status == 0);
  CHECK(count(again.out, "reused") == 2);
  CHECK(vantage::test::readFile(dir / "c" / "runs.csv") == runs);
  // A run without its record, or with a damaged one, runs again; another configuration reuses none.
  const auto circle = dir / "c" / "runs" / "crate-tiny-oa-circle-s3";
  REQUIRE(fs::exists(circle / "compare_run.bin"));
  vantage::test::writeFile(circle / "compare_run.bin", "vantage compare run 0000000000000001\n");
  const auto partly = vantage::test::runCli(flags + " --resume", "compare-resume-3");
  REQUIRE(partly.status == 0);
  CHECK(count(partly.out, "reused") == 1);
  const auto rows = readRuns(dir / "c" / "runs.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].planner == "circle");
  CHECK(rows[1].scans == 2);
  const auto other = vantage::test::runCli(flagsWith(1) + " --resume", "compare-resume-4");
  REQUIRE(other.status == 0);
  CHECK(count(other.out, "reused") == 0);
}
