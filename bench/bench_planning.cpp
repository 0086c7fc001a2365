// One planning step (SPEC §4 "the whole planning step" minus scoring): elevation update from a sweep,
// traversability, RRT with 150 candidates, RRT* to one of them. The sweep is a VLP-16 roll scan
// (SPEC §1 step 1: 16 beams, 0.2° azimuth, 40 revolutions over a +40°…−40° roll, ±3 cm range noise)
// of the built-in facade scene (a 35 × 10 × 4 m building, colonnade, step and kerbs), from its start
// pose. Baselines in the same run: one pass over the cloud (the floor under any elevation update)
// and the cell-by-cell footprint test the fast one replaces.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "vantage/engine/lidar.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/planners/elevation_map.hpp"
#include "vantage/planners/terrain_planner.hpp"
#include "vantage/planners/traversability.hpp"

namespace {

using vantage::PointCloud;
using vantage::Pose2;
using namespace vantage::planners;

// ---- scene -----------------------------------------------------------------------------------
// The built-in facade world (engine/builtin_scenes.cpp): the front facade with its colonnade, the rest
// of the building, a 0.15 m step down 7 m in front and kerbs; one simulated VLP-16 roll sweep from the
// scene's start pose (0, -5), facing the facade.
struct Site {
  vantage::Sweep sweep;
  Pose2 robot;
};

const Site& site() {
  static const Site s = [] {
    Site out;
    const vantage::Scene facade = vantage::builtinScene("facade");
    out.robot = facade.startPose();
    const vantage::LidarSimulator lidar(facade, vantage::LidarOptions{}, 0);
    out.sweep = lidar.simulate(out.robot, 2020);
    return out;
  }();
  return s;
}
const Pose2& robotPose() {
  return site().robot;
}
Eigen::Vector3d sensorOrigin() {
  return site().sweep.origin;
}
const PointCloud& sweep() {
  return site().sweep.points;
}
double groundZ() {
  return site().sweep.origin.z() - vantage::LidarOptions{}.mount_height;
}

// ---- the planning step ----------------------------------------------------------------------
// The ground the robot stands and turns on, which the LiDAR cannot see (ElevationMap::addGroundDisc):
// footprint 0.45 m + plane-fit window 0.15 m + step windows 0.075 m, rounded up. With 0.6 m the
// standing pose is valid but an island: the roll sweep is blind up to 2.6 m ahead and behind and only
// reaches the ground ~0.5 m out to the sides, and the tree stopped at 71 nodes.
constexpr double kStanceRadius = 0.8;

struct StepResult {
  std::size_t known_cells = 0, safe_cells = 0;
  ScanCandidates candidates;
  PlannedPath path;
};

StepResult planningStep(int threads) {
  const Pose2 robot = robotPose();
  ElevationMapOptions eo;
  eo.threads = threads;
  ElevationMap map(eo);
  map.insert(sweep(), sensorOrigin());
  map.addGroundDisc(robot.x, robot.y, groundZ(), kStanceRadius);
  map.recenter(robot.x, robot.y);
  TraversabilityOptions to;
  to.threads = threads;
  const TraversabilityMap trav(map, to);
  StepResult r;
  r.known_cells = map.knownCells();
  r.safe_cells = trav.safeCells();
  const PlannerOptions po;
  r.candidates = growCandidates(trav, robot, po, deriveSeed(1, 0, 0));
  if (r.candidates.size() > 0) {
    const std::size_t goal = r.candidates.size() - 1;
    const auto hint = r.candidates.branch(goal);
    r.path = planPath(trav, robot, r.candidates.poses[goal], po, deriveSeed(1, 0, 1), &hint);
  }
  return r;
}

void fail(const char* what) {
  std::fprintf(stderr, "result check failed: %s\n", what);
  std::abort();
}

/// Checks a step's result before it is timed: exactly 150 valid candidates, a valid path to the goal
/// node no longer than the branch, and no valid pose on the step, against the facade or on a pillar.
void checkStep(const StepResult& r, int threads) {
  const Pose2 robot = robotPose();
  ElevationMap map;
  map.insert(sweep(), sensorOrigin());
  map.addGroundDisc(robot.x, robot.y, groundZ(), kStanceRadius);
  map.recenter(robot.x, robot.y);
  TraversabilityOptions to;
  to.threads = threads;
  const TraversabilityMap trav(map, to);
  if (r.candidates.status != ScanCandidates::Status::kComplete || r.candidates.size() != 150) {
    std::fprintf(stderr, "status %d, %zu nodes, %zu known, %zu safe cells, start valid %d, points %zu\n",
                 static_cast<int>(r.candidates.status), r.candidates.size(), r.known_cells, r.safe_cells,
                 trav.isPoseValid(robot.x, robot.y), sweep().size());
    fail("150 candidates");
  }
  for (const auto& c : r.candidates.poses)
    if (!trav.isPoseValidBruteForce(c.x, c.y)) fail("candidate validity");
  if (r.path.status != PlannedPath::Status::kFound) fail("path found");
  for (const auto& s : r.path.states)
    if (!trav.isPoseValidBruteForce(s.x, s.y)) fail("path state validity");
  if (r.path.length > r.candidates.branchLength(r.candidates.size() - 1) + 1e-9)
    fail("path no longer than the branch");
  if (r.safe_cells == 0 || r.safe_cells >= r.known_cells) fail("window has safe and unsafe cells");
  for (double x = -5.5; x <= 5.5; x += 0.05)
    if (trav.isPoseValid(x, -7.0) || trav.isPoseValid(x, -0.2))
      fail("no valid pose on the step or against the facade");
  for (double x : {-5.0, 0.0, 5.0})
    if (trav.isPoseValid(x, -2.5)) fail("no valid pose on a pillar");
}

void BM_PlanningStep(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const StepResult ref = planningStep(threads);
  checkStep(ref, threads);
  const StepResult again = planningStep(threads == 1 ? 2 : 1);  // thread count must not matter
  for (std::size_t k = 0; k < ref.candidates.size(); ++k)
    if (ref.candidates.poses[k].x != again.candidates.poses[k].x ||
        ref.candidates.poses[k].y != again.candidates.poses[k].y)
      fail("candidates independent of the thread count");
  for (auto _ : state) {
    auto r = planningStep(threads);
    benchmark::DoNotOptimize(r.path.length);
  }
  state.counters["points"] = static_cast<double>(sweep().size());
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(sweep().size()) * state.iterations(),
                                                  benchmark::Counter::kIsRate);
  state.counters["path_m"] = ref.path.length;
}
BENCHMARK(BM_PlanningStep)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// ---- the parts ----------------------------------------------------------------------------------
void BM_Baseline_CloudPass(benchmark::State& state) {
  // Reads every point once: no elevation update can be faster.
  for (auto _ : state) {
    double s = 0.0;
    for (const auto& p : sweep()) s += p.z();
    benchmark::DoNotOptimize(s);
  }
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(sweep().size()) * state.iterations(),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Baseline_CloudPass)->Unit(benchmark::kMillisecond);

