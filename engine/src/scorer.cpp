// Production information-gain kernel (SPEC §2): Embree over the octree's leaves.
//
// Geometry. One pass over the OcTree turns every leaf inside the ROI into an axis-aligned box of
// voxels with one P_o, and every missing child (space never observed) into an unknown box
// (P_o = 0.5), so the boxes partition the ROI. Face-adjacent boxes of bit-identical probability and
// equal cross-section are merged (sort-and-sweep along x, y, z: 525k -> 119k boxes on the benchmark
// map). The boxes are an Embree user geometry whose intersect callback decides in double
// precision; a second scene holds only the "solid" boxes (occupied, or known outside the unknown
// band) that end a run of unknown voxels.
//
// Integration. A ray is the chain of boxes it crosses. Each box is one closed-form run of the
// shared RayGainAccumulator: the number of voxels the segment crosses inside it is exact from the
// integer cells of its two ends (1 + Σ|Δi|, what an Amanatides–Woo walk steps through), so a ray
// costs O(boxes crossed), not O(voxels crossed). SPEC §2's δ rule is applied by walking the
// sub-segment [t0 + δ, t1 − δ].
//
// Why it is fast:
//  * Closed-form runs: a merged free box or a big unknown cube is one step, not tens of voxels.
//  * Early exit: the accumulator stops the ray at the occupied endpoint or at the cutoff.
//  * No query in the common case: boxes are disjoint, so the box that contains the ray's current
//    point is *the* answer and a slab test confirms it. Rays are walked in pattern order and follow
//    the previous ray's chain of boxes (neighbouring azimuths cross nearly the same boxes).
//  * Cheap queries otherwise: since the box containing the point exists, the Embree range is
//    limited to a hair around it, which prunes almost the whole BVH; the first boxes of 8
//    neighbouring rays go as one rtcIntersect8 packet.
//  * Rear Side Entropy: below the cutoff inside an unknown run nothing adds any more; only how the
//    run ends matters, and one query on the solid scene answers that instead of a walk.
//  * Exact and deterministic: Embree only proposes boxes (float bounds padded), the callback picks
//    with a fixed tie rule, work is split into fixed (candidate, ray block) tasks whose sums are
//    added in a fixed order: bitwise identical for any thread count (SPEC §5).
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

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"
#include "vantage/kernels/voxel_walk.hpp"

#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#define VANTAGE_SCORER_HAVE_CSR 1
#endif

namespace vantage {
namespace {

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

void boundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* data = static_cast<const GeometryData*>(args->geometryUserPtr);
  const par::CallbackScope scope(data->tokens);
  const Box& b = data->boxes[data->ids ? data->ids[args->primID] : args->primID];
  const double res = data->res;
  RTCBounds* o = args->bounds_o;
  auto lower = [](double x) {
    return static_cast<float>(x - 1e-4 - 1e-6 * std::abs(x));
  };  // pad: float traversal only proposes
  auto upper = [](double x) { return static_cast<float>(x + 1e-4 + 1e-6 * std::abs(x)); };
  o->lower_x = lower(b.lo[0] * res);
  o->lower_y = lower(b.lo[1] * res);
  o->lower_z = lower(b.lo[2] * res);
  o->upper_x = upper(b.hi[0] * res);
  o->upper_y = upper(b.hi[1] * res);
  o->upper_z = upper(b.hi[2] * res);
  o->align0 = o->align1 = 0.0f;
}

// Closest box along the ray from t_cur: minimal max(te, t_cur) over boxes with tx > t_cur and
// te < t_end; ties go to the smaller te, then the smaller box id, so the answer is unique.
void intersectCallback(const RTCIntersectFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<QueryContext*>(args->context);
  const unsigned id = ctx->ids ? ctx->ids[args->primID] : args->primID;
  const Box& box = ctx->boxes[id];
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    QueryLane& lane = ctx->lanes[args->N == 1 ? 0 : i];
    double te, tx;
    if (!slab(box, lane.ray, ctx->res, te, tx)) continue;
    if (!(tx > lane.t_cur) || !(te < lane.t_end)) continue;
    const double hit = std::max(te, lane.t_cur);
    const bool better =
        hit < lane.best_hit ||
        (hit == lane.best_hit && (te < lane.best_te || (te == lane.best_te && id < lane.best)));
    if (!better) continue;
    lane.best = id;
    lane.best_hit = hit;
    lane.best_te = te;
    lane.best_tx = tx;
    // Keep Embree's float range conservative: it must still visit every box that could tie or win.
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* h = RTCRayHitN_HitN(args->rayhit, args->N);
    RTCRayN_tfar(ray, args->N, i) = static_cast<float>(hit + 1e-4 + 1e-6 * std::abs(hit));
    RTCHitN_geomID(h, args->N, i) = args->geomID;
    RTCHitN_primID(h, args->N, i) = id;
  }
}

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

