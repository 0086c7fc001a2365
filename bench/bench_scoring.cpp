// Information-gain scoring throughput (SPEC §2) on a realistic workload: a partly explored 5 cm
// map of a building-sized box (20 × 10 × 6 m on flat ground, scanned from one side and one end
// only, built with OctoMap's insertPointCloud) and 150 candidates around it with the default
// 39 600-ray pattern. Three kernels in the same binary and run, each checked against the reference
// before it is timed:
//   Reference  — the per-voxel OctoMap walk (kernels/reference_walk), the truth and the baseline;
//   DenseGrid  — Amanatides–Woo over a dense uint16 grid of the ROI (probability-table indices);
//   Production — vantage::Scorer (Embree over merged octree leaves, closed-form runs).
// Plus the Embree scene build (Scorer::setMap) that runs after every map update.
//
// The Transparent_* benchmarks do the same for the default model (SPEC §2b, OA, frontier weight off:
// it scales a ray's sum and changes no walk) on the built-in `hall` building mapped by 3 and by 10
// simulated sweeps from a ring round it, void rays cleared (20 m): rays cross metres of observed free
// space to the unknown frontier, the workload the free-space skipping exists for. The dense grid and
// the reference walk apply the same rule through the shared accumulator.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>
#include <random>
#include <unordered_map>
#include <vector>

#include "vantage/kernels/reference_walk.hpp"
#include "vantage/kernels/voxel_walk.hpp"
#include "vantage/vantage.hpp"

namespace {

using namespace vantage;
int g_threads = 2;  // set per benchmark from its `threads` argument
constexpr std::size_t kCandidates = 150;
constexpr std::size_t kSubsetStride =
    12;            // the reference times every 12th candidate (13 of 150) and reports rates
int g_margin = 1;  // ROI margin in metres, set per benchmark from its `roi_margin` argument
int g_scans = 0;   // 0: the paper model's workload (4 scans, OctoMap insertion); 3 or 10: the hall's ring
ScoreKernel g_kernel = ScoreKernel::Automatic;  // the kernel the next Scorer is built with

// ---- workload ---------------------------------------------------------------------------------

const Aabb kBuilding{{0.0, 0.0, 0.0}, {20.0, 10.0, 6.0}};

// Distance along o + t d to the first surface (ground z = 0 or the building's box), or -1.
double castScene(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) {
  double best = -1.0;
  if (d.z() < 0.0) best = -o.z() / d.z();
  double t0, t1;
  if (kernels::clipSegment(o, d, max_range, kBuilding, t0, t1) && (best < 0.0 || t0 < best)) best = t0;
  return (best >= 0.0 && best <= max_range) ? best : -1.0;
}

struct Workload {
  OccupancyMap map{0.05};
  Aabb roi;
  std::vector<CandidateView> candidates;
};

Workload makeWorkload(int margin) {
  {
    Workload out;
    // SPEC §1 step 3: object box plus a margin (default 1 m: the candidates stand outside the ROI;
    // 6 m: they stand inside it, as with a generous ROI or an indoor object).
    out.roi = kBuilding.inflated(static_cast<double>(margin));
    out.roi.min.z() = -0.5;
    out.map.setRoi(out.roi);
    // Scans from the south side and the east end only: the north and west stay unexplored.
    const std::vector<Eigen::Vector3d> scans = {
        {3.0, -4.0, 0.7}, {10.0, -5.0, 0.7}, {17.0, -4.0, 0.7}, {24.0, 5.0, 0.7}};
    kernels::RayPatternOptions po;
    po.angular_step_deg = 0.2;  // ~1 M rays a scan: the density of SPEC §1's 1.15 M-ray sweep
    const kernels::RayPattern lidar(po);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 0.03);  // VLP-16 range noise (SPEC §1 step 1)
    for (const auto& s : scans) {
      octomap::Pointcloud cloud;
      for (std::size_t r = 0; r < lidar.size(); ++r) {
        const Eigen::Vector3d d(lidar.dx()[r], lidar.dy()[r], lidar.dz()[r]);
        const double t = castScene(s, d, 30.0);
        if (t < 0.0) continue;  // void ray: no map update (SPEC §1 step 3)
        const Eigen::Vector3d p = s + (t + noise(rng)) * d;
        cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
      out.map.tree().insertPointCloud(
          cloud,
          octomap::point3d(static_cast<float>(s.x()), static_cast<float>(s.y()), static_cast<float>(s.z())));
    }
    // Candidates where an RRT would put them: on explored ground 1.5–6 m from the building.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    while (out.candidates.size() < kCandidates) {
      const bool south = u(rng) < 0.6;
      const double x = south ? -2.0 + 24.0 * u(rng) : 21.5 + 4.5 * u(rng);
      const double y = south ? -1.5 - 4.5 * u(rng) : -2.0 + 14.0 * u(rng);
      out.candidates.push_back({Eigen::Vector3d(x, y, 0.7), 6.283185307179586 * u(rng)});
    }
    return out;
  }
}