void BM_ElevationUpdate(benchmark::State& state) {
  {
    ElevationMap check;
    check.insert(sweep(), sensorOrigin());
    check.recenter(robotPose().x, robotPose().y);
    std::size_t near = 0;
    for (const auto& p : sweep())
      near +=
          std::hypot(p.x() - sensorOrigin().x(), p.y() - sensorOrigin().y()) <= check.options().max_distance;
    if (check.pointCount() != near) fail("every return within max_distance stored");
    int lower = 0;  // measured window cells below the step (y < -7.1) are 0.15 m down
    for (int j = 0; j < check.size(); ++j)
      for (int i = 0; i < check.size(); ++i) {
        const auto c = check.cellCentre(i, j);
        if (c.y() > -7.1 || std::isnan(check.windowHeight(i, j)) || check.windowFilled(i, j)) continue;
        if (std::abs(check.windowHeight(i, j) + 0.15) > 0.05)
          fail("elevation below the step");  // ±3 cm noise + max rule
        ++lower;
      }
    if (lower < 1000) fail("ground below the step seen");
  }
  ElevationMapOptions eo;
  eo.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    ElevationMap map(eo);
    map.insert(sweep(), sensorOrigin());
    map.recenter(robotPose().x, robotPose().y);
    benchmark::DoNotOptimize(map.knownCells());
  }
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(sweep().size()) * state.iterations(),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ElevationUpdate)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

const ElevationMap& stepMap() {
  static const ElevationMap m = [] {
    ElevationMap map;
    map.insert(sweep(), sensorOrigin());
    map.addGroundDisc(robotPose().x, robotPose().y, groundZ(), kStanceRadius);
    map.recenter(robotPose().x, robotPose().y);
    return map;
  }();
  return m;
}

void BM_Traversability(benchmark::State& state) {
  TraversabilityOptions o;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const TraversabilityMap t(stepMap(), o);
    benchmark::DoNotOptimize(t.safeCells());
  }
  state.counters["cells/s"] =
      benchmark::Counter(static_cast<double>(stepMap().size()) * stepMap().size() * state.iterations(),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Traversability)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

const TraversabilityMap& stepTraversability() {
  static const TraversabilityMap t(stepMap());
  return t;
}

std::vector<std::array<double, 2>> queryPoints() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::vector<std::array<double, 2>> q(20000);
  for (auto& p : q) p = {u(rng), u(rng)};
  return q;
}

template <bool kFast>
void footprintChecks(benchmark::State& state) {
  const auto& t = stepTraversability();
  const auto q = queryPoints();
  for (const auto& p : q)
    if (t.isPoseValid(p[0], p[1]) != t.isPoseValidBruteForce(p[0], p[1]))
      fail("footprint test equals the reference");
  for (auto _ : state) {
    int valid = 0;
    for (const auto& p : q) valid += kFast ? t.isPoseValid(p[0], p[1]) : t.isPoseValidBruteForce(p[0], p[1]);
    benchmark::DoNotOptimize(valid);
  }
  state.counters["checks/s"] =
      benchmark::Counter(static_cast<double>(q.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
void BM_Baseline_FootprintBruteForce(benchmark::State& state) {
  footprintChecks<false>(state);
}
void BM_FootprintFast(benchmark::State& state) {
  footprintChecks<true>(state);
}
BENCHMARK(BM_Baseline_FootprintBruteForce)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FootprintFast)->Unit(benchmark::kMicrosecond);

void BM_Candidates(benchmark::State& state) {
  const PlannerOptions o;
  if (growCandidates(stepTraversability(), robotPose(), o, 7u).size() != 150) fail("150 candidates");
  for (auto _ : state)
    benchmark::DoNotOptimize(growCandidates(stepTraversability(), robotPose(), o, 7u).size());
}
BENCHMARK(BM_Candidates)->Unit(benchmark::kMillisecond);

void BM_PathRRTstar(benchmark::State& state) {
  const PlannerOptions o;
  const auto c = growCandidates(stepTraversability(), robotPose(), o, 7u);
  const Pose2 goal = c.poses.back();
  if (planPath(stepTraversability(), robotPose(), goal, o, 8u).status != PlannedPath::Status::kFound)
    fail("RRT* path");
  for (auto _ : state)
    benchmark::DoNotOptimize(planPath(stepTraversability(), robotPose(), goal, o, 8u).length);
  state.counters["iterations"] = o.path_iterations;
}
BENCHMARK(BM_PathRRTstar)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
