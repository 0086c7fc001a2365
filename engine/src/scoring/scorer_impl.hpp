// The Embree scoring kernel's private parts, shared by its two halves: scene_build.cpp (the octree's
// leaves as merged boxes in an Embree scene) and scorer.cpp (rays integrated box by box, and the
// public Scorer). Not installed: only the files of engine/src/scoring include it.
#pragma once

#include "vantage/engine/scorer.hpp"

#include <embree3/rtcore.h>
#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>
#include <cstdio>
#include <cstdlib>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "brick_grid.hpp"
#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"
#include "vantage/kernels/voxel_walk.hpp"

#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#define VANTAGE_SCORER_HAVE_CSR 1
#endif

namespace vantage {
namespace scoring {

using kernels::VoxelIndex;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr unsigned kNoBox = std::numeric_limits<unsigned>::max();
constexpr std::size_t kRayBlock =
    1024;  // rays per task: ~40 tasks per default candidate, enough to balance 2–8 threads
constexpr std::size_t kCacheSize = 64;  // boxes of the previous ray's chain kept for the coherence cache
// Chain entries tried per step, from the hint on, before asking Embree: a ray that has left the previous
// ray's chain would otherwise test all 64 on every step. Which box is found does not depend on it (the
// box containing the current point is unique), only how fast.
constexpr std::size_t kCacheWindow = 4;

// A homogeneous box of voxels [lo, hi) in voxel index space (index = floor(p / res)).
struct Box {
  std::array<std::int32_t, 3> lo, hi;
};

// Restores the caller's MXCSR after setting FTZ/DAZ: the calling thread joins the arena's work.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope() noexcept {
#ifdef VANTAGE_SCORER_HAVE_CSR
    saved_ = _mm_getcsr();
#endif
    enableFlushDenormals();
  }
  ~FlushDenormalsScope() {
#ifdef VANTAGE_SCORER_HAVE_CSR
    _mm_setcsr(saved_);
#endif
  }
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  unsigned saved_ = 0;
};

// One ray in double precision.
struct RayD {
  double o[3], d[3], inv[3];
};

// Slab test of box b against the ray (double precision). A zero direction component keeps the ray
// in the half-open slab [lo, hi) so the box containing a point is unique.
inline bool slab(const Box& b, const RayD& r, double res, double& te, double& tx,
                 int* exit_axis = nullptr) noexcept {
  te = -kInf;
  tx = kInf;
  int ax = -1;
  for (int a = 0; a < 3; ++a) {
    const double lo = static_cast<double>(b.lo[a]) * res, hi = static_cast<double>(b.hi[a]) * res;
    if (r.d[a] == 0.0) {
      if (r.o[a] < lo || r.o[a] >= hi) return false;
      continue;
    }
    double ta = (lo - r.o[a]) * r.inv[a], tb = (hi - r.o[a]) * r.inv[a];
    if (ta > tb) std::swap(ta, tb);
    te = std::max(te, ta);
    if (tb < tx) {
      tx = tb;
      ax = a;
    }
  }
  if (exit_axis) *exit_axis = ax;
  return te < tx;
}

// Per-ray state of one query, in double precision; the callback keeps the best box here.
struct QueryLane {
  RayD ray{};
  double t_cur = 0.0, t_end = 0.0;
  unsigned best = kNoBox;
  double best_hit = kInf, best_te = kInf, best_tx = kInf;
  void reset() noexcept {
    best = kNoBox;
    best_hit = best_te = best_tx = kInf;
  }
};

constexpr unsigned kPacket = 8;  // rtcIntersect8: first boxes of 8 neighbouring rays share one BVH traversal

// The intersect context handed through Embree to the callback (Embree passes our pointer along).
struct QueryContext {
  RTCIntersectContext base;  // must be first
  const Box* boxes = nullptr;
  const unsigned* ids = nullptr;  // set while querying a subset scene (see GeometryData)
  double res = 0.0;
  QueryLane lanes[kPacket];
};