// The built-in `hall` (a two-storey building, 33 × 17 × 14 m) mapped as the default mission maps it:
// simulated VLP-16 roll sweeps (1.15 M rays) from `scans` poses on an ellipse 4 m outside the object
// (the first south of it, then anticlockwise), each processed (SPEC §1 step 2) and inserted with
// insertSweep, void rays clearing 20 m (map.clear_void_rays); the ROI is the object's box plus the
// margin. Candidates: 150 on the ellipse's ground, 0.8–1.15 of its half-axes, random headings.
Workload makeHallWorkload(int margin, int scans) {
  Workload out;
  static const Scene hall = builtinScene("hall");
  const Aabb object = hall.objectBounds();
  out.roi = object.inflated(static_cast<double>(margin));
  out.map.setRoi(out.roi);
  const LidarSimulator lidar(hall, LidarOptions{}, 2);
  const Eigen::Vector2d centre = 0.5 * (object.min + object.max).head<2>();
  const double a = 0.5 * (object.max.x() - object.min.x()) + 4.0;
  const double b = 0.5 * (object.max.y() - object.min.y()) + 4.0;
  InsertOptions io;
  io.clear_void_rays = true;
  io.void_ray_range = 20.0;
  io.threads = 2;
  SweepProcessingOptions po;
  po.threads = 2;
  for (int k = 0; k < scans; ++k) {
    const double t = -1.5707963267948966 + 6.283185307179586 * k / scans;
    const Pose2 pose{centre.x() + a * std::cos(t), centre.y() + b * std::sin(t), t + 1.5707963267948966};
    Sweep sweep = lidar.simulate(pose, 1, static_cast<std::uint64_t>(k));
    sweep.points = processSweep(sweep.points, po);
    insertSweep(out.map, sweep, io);
  }
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (out.candidates.size() < kCandidates) {
    const double t = 6.283185307179586 * u(rng), f = 0.8 + 0.35 * u(rng);
    const double x = centre.x() + f * a * std::cos(t), y = centre.y() + f * b * std::sin(t);
    out.candidates.push_back({Eigen::Vector3d(x, y, hall.groundHeight(x, y) + 0.7), 6.283185307179586 * u(rng)});
  }
  return out;
}

const Workload& workload() {
  static std::map<std::pair<int, int>, Workload> cache;
  const std::pair<int, int> key{g_margin, g_scans};
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, g_scans == 0 ? makeWorkload(g_margin) : makeHallWorkload(g_margin, g_scans)).first;
  return it->second;
}

bool transparent() { return g_scans > 0; }

std::vector<CandidateView> subset(const std::vector<CandidateView>& all) {
  std::vector<CandidateView> out;
  for (std::size_t i = 0; i < all.size(); i += kSubsetStride) out.push_back(all[i]);
  return out;
}

ScoreOptions optionsFor(GainKind kind) {
  ScoreOptions o;  // the paper model (SPEC §2), or the default model's rule without the weight
  if (!transparent()) {
    o.model = GainModel::Paper;
    o.unknown_low = 0.2;
    o.unknown_high = 0.8;
    o.endpoint_information = true;
  }
  o.weight_near = o.weight_far = 0.0;
  o.gain = kind;
  o.roi = workload().roi;
  o.threads = g_threads;
  o.kernel = g_kernel;
  return o;
}