// A box of the scene being built, with the index of its (probability, information weight) pair among
// the scene's distinct pairs, numbered in the order of their bits. 28 bytes: on a site map the build
// emits tens of millions of boxes before merging, and what they cost is the build's peak memory.
struct ClassedBox {
  Box box;
  std::uint32_t cls;
};

// Sort-and-sweep merge along axis a: boxes with equal probability and weight bits (equal class), equal
// extents on the other two axes and touching faces along a become one box. In place: no two boxes of a
// partition share a key (same lower face on a and same extents on b and c would be the same box), so the
// order is total, the parallel sort's result is unique, and the merged boxes come out in key order.
void mergeAlong(int a, std::vector<ClassedBox>& boxes) {
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  par::parallel_sort(boxes.begin(), boxes.end(), [a, b, c](const ClassedBox& x, const ClassedBox& y) {
    return std::tie(x.cls, x.box.lo[b], x.box.hi[b], x.box.lo[c], x.box.hi[c], x.box.lo[a]) <
           std::tie(y.cls, y.box.lo[b], y.box.hi[b], y.box.lo[c], y.box.hi[c], y.box.lo[a]);
  });
  std::size_t n = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const ClassedBox& x = boxes[i];
    if (n > 0) {
      ClassedBox& last = boxes[n - 1];
      if (last.cls == x.cls && last.box.lo[b] == x.box.lo[b] && last.box.hi[b] == x.box.hi[b] &&
          last.box.lo[c] == x.box.lo[c] && last.box.hi[c] == x.box.hi[c] && last.box.hi[a] == x.box.lo[a]) {
        last.box.hi[a] = x.box.hi[a];
        continue;
      }
    }
    boxes[n++] = x;
  }
  boxes.resize(n);
  boxes.shrink_to_fit();
}

}  // namespace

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
    params = p;
  }

  void build(const OccupancyMap& map, const kernels::InformationWeights* weights);
  void scoreRange(const CandidateView* cands, std::size_t n, CandidateScore* out) const;
  void rayBlock(const CandidateView& c, std::size_t r0, std::size_t r1, double& gain,
                std::size_t& voxels) const;
  void query(QueryContext& ctx) const;
  void runQuery1(QueryContext& ctx, bool limited, RTCScene sc) const;
  void querySolid(QueryContext& ctx) const;
  unsigned locate(QueryContext& ctx, const VoxelIndex& v) const;
  void query8(QueryContext& ctx, const int* valid) const;
};