// What a user geometry's callbacks see: the boxes, and for a subset scene the box of each primitive.
struct GeometryData {
  const Box* boxes = nullptr;
  double res = 0.0;
  const unsigned* ids = nullptr;  // primitive -> box; nullptr: primitive i is box i
  par::CallbackTokens tokens{};   // the BVH build calls boundsCallback from Embree's TBB tasks
};

inline VoxelIndex clampToBox(VoxelIndex c, const Box& b) noexcept {
  for (int a = 0; a < 3; ++a) c[a] = std::clamp<std::int64_t>(c[a], b.lo[a], std::int64_t{b.hi[a]} - 1);
  return c;
}

// Voxel of the point at t. Multiplies by 1/res instead of dividing (3 divisions per call are the
// hot spot otherwise); the result is clamped into a box whose faces are >= δ away, so it can only
// differ from floor(p / res) for a point within an ulp of an interior voxel face.
// floor(x) as an integer, exact for finite |x| < 2^63 (voxel indices are far smaller). std::floor is a
// libm call without SSE4.1 in the baseline ISA, and this runs six times per box step.
inline std::int64_t floorToInt(double x) noexcept {
  const auto i = static_cast<std::int64_t>(x);  // truncates towards zero
  return i - static_cast<std::int64_t>(static_cast<double>(i) > x);
}

inline VoxelIndex voxelAt(const RayD& r, double t, double inv_res) noexcept {
  return {floorToInt((r.o[0] + t * r.d[0]) * inv_res), floorToInt((r.o[1] + t * r.d[1]) * inv_res),
          floorToInt((r.o[2] + t * r.d[2]) * inv_res)};
}


}  // namespace scoring

using scoring::kInf;
using scoring::kNoBox;
using scoring::kRayBlock;
using scoring::kCacheSize;
using scoring::kCacheWindow;
using scoring::kPacket;
using scoring::Box;
using scoring::FlushDenormalsScope;
using scoring::RayD;
using scoring::slab;
using scoring::QueryLane;
using scoring::QueryContext;
using scoring::GeometryData;
using scoring::clampToBox;
using scoring::floorToInt;
using scoring::voxelAt;
using kernels::VoxelIndex;

struct Scorer::Impl {
  ScoreOptions options;
  kernels::GainParams params;
  kernels::RayPattern pattern;
  std::optional<Aabb> roi;
  kernels::TerrainHeightfield terrain;
  double res = 0.0;
  std::vector<Box> boxes;
  std::vector<double> prob, ent, log_q;  // per box: P_o, w·I(P_o), ln(1 − P_o)
  std::vector<double> weight;            // per box: the information weight w (1 unless setMap() had weights)
  // Per box: the probability the accumulator sees. P_o, except for unresolved voxels (w < 1 in the
  // unknown band), which are opaque: just above the occupied threshold, so they end the ray.
  std::vector<double> step_p;
  GeometryData geometry_data, solid_data;
  std::vector<unsigned> solid_ids;  // boxes outside the unknown band or occupied: what ends an unknown run
  // Transparent model: the main scene holds only the boxes that are not observed free space, and a ray
  // jumps over free space with one closest-box query (see rayBlock()).
  bool sparse = false;
  bool free_dropped = false;  // the transparent model's free boxes were not built (OA, UV)
  std::vector<unsigned> scene_ids;  // sparse: primitive -> box of the main scene
  const unsigned* main_ids = nullptr;
  // The brick grid (ScoreKernel::Grid): when use_grid, it alone is the scene and the boxes are empty.
  scoring::BrickGrid grid;
  bool use_grid = false;
  bool grid_unavailable = false;
  bool weighted = false;  // the scene was built with information weights  // the last setMap() wanted the grid, but the ROI or the classes did not fit
  RTCDevice device = nullptr;
  RTCScene scene = nullptr, solid_scene = nullptr;
  bool has_map = false;
  SceneStats stats;