kernels::GainParams paramsFor(GainKind kind) {
  return vantage::gainParams(optionsFor(kind));  // the Scorer's own mapping
}

// ---- baselines --------------------------------------------------------------------------------

struct Totals {
  std::vector<double> gain;
  std::size_t voxels = 0;
};

template <class Walk>
Totals parallelOverCandidates(std::size_t n, Walk&& walk) {
  Totals t;
  t.gain.assign(n, 0.0);
  std::vector<std::size_t> voxels(n, 0);
  ThreadArena arena(g_threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          enableFlushDenormals();
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const kernels::WalkResult w = walk(i);
            t.gain[i] = w.gain;
            voxels[i] = w.voxels;
          }
        },
        tbb::simple_partitioner());
  });
  for (auto v : voxels) t.voxels += v;
  return t;
}

Totals runReference(GainKind kind, const std::vector<CandidateView>& cands) {
  const auto& w = workload();
  const kernels::RayPattern pattern;
  const auto params = paramsFor(kind);
  return parallelOverCandidates(cands.size(), [&](std::size_t i) {
    return kernels::referenceCandidateGain(w.map.tree(), pattern, cands[i].origin, cands[i].yaw, w.roi,
                                           params);
  });
}

// Dense grid of the ROI: one uint16 per voxel, an index into a table of distinct probabilities
// (0: unknown). The same DDA and accumulator as the reference, with an array load per voxel.
class DenseGrid {
 public:
  explicit DenseGrid(const OccupancyMap& map, const Aabb& roi) : res_(map.resolution()) {
    lo_ = kernels::voxelOf(roi.min, res_);
    const kernels::VoxelIndex hi = kernels::voxelOf(roi.max, res_);
    for (int a = 0; a < 3; ++a) n_[a] = hi[a] - lo_[a] + 1;
    cells_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), 0);
    prob_ = {0.5};
    ent_ = {kernels::entropy(0.5)};
    std::unordered_map<double, std::uint16_t> ids;
    const auto& tree = map.tree();
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const double p = it->getOccupancy();
      auto [pos, fresh] = ids.emplace(p, static_cast<std::uint16_t>(prob_.size()));
      if (fresh) {
        if (prob_.size() == 65535) std::abort();
        prob_.push_back(p);
        ent_.push_back(kernels::entropy(p));
      }
      const octomap::OcTreeKey k = it.getIndexKey();
      const std::int64_t size = std::int64_t{1} << (16 - it.getDepth());
      for (std::int64_t x = 0; x < size; ++x)
        for (std::int64_t y = 0; y < size; ++y)
          for (std::int64_t z = 0; z < size; ++z) {
            const std::int64_t i = k[0] - 32768 + x - lo_[0], j = k[1] - 32768 + y - lo_[1],
                               l = k[2] - 32768 + z - lo_[2];
            if (i < 0 || j < 0 || l < 0 || i >= n_[0] || j >= n_[1] || l >= n_[2]) continue;
            cells_[static_cast<std::size_t>((l * n_[1] + j) * n_[0] + i)] = pos->second;
          }
    }
  }

  [[nodiscard]] kernels::WalkResult candidate(const kernels::RayPattern& pattern, const CandidateView& c,
                                              const Aabb& roi, const kernels::GainParams& params) const {
    kernels::WalkResult out;
    const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
    for (std::size_t r = 0; r < pattern.size(); ++r) {
      const Eigen::Vector3d d = kernels::worldDirection(pattern, r, cy, sy);
      double t0, t1;
      if (!kernels::clipSegment(c.origin, d, pattern.options().max_range, roi, t0, t1)) continue;
      kernels::VoxelIndex first, last;
      kernels::segmentEndVoxels(c.origin, d, t0, t1, res_, first, last);
      kernels::RayGainAccumulator acc(params);
      out.voxels += static_cast<std::size_t>(
          kernels::walkVoxels(c.origin, d, res_, first, last, [&](const kernels::VoxelIndex& v) {
            const std::int64_t i = v[0] - lo_[0], j = v[1] - lo_[1], l = v[2] - lo_[2];
            const bool in = i >= 0 && j >= 0 && l >= 0 && i < n_[0] && j < n_[1] && l < n_[2];
            const std::uint16_t id = in ? cells_[static_cast<std::size_t>((l * n_[1] + j) * n_[0] + i)] : 0;
            return acc.add(prob_[id], ent_[id], 1);
          }));
      out.gain += acc.gain();
    }
    return out;
  }

  [[nodiscard]] std::size_t bytes() const { return cells_.size() * sizeof(std::uint16_t); }

 private:
  double res_;
  kernels::VoxelIndex lo_{};
  std::int64_t n_[3] = {0, 0, 0};
  std::vector<std::uint16_t> cells_;
  std::vector<double> prob_, ent_;
};