void Scorer::Impl::build(const OccupancyMap& map, const kernels::InformationWeights* weights) {
  if (weights && weights->empty()) weights = nullptr;
  const auto start = std::chrono::steady_clock::now();
  res = map.resolution();
  roi = options.roi ? options.roi : (map.roi() ? map.roi() : map.knownBounds());
  boxes.clear();
  prob.clear();
  ent.clear();
  log_q.clear();
  weight.clear();
  step_p.clear();
  std::size_t leaves = 0;
  if (roi) {
    const octomap::OcTree& tree = map.tree();
    const VoxelIndex rlo = kernels::voxelOf(roi->min, res), rhi = kernels::voxelOf(roi->max, res);
    const int depth = static_cast<int>(tree.getTreeDepth());
    const std::int64_t half_range = std::int64_t{1} << (depth - 1);
    // Under the transparent model a ray passes observed free space as if it were not there, and the
    // scene holds only the other boxes; for OA and UV no query needs the free ones either (the rear-
    // side gains do: a free voxel ends an unknown run, see solid_ids), so they are not built at all:
    // on a house map 2.0 M of 2.1 M emitted boxes, and most of the build's time.
    const bool drop_free = params.model == kernels::GainModel::Transparent &&
                           (params.kind == kernels::GainKind::OcclusionAware ||
                            params.kind == kernels::GainKind::UnobservedVoxel);
    free_dropped = drop_free;
    // Emits box [lo, lo + size)³ clipped to the ROI's voxel range (rays never leave it). Two passes over
    // the tree: the first counts the boxes, so the second writes them into memory reserved once (a growing
    // vector would hold its old and new copies at once, twice the boxes' memory on a site map).
    std::vector<ClassedBox> built;
    std::size_t count = 0;
    bool counting = true;
    // (probability bits, weight bits) -> class, numbered as first met; renumbered in bit order below.
    std::map<std::pair<std::uint64_t, std::uint64_t>, std::uint32_t> classes;
    std::pair<std::uint64_t, std::uint64_t> last_bits{~0ull, ~0ull};
    std::uint32_t last_class = 0;
    auto emit = [&](const std::array<std::int64_t, 3>& lo, std::int64_t size, double p, double w) {
      if (drop_free && p < params.unknown_low) return;  // (a free box, no weight can matter there)
      ClassedBox b;
      for (int a = 0; a < 3; ++a) {
        const std::int64_t l = std::max(lo[a], rlo[a]), h = std::min(lo[a] + size, rhi[a] + 1);
        if (l >= h) return;
        b.box.lo[a] = static_cast<std::int32_t>(l);
        b.box.hi[a] = static_cast<std::int32_t>(h);
      }
      if (counting) {
        ++count;
        return;
      }
      std::pair<std::uint64_t, std::uint64_t> bits;
      std::memcpy(&bits.first, &p, sizeof p);
      std::memcpy(&bits.second, &w, sizeof w);
      if (bits != last_bits) {
        last_bits = bits;
        last_class = classes.emplace(bits, static_cast<std::uint32_t>(classes.size())).first->second;
      }
      b.cls = last_class;
      built.push_back(b);
    };
    // One pass over the tree: known leaves become boxes of their probability, and missing children
    // (never observed) become unknown boxes (P_o = 0.5), so the boxes partition the ROI and every
    // point of a ray lies in exactly one box. A cube holding a voxel with an information weight is
    // split down to single voxels around it (`p` is then the probability the parts inherit).
    std::function<void(const octomap::OcTreeNode*, double, std::array<std::int64_t, 3>, std::int64_t)> visit =
        [&](const octomap::OcTreeNode* node, double p, std::array<std::int64_t, 3> lo, std::int64_t size) {
          for (int a = 0; a < 3; ++a)
            if (lo[a] > rhi[a] || lo[a] + size <= rlo[a]) return;  // outside the ROI
          const std::int64_t h = size / 2;
          auto child = [&](unsigned i) {
            return std::array<std::int64_t, 3>{lo[0] + ((i & 1) ? h : 0), lo[1] + ((i & 2) ? h : 0),
                                               lo[2] + ((i & 4) ? h : 0)};
          };
          if (node && tree.nodeHasChildren(node)) {
            for (unsigned i = 0; i < 8; ++i)
              visit(tree.nodeChildExists(node, i) ? tree.getNodeChild(node, i) : nullptr, 0.5, child(i), h);
            return;
          }
          if (node) {
            ++leaves;
            p = node->getOccupancy();
          }
          if (weights && size > 1 && weights->anyIn(lo, size)) {
            for (unsigned i = 0; i < 8; ++i) visit(nullptr, p, child(i), h);
            return;
          }
          emit(lo, size, p, weights && size == 1 ? weights->at(lo) : 1.0);
        };
    visit(tree.getRoot(), 0.5, {-half_range, -half_range, -half_range}, 2 * half_range);
    built.reserve(count);
    counting = false;
    leaves = 0;
    visit(tree.getRoot(), 0.5, {-half_range, -half_range, -half_range}, 2 * half_range);
    // Classes in the order of their bits, so that sorting by class sorts by (probability, weight) bits.
    std::vector<std::uint32_t> rank(classes.size());
    std::vector<std::pair<double, double>> values(classes.size());
    {
      std::uint32_t r = 0;
      for (const auto& [bits, first_met] : classes) {  // std::map: in bit order
        rank[first_met] = r;
        std::memcpy(&values[r].first, &bits.first, sizeof(double));
        std::memcpy(&values[r].second, &bits.second, sizeof(double));
        ++r;
      }
    }
    for (ClassedBox& b : built) b.cls = rank[b.cls];
    // One round of x, y, z merging: 525k -> 119k boxes on the benchmark map, 3x faster scoring;
    // a second round only merges another 0.02% (measured).
    ThreadArena merge_arena(options.threads);
    merge_arena.execute([&] {
      for (int a = 0; a < 3; ++a) mergeAlong(a, built);
    });
    boxes.resize(built.size());
    prob.resize(built.size());
    weight.resize(built.size());
    for (std::size_t i = 0; i < built.size(); ++i) {
      boxes[i] = built[i].box;
      prob[i] = values[built[i].cls].first;
      weight[i] = values[built[i].cls].second;
    }
    std::vector<ClassedBox>().swap(built);
    ent.resize(prob.size());
    log_q.resize(prob.size());
    step_p.resize(prob.size());
    const double opaque_p = std::nextafter(params.occupied_threshold, 2.0);
    for (std::size_t i = 0; i < prob.size(); ++i) {
      const bool opaque = weight[i] < 1.0 && prob[i] >= params.unknown_low && prob[i] <= params.unknown_high;
      step_p[i] = opaque ? opaque_p : prob[i];
      // H(p) for OA/RSE, the unknown indicator for UV/RSV; times the voxel's information weight
      ent[i] = weight[i] * kernels::voxelInformation(params, prob[i]);
      log_q[i] = std::log1p(-step_p[i]);
    }
  }

  for (RTCScene* sc : {&scene, &solid_scene})
    if (*sc) {
      rtcReleaseScene(*sc);
      *sc = nullptr;
    }
  if (!device) {
    device = rtcNewDevice(nullptr);  // never "threads=N": that installs a process-wide TBB limit
    if (!device) throw std::runtime_error("cannot create the Embree device");
  }
  // The solid subset: boxes that end a run of unknown voxels (occupied, or known outside the
  // band). Rear Side Entropy uses it to jump over an unknown run once its voxels are below the
  // visibility cutoff: one query instead of a walk through every unknown box to the run's end.
  solid_ids.clear();
  for (unsigned i = 0; i < boxes.size(); ++i)
    if (step_p[i] > params.occupied_threshold || step_p[i] < params.unknown_low || step_p[i] > params.unknown_high)
      solid_ids.push_back(i);
  sparse = params.model == kernels::GainModel::Transparent;
  scene_ids.clear();
  if (sparse)
    for (unsigned i = 0; i < boxes.size(); ++i)
      if (!(step_p[i] < params.unknown_low)) scene_ids.push_back(i);
  main_ids = sparse ? scene_ids.data() : nullptr;
  geometry_data = {boxes.data(), res, main_ids};
  solid_data = {boxes.data(), res, solid_ids.data()};
  auto makeScene = [&](GeometryData* data, std::size_t count) {
    RTCScene sc = rtcNewScene(device);
    rtcSetSceneBuildQuality(
        sc, RTC_BUILD_QUALITY_MEDIUM);  // LOW builds 13% faster but scores 8% slower (measured)
    if (count > 0) {
      RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
      rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(count));
      rtcSetGeometryUserData(geom, data);
      rtcSetGeometryBoundsFunction(geom, boundsCallback, data);
      rtcSetGeometryIntersectFunction(geom, intersectCallback);
      rtcCommitGeometry(geom);
      rtcAttachGeometry(sc, geom);
      rtcReleaseGeometry(geom);
    }
    return sc;
  };
  scene = makeScene(&geometry_data, sparse ? scene_ids.size() : boxes.size());
  solid_scene = makeScene(&solid_data, solid_ids.size());
  ThreadArena arena(options.threads);
  arena.execute([&] {  // Embree's parallel build runs in our arena
    const par::CallbackFork geometry_build(geometry_data.tokens), solid_build(solid_data.tokens);
    rtcCommitScene(scene);
    rtcCommitScene(solid_scene);
  });
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree failed to build the scene");
  has_map = true;
  stats.leaves = leaves;
  stats.boxes = boxes.size();
  stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The boxes partition the ROI, so the box containing the ray's current point exists: the query
