// The simulated VLP-16 roll scan (SPEC §1 step 1) of the facade scene: 1 152 000 rays a sweep
// through Embree, on 1 and 2 threads. Baseline in the same run: a brute-force ray/triangle loop
// (Möller–Trumbore over every triangle) on a 1-in-64 subset of the same rays, reported in rays/s.
// Before timing, the Embree sweep is checked against that brute force ray by ray.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "vantage/engine/lidar.hpp"
#include "vantage/engine/scene.hpp"

namespace {

const vantage::Scene& facade() {
  static const vantage::Scene scene = vantage::builtinScene("facade");
  return scene;
}

struct Tri {
  Eigen::Vector3d a, e1, e2;
};

std::vector<Tri> allTriangles(const vantage::Scene& s) {
  std::vector<Tri> out;
  for (const auto* m : {&s.object(), &s.environment()})
    for (const auto& t : m->triangles) {
      const Eigen::Vector3d a = m->vertices[static_cast<std::size_t>(t[0])].cast<double>();
      out.push_back({a, m->vertices[static_cast<std::size_t>(t[1])].cast<double>() - a,
                     m->vertices[static_cast<std::size_t>(t[2])].cast<double>() - a});
    }
  return out;
}

/// Nearest hit distance in (0, max_range], or +inf.
double bruteForce(const std::vector<Tri>& tris, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double max_range) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : tris) {
    const Eigen::Vector3d p = d.cross(t.e2);
    const double det = t.e1.dot(p);
    if (std::abs(det) < 1e-14) continue;
    const Eigen::Vector3d s = o - t.a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(t.e1);
    const double v = d.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double tt = t.e2.dot(q) / det;
    if (tt > 0.0 && tt <= max_range && tt < best) best = tt;
  }
  return best;
}

constexpr std::int64_t kSubset = 64;

/// Every kSubset-th ray of the sweep checked against brute force (noise off): same hit/void and
/// the same distance within 1 mm (away from the range limit and grazing hits).
void checkAgainstBruteForce() {
  const auto& scene = facade();
  vantage::LidarOptions o;
  o.range_noise_sigma = 0.0;
  const vantage::LidarSimulator sim(scene, o, 2);
  const vantage::Pose2 pose = scene.startPose();
  const auto sweep = sim.simulate(pose, 1);
  if (static_cast<std::int64_t>(sweep.points.size() + sweep.void_directions.size()) != o.raysPerSweep()) {
    std::fprintf(stderr, "result check failed: ray count\n");
    std::abort();
  }
  const auto tris = allTriangles(scene);
  std::size_t pi = 0, checked = 0, mismatched = 0;
  for (std::int64_t r = 0; r < o.raysPerSweep(); ++r) {
    const Eigen::Vector3d d = vantage::lidarRayDirection(o, r, pose.yaw);
    const bool want_check = r % kSubset == 0;
    // Walk the sweep's returns in ray order: a ray is a return iff the next point lies along it.
    const bool is_hit = pi < sweep.points.size() &&
                        ((sweep.points[pi].cast<double>() - sweep.origin).normalized() - d).norm() < 1e-5;
    const double got = is_hit ? (sweep.points[pi].cast<double>() - sweep.origin).norm()
                              : std::numeric_limits<double>::infinity();
    if (is_hit) ++pi;
    if (!want_check) continue;
    const double ref = bruteForce(tris, sweep.origin, d, o.max_range);
    if (std::abs(ref - o.max_range) < 0.05) continue;
    ++checked;
    if (std::isinf(ref) != std::isinf(got) || (!std::isinf(ref) && std::abs(ref - got) > 1e-3)) ++mismatched;
  }
  // Edge-on rays may hit a shared edge in one test and not the other: allow 1 in 10 000.
  if (checked < 10000 || mismatched * 10000 > checked || pi != sweep.points.size()) {
    std::fprintf(stderr, "result check failed: %zu of %zu rays differ from brute force\n", mismatched,
                 checked);
    std::abort();
  }
}

void BM_LidarSweep_Embree(benchmark::State& state) {
  static const bool checked = (checkAgainstBruteForce(), true);
  (void)checked;
  const auto& scene = facade();
  const vantage::LidarSimulator sim(scene, {}, static_cast<int>(state.range(0)));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto sweep = sim.simulate(scene.startPose(), ++seed);
    benchmark::DoNotOptimize(sweep.points.data());
  }
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1152000.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarSweep_Embree)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_LidarSweep_BuildAndCast(benchmark::State& state) {  // one-shot simulateSweep(): BVH build included
  const auto& scene = facade();
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto sweep =
        vantage::simulateSweep(scene, scene.startPose(), {}, ++seed, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(sweep.points.data());
  }
}
BENCHMARK(BM_LidarSweep_BuildAndCast)
    ->ArgName("threads")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_LidarSweep_BruteForce1in64(benchmark::State& state) {
  const auto& scene = facade();
  const auto tris = allTriangles(scene);
  const vantage::LidarOptions o;
  const vantage::Pose2 pose = scene.startPose();
  const Eigen::Vector3d origin(pose.x, pose.y, scene.groundHeight(pose.x, pose.y) + o.mount_height);
  std::int64_t rays = 0;
  for (auto _ : state) {
    double sum = 0.0;
    for (std::int64_t r = 0; r < o.raysPerSweep(); r += kSubset) {
      const double t = bruteForce(tris, origin, vantage::lidarRayDirection(o, r, pose.yaw), o.max_range);
      sum += std::isinf(t) ? 0.0 : t;
      ++rays;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarSweep_BruteForce1in64)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