const DenseGrid& denseGrid() {
  static std::map<std::pair<int, int>, DenseGrid> cache;
  const std::pair<int, int> key{g_margin, g_scans};
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, DenseGrid(workload().map, workload().roi)).first;
  return it->second;
}

Totals runDense(GainKind kind, const std::vector<CandidateView>& cands) {
  const auto& w = workload();
  const kernels::RayPattern pattern;
  const auto params = paramsFor(kind);
  const DenseGrid& g = denseGrid();
  return parallelOverCandidates(cands.size(),
                                [&](std::size_t i) { return g.candidate(pattern, cands[i], w.roi, params); });
}

// ---- checks -----------------------------------------------------------------------------------

const std::vector<double>& referenceGains(GainKind kind) {
  static std::map<std::tuple<int, int, int>, std::vector<double>> cache;
  auto& v = cache[{g_margin, g_scans, static_cast<int>(kind)}];
  if (v.empty()) v = runReference(kind, subset(workload().candidates)).gain;
  return v;
}

void checkAgainstReference(const char* what, GainKind kind, const std::vector<double>& gains) {
  const auto& ref = referenceGains(kind);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double rel = std::abs(gains[i] - ref[i]) / std::max(std::abs(ref[i]), 1e-300);
    if (rel > 1e-5 || !std::isfinite(gains[i])) {
      std::fprintf(stderr, "%s (%s) candidate %zu: %.17g vs reference %.17g\n", what,
                   kernels::gainKindName(kind), i, gains[i], ref[i]);
      std::abort();
    }
  }
}

GainKind kindOf(const benchmark::State& state) {
  g_threads = static_cast<int>(state.range(1));
  g_margin = static_cast<int>(state.range(2));
  g_scans = 0;
  return state.range(0) == 0 ? GainKind::OcclusionAware : GainKind::RearSideEntropy;
}

// Transparent_*: arguments (scans, threads, roi_margin); OA.
GainKind transparentKind(const benchmark::State& state) {
  g_scans = static_cast<int>(state.range(0));
  g_threads = static_cast<int>(state.range(1));
  g_margin = static_cast<int>(state.range(2));
  return GainKind::OcclusionAware;
}