// range is first limited to a hair around t_cur, which lets Embree prune almost the whole BVH;
// the full range is the fallback for numerical corner cases.
void Scorer::Impl::query(QueryContext& ctx) const {
  QueryLane& lane = ctx.lanes[0];
  lane.reset();
  if (boxes.empty()) return;
  if (sparse) {  // free space between boxes: the closest box ahead, over the full range
    runQuery1(ctx, false, scene);
    return;
  }
  for (const bool limited : {true, false}) {
    runQuery1(ctx, limited, scene);
    if (lane.best != kNoBox) return;
  }
}

// The box of the scene that holds voxel v (kNoBox: none; sparse: observed free space). A query
// from the voxel's centre along +x, a quarter voxel long.
unsigned Scorer::Impl::locate(QueryContext& ctx, const VoxelIndex& v) const {
  QueryLane& q = ctx.lanes[0];
  for (int a = 0; a < 3; ++a) {
    q.ray.o[a] = (static_cast<double>(v[a]) + 0.5) * res;
    q.ray.d[a] = a == 0 ? 1.0 : 0.0;
    q.ray.inv[a] = a == 0 ? 1.0 : kInf;
  }
  q.t_cur = 0.0;
  q.t_end = 0.25 * res;
  query(ctx);
  if (q.best == kNoBox) return kNoBox;
  const Box& b = boxes[q.best];
  for (int a = 0; a < 3; ++a)
    if (v[a] < b.lo[a] || v[a] >= b.hi[a]) return kNoBox;
  return q.best;
}

// First solid box (see build()) from t_cur on, over the full range.
void Scorer::Impl::querySolid(QueryContext& ctx) const {
  ctx.lanes[0].reset();
  if (solid_ids.empty()) return;
  ctx.ids = solid_ids.data();
  runQuery1(ctx, false, solid_scene);
  ctx.ids = main_ids;
}

void Scorer::Impl::runQuery1(QueryContext& ctx, bool limited, RTCScene sc) const {
  QueryLane& lane = ctx.lanes[0];
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(lane.ray.o[0]);
  rh.ray.org_y = static_cast<float>(lane.ray.o[1]);
  rh.ray.org_z = static_cast<float>(lane.ray.o[2]);
  rh.ray.dir_x = static_cast<float>(lane.ray.d[0]);
  rh.ray.dir_y = static_cast<float>(lane.ray.d[1]);
  rh.ray.dir_z = static_cast<float>(lane.ray.d[2]);
  rh.ray.tnear = static_cast<float>(std::max(0.0, lane.t_cur - 1e-4 - 1e-6 * std::abs(lane.t_cur)));
  const double t_far = limited ? std::min(lane.t_end, lane.t_cur) : lane.t_end;
  rh.ray.tfar = static_cast<float>(t_far + 1e-4 + 1e-6 * std::abs(t_far));
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(sc, &ctx.base, &rh);
}