  explicit Impl(const ScoreOptions& o) : options(o), pattern(o.rays) { configure(o); }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (solid_scene) rtcReleaseScene(solid_scene);
    if (device) rtcReleaseDevice(device);
  }

  void configure(const ScoreOptions& o) {
    const kernels::GainParams p = gainParams(o);
    kernels::validate(p);
    if (o.roi && !o.roi->valid())
      throw InputError("region of interest must be a finite box with min <= max on every axis");
    if (o.threads > 1024)
      throw InputError("thread count " + std::to_string(o.threads) + " is larger than 1024");
    if (o.kernel == ScoreKernel::Grid && !gridServes(p))
      throw InputError(
          "the grid kernel serves the transparent model's whole-ray gains (oa, uv) with a visibility cutoff of "
          "at most 1");
    params = p;
  }

  // Whether the grid can score with these parameters: it passes observed free space over, which is
  // exact only where a free voxel cannot change the accumulator (transparent model, whole-ray gain,
  // cutoff <= 1 so that a free voxel never meets visibility below it).
  static bool gridServes(const kernels::GainParams& p) noexcept {
    return p.model == kernels::GainModel::Transparent && kernels::countsWholeRay(p.kind) && p.min_visibility <= 1.0;
  }
  bool wantsGrid(const ScoreOptions& o, const kernels::GainParams& p) const noexcept {
    return o.kernel != ScoreKernel::Boxes && gridServes(p);
  }

  void build(const OccupancyMap& map, const kernels::InformationWeights* weights);
  void build(const MapFile& file);
  void buildFrom(const OccupancyMap* map, const MapFile* file, const kernels::InformationWeights* weights);
  void update(const OccupancyMap& map, const MapChanges& changes, const kernels::InformationWeights* weights);
  void scoreRange(const CandidateView* cands, std::size_t n, CandidateScore* out) const;
  // The gain of rays r0..r1 of candidate c. `horizon` (may be null) is the terrain's horizon from the
  // candidate's origin: rays it clears skip the terrain clip, which could not shorten them, and the
  // others begin the clip's walk where it says they may first pass below (the same end either way).
  void rayBlock(const CandidateView& c, const kernels::TerrainHorizon* horizon, std::size_t r0,
                std::size_t r1, double& gain, std::size_t& voxels) const;
  void gridRayBlock(const CandidateView& c, const kernels::TerrainHorizon* horizon, std::size_t r0,
                    std::size_t r1, double& gain, std::size_t& voxels) const;
  void block(const CandidateView& c, const kernels::TerrainHorizon* horizon, std::size_t r0, std::size_t r1,
             double& gain, std::size_t& voxels) const {
    if (use_grid) {
      gridRayBlock(c, horizon, r0, r1, gain, voxels);
    } else {
      rayBlock(c, horizon, r0, r1, gain, voxels);
    }
  }
  // SPEC §2b: the ground occludes. The segment's end where the terrain first hides the ray (t1 itself
  // without terrain, or when the horizon shows the ray passes over it as far as t1).
  double groundEnd(const CandidateView& c, const kernels::TerrainHorizon* horizon, const Eigen::Vector3d& d,
                   double t1) const noexcept {
    if (terrain.empty()) return t1;
    if (!horizon) return terrain.clip(c.origin, d, 0.0, t1);
    const double above_until = horizon->aboveUntil(d);  // infinite where the horizon clears the ray
    return above_until > t1 ? t1 : terrain.clip(c.origin, d, 0.0, t1, above_until);
  }
  void query(QueryContext& ctx) const;
  void runQuery1(QueryContext& ctx, bool limited, RTCScene sc) const;
  void querySolid(QueryContext& ctx) const;
  unsigned locate(QueryContext& ctx, const VoxelIndex& v) const;
  void query8(QueryContext& ctx, const int* valid) const;
};

}  // namespace vantage