void setCounters(benchmark::State& state, std::size_t candidates, std::size_t voxels) {
  const double rays = 39600.0 * static_cast<double>(candidates);
  state.counters["rays/s"] =
      benchmark::Counter(rays * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["voxels/s"] = benchmark::Counter(
      static_cast<double>(voxels) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  // ms per 150 candidates, from the rate (the reference runs a subset).
  state.counters["ms/150cand"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(candidates) / 150.0 / 1000.0,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// ---- benchmarks -------------------------------------------------------------------------------

void timeReference(benchmark::State& state, GainKind kind) {
  (void)referenceGains(kind);  // the truth; the other kernels are checked against it
  const auto cands = subset(workload().candidates);
  std::size_t voxels = 0;
  for (auto _ : state) {
    const Totals t = runReference(kind, cands);
    voxels = t.voxels;
    benchmark::DoNotOptimize(t.gain.data());
  }
  setCounters(state, cands.size(), voxels);
}

void BM_Scoring_Reference(benchmark::State& state) { timeReference(state, kindOf(state)); }
BENCHMARK(BM_Scoring_Reference)
    ->ArgNames({"rse", "threads", "roi_margin"})
    ->ArgsProduct({{0, 1}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

void timeDense(benchmark::State& state, GainKind kind) {
  checkAgainstReference("dense grid", kind, runDense(kind, subset(workload().candidates)).gain);
  std::size_t voxels = 0;
  for (auto _ : state) {
    const Totals t = runDense(kind, workload().candidates);
    voxels = t.voxels;
    benchmark::DoNotOptimize(t.gain.data());
  }
  setCounters(state, kCandidates, voxels);
  state.counters["grid_MB"] = static_cast<double>(denseGrid().bytes()) / 1e6;
}

void BM_Scoring_DenseGrid(benchmark::State& state) { timeDense(state, kindOf(state)); }
BENCHMARK(BM_Scoring_DenseGrid)
    ->ArgNames({"rse", "threads", "roi_margin"})
    ->ArgsProduct({{0, 1}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void setSceneCounters(benchmark::State& state, const Scorer::SceneStats& st) {
  state.counters["leaves"] = static_cast<double>(st.leaves);
  if (st.grid) {
    state.counters["bricks"] = static_cast<double>(st.bricks);
    state.counters["mixed_bricks"] = static_cast<double>(st.mixed_bricks);
    state.counters["classes"] = static_cast<double>(st.classes);
    state.counters["grid_MB"] = static_cast<double>(st.scene_bytes) / 1e6;
  } else {
    state.counters["boxes"] = static_cast<double>(st.boxes);
  }
}

void timeProduction(benchmark::State& state, GainKind kind, ScoreKernel kernel = ScoreKernel::Automatic) {
  g_kernel = kernel;
  Scorer scorer(optionsFor(kind));
  g_kernel = ScoreKernel::Automatic;
  scorer.setMap(workload().map);
  const auto& w = workload();
  {
    std::vector<double> g;
    for (const auto& s : scorer.score(subset(w.candidates))) g.push_back(s.gain);
    checkAgainstReference("production", kind, g);
    // The grid walks the reference's steps, so each ray's gain is the reference's to the bit; a
    // candidate's G_c differs only by the order of the sum (blocks of rays, then the blocks).
    if (scorer.sceneStats().grid)
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double ref = referenceGains(kind)[i];
        if (std::abs(g[i] - ref) > 1e-12 * std::abs(ref)) {
          std::fprintf(stderr, "grid candidate %zu: %.17g against the reference's %.17g\n", i, g[i], ref);
          std::abort();
        }
      }
  }
  std::size_t voxels = 0;
  for (auto _ : state) {
    const auto scores = scorer.score(w.candidates);
    voxels = 0;
    for (const auto& s : scores) voxels += s.voxels;
    benchmark::DoNotOptimize(scores.data());
  }
  setCounters(state, kCandidates, voxels);
  setSceneCounters(state, scorer.sceneStats());
}

// Scorer::setMap, which runs after every map update, on the workload the globals select.
void timeSceneBuild(benchmark::State& state, GainKind kind, ScoreKernel kernel = ScoreKernel::Automatic) {
  g_kernel = kernel;
  Scorer scorer(optionsFor(kind));
  g_kernel = ScoreKernel::Automatic;
  scorer.setMap(workload().map);
  for (auto _ : state) scorer.setMap(workload().map);
  setSceneCounters(state, scorer.sceneStats());
}

void BM_Scoring_Production(benchmark::State& state) { timeProduction(state, kindOf(state)); }
BENCHMARK(BM_Scoring_Production)
    ->ArgNames({"rse", "threads", "roi_margin"})
    ->ArgsProduct({{0, 1}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The default model's rule on the ring-scanned building (see the file comment).
void BM_Transparent_Reference(benchmark::State& state) { timeReference(state, transparentKind(state)); }
BENCHMARK(BM_Transparent_Reference)
    ->ArgNames({"scans", "threads", "roi_margin"})
    ->ArgsProduct({{3, 10}, {2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

void BM_Transparent_DenseGrid(benchmark::State& state) { timeDense(state, transparentKind(state)); }
BENCHMARK(BM_Transparent_DenseGrid)
    ->ArgNames({"scans", "threads", "roi_margin"})
    ->ArgsProduct({{3, 10}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Transparent_Production(benchmark::State& state) { timeProduction(state, transparentKind(state)); }
BENCHMARK(BM_Transparent_Production)
    ->ArgNames({"scans", "threads", "roi_margin"})
    ->ArgsProduct({{3, 10}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The box kernel on the same workload: what the grid replaced as the default model's kernel.
void BM_Transparent_Boxes(benchmark::State& state) {
  timeProduction(state, transparentKind(state), ScoreKernel::Boxes);
}
BENCHMARK(BM_Transparent_Boxes)
    ->ArgNames({"scans", "threads", "roi_margin"})
    ->ArgsProduct({{3, 10}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Transparent_SceneBuild(benchmark::State& state) { timeSceneBuild(state, transparentKind(state)); }
BENCHMARK(BM_Transparent_SceneBuild)
    ->ArgNames({"scans", "threads", "roi_margin"})
    ->ArgsProduct({{3, 10}, {1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Transparent_BoxesSceneBuild(benchmark::State& state) {
  timeSceneBuild(state, transparentKind(state), ScoreKernel::Boxes);
}
BENCHMARK(BM_Transparent_BoxesSceneBuild)
    ->ArgNames({"scans", "threads", "roi_margin"})
    ->ArgsProduct({{3, 10}, {2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// ---- scene update after one scan (Scorer::updateMap) ------------------------------------------
// The built-in facade mapped as a mission maps it: VLP-16 roll sweeps from the start pose and from
// poses along the front, processed and inserted with void rays clearing 20 m and the robot's own
// volume observed free; `before` holds the first scans, `after` one more, and `changes` what that
// scan's insertions report. Candidates: 150 on the ground in front. For a decision (BM_FacadeDecision):
// the terrain a mission scores with after the last scan (the elevation map of every sweep and stance
// disc, centred on the last pose; ig.ground_beyond_roi) and 150 candidates on the ground in front
// inside that window, where the RRT puts them.
struct FacadeUpdate {
  OccupancyMap before{0.05}, after{0.05};
  MapChanges changes;
  Aabb roi;
  std::vector<CandidateView> candidates;
  kernels::TerrainHeightfield terrain;
  std::vector<CandidateView> window_candidates;
};

const FacadeUpdate& facadeUpdate() {
  static const FacadeUpdate f = [] {
    FacadeUpdate out;
    static const Scene facade = builtinScene("facade");
    out.roi = facade.roi();
    out.before.setRoi(out.roi);
    const LidarSimulator lidar(facade, LidarOptions{}, 2);
    InsertOptions io;
    io.clear_void_rays = true;
    io.void_ray_range = 20.0;
    io.threads = 2;
    SweepProcessingOptions po;
    po.threads = 2;
    const Pose2 start = facade.startPose();
    const std::vector<Pose2> poses = {start, {start.x - 6.0, start.y - 1.0, 1.2}, {start.x + 6.0, start.y - 1.0, 1.9},
                                      {start.x + 11.0, start.y + 0.5, 2.4}};
    planners::ElevationMap elevation;
    auto scan = [&](OccupancyMap& map, std::size_t k, MapChanges* changes) {
      Sweep sweep = lidar.simulate(poses[k], 1, k);
      sweep.points = processSweep(sweep.points, po);
      insertSweep(map, sweep, io, changes);
      const double ground = sweep.origin.z() - LidarOptions{}.mount_height;
      elevation.insert(sweep.points);
      elevation.addGroundDisc(poses[k].x, poses[k].y, ground, 0.8);
      elevation.recenter(poses[k].x, poses[k].y);
      insertFreeCylinder(map, sweep.origin.x(), sweep.origin.y(), ground + 0.1, sweep.origin.z() + 0.05, 0.4,
                         changes);
    };
    for (std::size_t k = 0; k + 1 < poses.size(); ++k) scan(out.before, k, nullptr);
    out.after = out.before;
    scan(out.after, poses.size() - 1, &out.changes);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    while (out.candidates.size() < kCandidates) {
      const double x = out.roi.min.x() + (out.roi.max.x() - out.roi.min.x()) * u(rng), y = start.y - 3.0 * u(rng);
      out.candidates.push_back({Eigen::Vector3d(x, y, facade.groundHeight(x, y) + 0.7), 6.283185307179586 * u(rng)});
    }
    out.terrain = terrainFromElevation(elevation, out.roi, 0.0, true);
    const Pose2 last = poses.back();
    while (out.window_candidates.size() < kCandidates) {
      const double x = last.x - 5.5 + 11.0 * u(rng), y = start.y - 3.0 * u(rng);
      out.window_candidates.push_back(
          {Eigen::Vector3d(x, y, facade.groundHeight(x, y) + 0.7), 6.283185307179586 * u(rng)});
    }
    return out;
  }();
  return f;
}

ScoreOptions facadeOptions(int threads, ScoreKernel kernel) {
  ScoreOptions o;
  o.roi = facadeUpdate().roi;
  o.threads = threads;
  o.kernel = kernel;
  return o;
}

// The scene updated from the changed bricks: checked equal to a full build, ray by ray, first.
void BM_FacadeUpdate_Incremental(benchmark::State& state) {
  const FacadeUpdate& f = facadeUpdate();
  const ScoreOptions o = facadeOptions(static_cast<int>(state.range(0)), ScoreKernel::Automatic);
  {
    Scorer updated(o), full(o);
    updated.setMap(f.before);
    updated.updateMap(f.after, f.changes);
    full.setMap(f.after);
    if (!updated.sceneStats().incremental) std::abort();
    for (std::size_t i = 0; i < f.candidates.size(); i += kSubsetStride)
      if (updated.rayGains(f.candidates[i]) != full.rayGains(f.candidates[i])) {
        std::fprintf(stderr, "incremental scene differs from the full build at candidate %zu\n", i);
        std::abort();
      }
  }
  Scorer s(o);
  Scorer::SceneStats st;
  for (auto _ : state) {
    state.PauseTiming();
    s.setMap(f.before);
    state.ResumeTiming();
    s.updateMap(f.after, f.changes);
    st = s.sceneStats();
  }
  state.counters["poured_bricks"] = static_cast<double>(st.poured_bricks);
  state.counters["bricks"] = static_cast<double>(st.bricks);
  state.counters["changed_bricks"] = static_cast<double>(f.changes.bricks.size());
}
BENCHMARK(BM_FacadeUpdate_Incremental)->ArgName("threads")->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The same map built from scratch: the grid (the default) and the box scene it replaced.
void BM_FacadeUpdate_Full(benchmark::State& state) {
  const FacadeUpdate& f = facadeUpdate();
  Scorer s(facadeOptions(static_cast<int>(state.range(0)),
                         state.range(1) == 0 ? ScoreKernel::Automatic : ScoreKernel::Boxes));
  for (auto _ : state) s.setMap(f.after);
  setSceneCounters(state, s.sceneStats());
}
BENCHMARK(BM_FacadeUpdate_Full)
    ->ArgNames({"threads", "boxes"})
    ->ArgsProduct({{2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One decision's scoring on the facade after four scans (the scene already built): 150 candidates of
// the window, the default model as a mission scores it, with the ground occluding (`terrain:1`, as
// in a mission) and without it (`terrain:0`: the baseline, in the same run, that gives the ground
// clip's share of a decision).
void BM_FacadeDecision(benchmark::State& state) {
  const FacadeUpdate& f = facadeUpdate();
  const ScoreOptions o = facadeOptions(static_cast<int>(state.range(0)), ScoreKernel::Automatic);
  const bool terrain = state.range(1) != 0;
  Scorer s(o);
  s.setMap(f.after);
  if (terrain) s.setTerrain(f.terrain);
  std::vector<CandidateScore> out = s.score(f.window_candidates);
  {  // checked against the reference walk (every 12th candidate) before timing
    const kernels::RayPattern pattern;
    const kernels::GainParams params = vantage::gainParams(o);
    for (std::size_t i = 0; i < f.window_candidates.size(); i += kSubsetStride) {
      const CandidateView& c = f.window_candidates[i];
      const double ref = kernels::referenceCandidateGain(f.after.tree(), pattern, c.origin, c.yaw, f.roi,
                                                         params, terrain ? &f.terrain : nullptr)
                             .gain;
      if (std::abs(out[i].gain - ref) > 1e-9 * std::max(std::abs(ref), 1e-300)) {
        std::fprintf(stderr, "facade decision candidate %zu: %.17g vs reference %.17g\n", i, out[i].gain,
                     ref);
        std::abort();
      }
    }
  }
  for (auto _ : state) {
    out = s.score(f.window_candidates);
    benchmark::DoNotOptimize(out.data());
  }
  double gain = 0.0;
  std::size_t voxels = 0;
  for (const auto& c : out) {
    gain += c.gain;
    voxels += c.voxels;
  }
  state.counters["gain"] = gain;
  setCounters(state, f.window_candidates.size(), voxels);
}
BENCHMARK(BM_FacadeDecision)
    ->ArgNames({"threads", "terrain"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The ground clip alone (SPEC §2b) on the same decision: every ray of the 150 window candidates that
// enters the ROI, clipped at the facade's terrain on one thread; `horizon:1` skips the rays each
// candidate's TerrainHorizon clears and begins the others' walks where it allows (its build
// included), as the Scorer does; `horizon:0`, every ray clipped from its origin, is the baseline.
// Checked first: the same segment ends, bit for bit, either way.
void BM_FacadeGroundClip(benchmark::State& state) {
  const FacadeUpdate& f = facadeUpdate();
  const kernels::RayPattern pattern;
  const bool use_horizon = state.range(0) != 0;
  const double range = pattern.options().max_range;
  auto run = [&](bool with_horizon, std::vector<double>* ends) {
    double sum = 0.0;
    std::size_t k = 0;
    for (const CandidateView& c : f.window_candidates) {
      const kernels::TerrainHorizon horizon =
          with_horizon ? f.terrain.horizon(c.origin, range) : kernels::TerrainHorizon();
      const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
      for (std::size_t r = 0; r < pattern.size(); ++r) {
        const Eigen::Vector3d d = kernels::worldDirection(pattern, r, cy, sy);
        double t0, t1;
        if (!kernels::clipSegment(c.origin, d, range, f.roi, t0, t1)) continue;
        const double above_until = with_horizon ? horizon.aboveUntil(d) : 0.0;  // as the Scorer does
        const double end = above_until > t1 ? t1 : f.terrain.clip(c.origin, d, 0.0, t1, above_until);
        if (ends) {
          if (k >= ends->size())
            ends->push_back(end);
          else if ((*ends)[k] != end) {
            std::fprintf(stderr, "ground clip with the horizon differs at ray %zu\n", k);
            std::abort();
          }
        }
        ++k;
        sum += end;
      }
    }
    return sum;
  };
  {
    static std::vector<double> truth;  // every ray clipped
    if (truth.empty()) run(false, &truth);
    run(use_horizon, &truth);
  }
  for (auto _ : state) benchmark::DoNotOptimize(run(use_horizon, nullptr));
}
BENCHMARK(BM_FacadeGroundClip)
    ->ArgName("horizon")
    ->Arg(0)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Scoring_SceneBuild(benchmark::State& state) {
  g_threads = static_cast<int>(state.range(0));
  g_margin = static_cast<int>(state.range(1));
  g_scans = 0;
  timeSceneBuild(state, GainKind::OcclusionAware);
}
BENCHMARK(BM_Scoring_SceneBuild)
    ->ArgNames({"threads", "roi_margin"})
    ->ArgsProduct({{1, 2}, {1, 6}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