void Scorer::Impl::query8(QueryContext& ctx, const int* valid) const {
  for (unsigned i = 0; i < kPacket; ++i) ctx.lanes[i].reset();
  if (boxes.empty()) return;
  alignas(32) RTCRayHit8 rh;
  for (unsigned i = 0; i < kPacket; ++i) {
    const QueryLane& lane = ctx.lanes[i];
    rh.ray.org_x[i] = static_cast<float>(lane.ray.o[0]);
    rh.ray.org_y[i] = static_cast<float>(lane.ray.o[1]);
    rh.ray.org_z[i] = static_cast<float>(lane.ray.o[2]);
    rh.ray.dir_x[i] = static_cast<float>(lane.ray.d[0]);
    rh.ray.dir_y[i] = static_cast<float>(lane.ray.d[1]);
    rh.ray.dir_z[i] = static_cast<float>(lane.ray.d[2]);
    rh.ray.tnear[i] = static_cast<float>(std::max(0.0, lane.t_cur - 1e-4 - 1e-6 * std::abs(lane.t_cur)));
    // Limited range, as in query(); the sparse scene has gaps, so there the full range.
    const double t_far = sparse ? lane.t_end : std::min(lane.t_end, lane.t_cur);
    rh.ray.tfar[i] = valid[i] ? static_cast<float>(t_far + 1e-4 + 1e-6 * std::abs(t_far)) : -1.0f;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = i;
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect8(valid, scene, &ctx.base, &rh);
}

void Scorer::Impl::rayBlock(const CandidateView& c, std::size_t r0, std::size_t r1, double& gain,
                            std::size_t& voxels) const {
  const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
  const double range = pattern.options().max_range;
  const double delta = kernels::kFaceNudge * res;
  const double inv_res = 1.0 / res;
  const double h_unknown = kernels::voxelInformation(params, 0.5);
  QueryContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // neighbouring rays of one candidate
  ctx.boxes = boxes.data();
  ctx.ids = main_ids;
  ctx.res = res;
  // Sparse scene: what lies between two boxes (or before the first) is observed free space.
  const double p_gap = sparse ? 0.0 : 0.5;
  const double h_gap = sparse ? 0.0 : h_unknown;
  const double log_q_gap = sparse ? 0.0 : std::log1p(-0.5);

  // Per group of kPacket rays: segment set-up, then the first box of every ray (one packet query
  // for the rays the previous ray's first box does not serve), then each ray walked on.
  struct Lane {
    bool live = false;
    VoxelIndex first{}, last{};
    RayD ray{};
    double t_start = 0.0;  // the clipped segment's start (the first voxel's entry)
    double t_cur = 0.0, t_end = 0.0;
    unsigned id = kNoBox;
    double te = 0.0, tx = 0.0;
  };
  // Double buffer of box chains: the previous ray's (read) and this ray's (written), swapped per ray.
  std::array<unsigned, kCacheSize> chains[2];
  unsigned* cache = chains[0].data();
  unsigned* current = chains[1].data();
  std::size_t cache_n = 0;
  double total = 0.0;
  std::size_t total_voxels = 0;
  for (std::size_t g0 = r0; g0 < r1; g0 += kPacket) {
    Lane lanes[kPacket];
    alignas(32) int valid[kPacket] = {0, 0, 0, 0, 0, 0, 0, 0};
    unsigned unresolved = 0;
    const unsigned prev_first = cache_n > 0 ? cache[0] : kNoBox;
    for (unsigned i = 0; i < kPacket && g0 + i < r1; ++i) {
      Lane& L = lanes[i];
      const Eigen::Vector3d d = kernels::worldDirection(pattern, g0 + i, cy, sy);
      double t0, t1;
      if (!kernels::clipSegment(c.origin, d, range, *roi, t0, t1)) continue;
      t1 = terrain.clip(c.origin, d, t0, t1);  // SPEC §2b: the ground occludes (no-op without terrain)
      if (!(t0 < t1)) continue;
      L.live = true;
      L.t_start = t0;
      for (int a = 0; a < 3; ++a) {
        L.ray.o[a] = c.origin[a];
        L.ray.d[a] = d[a];
        L.ray.inv[a] = d[a] != 0.0 ? 1.0 / d[a] : kInf;
      }
      kernels::segmentEndVoxels(c.origin, d, t0, t1, res, L.first, L.last);
      // The voxels on the ray are those the sub-segment [t0 + δ, t1 − δ] passes through (SPEC §2's
      // start/end rule): a sliver of a voxel within δ of either end does not count.
      L.t_cur = t0 + delta;
      L.t_end = t1 - delta;
      if (!(L.t_cur < L.t_end)) {  // a segment shorter than 2δ: the one voxel at its middle
        L.t_cur = 0.5 * (t0 + t1);
        L.t_end = std::nextafter(L.t_cur, kInf);
      }
      double a, b;
      if (prev_first != kNoBox && slab(boxes[prev_first], L.ray, res, a, b) && a <= L.t_cur && L.t_cur < b &&
          a < L.t_end) {
        L.id = prev_first;  // unique box containing the start point (boxes are disjoint)
        L.te = a;
        L.tx = b;
      } else {
        valid[i] = -1;
        ctx.lanes[i].ray = L.ray;
        ctx.lanes[i].t_cur = L.t_cur;
        ctx.lanes[i].t_end = L.t_end;
        ++unresolved;
      }
    }
    if (unresolved > 1) {
      query8(ctx, valid);
      for (unsigned i = 0; i < kPacket; ++i)
        if (valid[i]) {
          if (ctx.lanes[i].best == kNoBox) {  // fallback: the full range, one ray
            const QueryLane keep = ctx.lanes[i];
            ctx.lanes[0] = keep;
            query(ctx);
            ctx.lanes[i] = ctx.lanes[0];
          }
          lanes[i].id = ctx.lanes[i].best;
          lanes[i].te = ctx.lanes[i].best_te;
          lanes[i].tx = ctx.lanes[i].best_tx;
        }
    } else if (unresolved == 1) {
      for (unsigned i = 0; i < kPacket; ++i)
        if (valid[i]) {
          ctx.lanes[0] = ctx.lanes[i];
          query(ctx);
          lanes[i].id = ctx.lanes[0].best;
          lanes[i].te = ctx.lanes[0].best_te;
          lanes[i].tx = ctx.lanes[0].best_tx;
        }
    }

    for (unsigned i = 0; i < kPacket; ++i) {
      Lane& L = lanes[i];
      if (!L.live) continue;
      const RayD& ray = L.ray;
      kernels::RayGainAccumulator acc(params);
      double t_cur = L.t_cur;
      const double t_end = L.t_end;
      VoxelIndex prev{};
      bool have_prev = false, reached_end = false;
      std::int64_t ray_voxels = 0;
      std::size_t hint = 1, current_n = 0;
      unsigned id = L.id;
      double te = L.te, tx = L.tx;
      for (bool first_step = true;; first_step = false) {
        if (!first_step && acc.belowCutoffInUnknownRun()) {
          // RSE: nothing more adds, but the run counts if it ends on an occupied voxel: jump to
          // the first solid box; the band voxels before it are part of the run.
          QueryLane& q = ctx.lanes[0];
          q.ray = ray;
          q.t_cur = t_cur;
          q.t_end = t_end;
          querySolid(ctx);
          if (q.best != kNoBox) acc.add(step_p[q.best], ent[q.best], 1, log_q[q.best]);
          reached_end = true;  // a void ray (no solid box) gives nothing either
          break;
        }
        if (!first_step) {
          // Coherence cache: the previous ray's chain of boxes, followed in step from the box after
          // the last match. A box that contains the current point is the unique closest box (see
          // the design note).
          id = kNoBox;
          const std::size_t window = std::min(cache_n, kCacheWindow);
          for (std::size_t j = 0; j < window; ++j) {
            const std::size_t k = (hint + j) % cache_n;  // from the hint on, wrapping
            double a, b;
            if (slab(boxes[cache[k]], ray, res, a, b) && a <= t_cur && t_cur < b && a < t_end) {
              id = cache[k];
              te = a;
              tx = b;
              hint = k + 1;
              break;
            }
          }
          if (id == kNoBox) {
            QueryLane& q = ctx.lanes[0];
            q.ray = ray;
            q.t_cur = t_cur;
            q.t_end = t_end;
            query(ctx);
            id = q.best;
            te = q.best_te;
            tx = q.best_tx;
          }
        }
        if (id == kNoBox) break;
        if (current_n < kCacheSize) current[current_n++] = id;
        const Box& box = boxes[id];
        const double t_in = std::max(te, t_cur);
        const VoxelIndex bf = clampToBox(voxelAt(ray, t_in + delta, inv_res), box);
        const VoxelIndex bl = clampToBox(voxelAt(ray, std::min(tx, t_end + delta) - delta, inv_res), box);
        const std::int64_t gap =
            have_prev ? kernels::voxelsBetween(prev, bf) - 2 : kernels::voxelsBetween(L.first, bf) - 1;
        if (gap > 0) {
          // Voxels between two boxes of the walk. Sparse: observed free space. Either model: where the
          // ray passes a voxel edge or corner exactly, the voxels the DDA visits there, which touch
          // the ray only at that edge: each gets its own box's values (a paper-model gap is never
          // anything else; a sparse one of one or two voxels may be).
          ray_voxels += gap;
          bool more = true;
          if (!sparse || gap <= 2) {
            const Eigen::Vector3d ro(ray.o[0], ray.o[1], ray.o[2]), rd(ray.d[0], ray.d[1], ray.d[2]);
            VoxelIndex c = have_prev ? prev : L.first;
            double t_c = have_prev ? t_cur : L.t_start;
            for (std::int64_t g = 0; g < gap && more; ++g) {
              if (have_prev || g > 0) {
                const int a = kernels::nextAxis(ro, rd, res, c, bf, t_c);
                if (a < 0) break;
                c[a] += rd[a] > 0.0 ? 1 : -1;
              }
              // Sparse: a voxel the ray crosses over a positive length and no box holds is free; only
              // one it touches at a point (entered and left at the same t) may be another box's.
              bool touch = !sparse;
              if (sparse && (have_prev || g > 0)) {
                double t_out = kInf;
                if (c != bf) (void)kernels::nextAxis(ro, rd, res, c, bf, t_out);
                touch = !(t_out > t_c);
              }
              const unsigned v = touch ? locate(ctx, c) : kNoBox;
              more = v == kNoBox ? acc.add(p_gap, h_gap, 1, log_q_gap, t_c)
                                 : acc.add(step_p[v], ent[v], 1, log_q[v], t_c);
            }
          } else {
            more = acc.add(p_gap, h_gap, gap, log_q_gap, have_prev ? t_cur : L.t_start);
          }
          if (!more) {
            reached_end = true;
            break;
          }
        }
        const std::int64_t k = kernels::voxelsBetween(bf, bl);
        ray_voxels += k;
        // Entry of the run's first voxel, for the frontier weight: the segment's start for the ray's
        // first box (its start voxel is entered at t0), else the box's entry face.
        const double t_entry = have_prev || gap > 0 ? t_in : L.t_start;
        if (!acc.add(step_p[id], ent[id], k, log_q[id], t_entry) || tx >= t_end) {
          reached_end = true;
          break;
        }
        prev = bl;
        have_prev = true;
        t_cur = tx;
      }
      if (!reached_end) {  // unknown space up to the segment's end
        const std::int64_t k =
            have_prev ? kernels::voxelsBetween(prev, L.last) - 1 : kernels::voxelsBetween(L.first, L.last);
        if (k > 0) {
          ray_voxels += k;
          acc.add(p_gap, h_gap, k, log_q_gap, have_prev ? t_cur : L.t_start);
        }
      }
      total += acc.gain();
      total_voxels += static_cast<std::size_t>(ray_voxels);
      std::swap(cache, current);
      cache_n = current_n;
    }
  }
  gain = total;
  voxels = total_voxels;
}

void Scorer::Impl::scoreRange(const CandidateView* cands, std::size_t n, CandidateScore* out) const {
  const std::size_t rays = pattern.size();
  const std::size_t blocks = (rays + kRayBlock - 1) / kRayBlock;
  std::vector<double> slot_gain(n * blocks, 0.0);
  std::vector<std::size_t> slot_voxels(n * blocks, 0);
  if (roi && rays > 0) {
    ThreadArena arena(options.threads);
    arena.execute([&] {
      // simple_partitioner + grain 1: a fixed partition into (candidate, block) tasks (SPEC §5).
      par::parallel_for(
          tbb::blocked_range<std::size_t>(0, n * blocks, 1),
          [&](const tbb::blocked_range<std::size_t>& range) {
            FlushDenormalsScope ftz;
            for (std::size_t t = range.begin(); t != range.end(); ++t) {
              const std::size_t ci = t / blocks, b = t % blocks;
              const std::size_t r0 = b * kRayBlock, r1 = std::min(rays, r0 + kRayBlock);
              rayBlock(cands[ci], r0, r1, slot_gain[t], slot_voxels[t]);
            }
          },
          tbb::simple_partitioner());
    });
  }
  for (std::size_t i = 0; i < n; ++i) {
    CandidateScore s;
    for (std::size_t b = 0; b < blocks; ++b) {  // fixed order: bitwise identical for any thread count
      s.gain += slot_gain[i * blocks + b];
      s.voxels += slot_voxels[i * blocks + b];
    }
    s.rays = rays;
    s.gain_per_ray = rays > 0 ? s.gain / static_cast<double>(rays) : 0.0;
    out[i] = s;
  }
}

kernels::GainParams gainParams(const ScoreOptions& o) noexcept {
  kernels::GainParams p;
  p.kind = o.gain;
  p.min_visibility = o.min_visibility;
  p.unknown_low = o.unknown_low;
  p.unknown_high = o.unknown_high;
  p.model = o.model;
  p.weight_near = o.weight_near;
  p.weight_far = o.weight_far;
  p.weight_dense = o.weight_dense;
  p.endpoint_information = o.endpoint_information;
  p.unknown_transmittance = o.unknown_transmittance;
  return p;
}

Scorer::Scorer(const ScoreOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Scorer::~Scorer() = default;
Scorer::Scorer(Scorer&&) noexcept = default;
Scorer& Scorer::operator=(Scorer&&) noexcept = default;

void Scorer::setMap(const OccupancyMap& map, const kernels::InformationWeights* weights) {
  impl_->build(map, weights);
}

void Scorer::setTerrain(kernels::TerrainHeightfield terrain) {
  impl_->terrain = std::move(terrain);
}

void Scorer::setOptions(const ScoreOptions& options) {
  impl_->configure(options);
  const bool same_pattern = options.rays.angular_step_deg == impl_->options.rays.angular_step_deg &&
                            options.rays.min_elevation_deg == impl_->options.rays.min_elevation_deg &&
                            options.rays.max_elevation_deg == impl_->options.rays.max_elevation_deg &&
                            options.rays.max_range == impl_->options.rays.max_range &&
                            options.rays.roll_scan == impl_->options.rays.roll_scan &&
                            options.rays.beam_min_deg == impl_->options.rays.beam_min_deg &&
                            options.rays.beam_max_deg == impl_->options.rays.beam_max_deg &&
                            options.rays.roll_min_deg == impl_->options.rays.roll_min_deg &&
                            options.rays.roll_max_deg == impl_->options.rays.roll_max_deg;
  if (!same_pattern) impl_->pattern = kernels::RayPattern(options.rays);
  const bool same_roi = options.roi.has_value() == impl_->options.roi.has_value() &&
                        (!options.roi || (options.roi->min == impl_->options.roi->min &&
                                          options.roi->max == impl_->options.roi->max));
  const bool same_band = options.unknown_low == impl_->options.unknown_low &&
                         options.unknown_high == impl_->options.unknown_high &&
                         options.model == impl_->options.model;
  impl_->options = options;
  // The scene was clipped to the old ROI and its solid subset (and, for the transparent model, its
  // main scene) chosen with the old band and model.
  const bool rear_side = options.gain == kernels::GainKind::RearSideEntropy ||
                         options.gain == kernels::GainKind::RearSideVoxel;
  if (!same_roi || !same_band || (impl_->free_dropped && rear_side)) {
    impl_->has_map = false;
    return;
  }
  // The per-box information depends on the gain kind (entropy or unknown indicator).
  for (std::size_t i = 0; i < impl_->prob.size(); ++i)
    impl_->ent[i] = impl_->weight[i] * kernels::voxelInformation(impl_->params, impl_->prob[i]);
}

const ScoreOptions& Scorer::options() const noexcept {
  return impl_->options;
}

const kernels::RayPattern& Scorer::pattern() const noexcept {
  return impl_->pattern;
}

std::vector<CandidateScore> Scorer::score(const std::vector<CandidateView>& candidates,
                                          const ProgressFn& progress) const {
  if (!impl_->has_map) throw std::logic_error("Scorer::score() called before setMap()");
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (!candidates[i].origin.allFinite() || !std::isfinite(candidates[i].yaw))
      throw InputError("candidate " + std::to_string(i) + " has a non-finite origin or yaw");
  std::vector<CandidateScore> out(candidates.size());
  // With a progress callback, work goes in chunks of candidates so it can be reported from this
  // thread; the per-ray arithmetic and the summation order are the same either way.
  const std::size_t chunk = progress ? 8 : std::max<std::size_t>(candidates.size(), 1);
  for (std::size_t i = 0; i < candidates.size(); i += chunk) {
    const std::size_t n = std::min(chunk, candidates.size() - i);
    impl_->scoreRange(candidates.data() + i, n, out.data() + i);
    if (progress) progress(i + n, candidates.size());
  }
  return out;
}

std::vector<double> Scorer::rayGains(const CandidateView& candidate) const {
  if (!impl_->has_map) throw std::logic_error("Scorer::rayGains() called before setMap()");
  if (!candidate.origin.allFinite() || !std::isfinite(candidate.yaw))
    throw InputError("the candidate has a non-finite origin or yaw");
  const std::size_t rays = impl_->pattern.size();
  std::vector<double> out(rays, 0.0);
  if (!impl_->roi || rays == 0) return out;
  ThreadArena arena(impl_->options.threads);
  arena.execute([&] {
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, rays, 64),
        [&](const tbb::blocked_range<std::size_t>& range) {
          FlushDenormalsScope ftz;
          for (std::size_t r = range.begin(); r != range.end(); ++r) {
            std::size_t voxels = 0;
            impl_->rayBlock(candidate, r, r + 1, out[r], voxels);
          }
        },
        tbb::simple_partitioner());
  });
  return out;
}

Scorer::SceneStats Scorer::sceneStats() const noexcept {
  return impl_->stats;
}
std::optional<Aabb> Scorer::roi() const noexcept {
  return impl_->roi;
}

}  // namespace vantage
