// The production information-gain kernel's scene (SPEC §2): the octree's leaves as Embree boxes; the
// rays that cross them are integrated in scorer.cpp.
//
// Geometry. One pass over the OcTree turns every leaf inside the ROI into an axis-aligned box of
// voxels with one P_o, and every missing child (space never observed) into an unknown box
// (P_o = 0.5), so the boxes partition the ROI. Face-adjacent boxes of bit-identical probability and
// equal cross-section are merged (sort-and-sweep along x, y, z: 525k -> 119k boxes on the benchmark
// map). The boxes are an Embree user geometry whose intersect callback decides in double
// precision; a second scene holds only the "solid" boxes (occupied, or known outside the unknown
// band) that end a run of unknown voxels.
#include "scorer_impl.hpp"
#include "vantage/engine/map_file.hpp"

namespace vantage {
namespace {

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

void Scorer::Impl::build(const OccupancyMap& map, const kernels::InformationWeights* weights) {
  buildFrom(&map, nullptr, weights);
}

void Scorer::Impl::build(const MapFile& file) {
  buildFrom(nullptr, &file, nullptr);
}

void Scorer::Impl::buildFrom(const OccupancyMap* map, const MapFile* file, const kernels::InformationWeights* weights) {
  if (weights && weights->empty()) weights = nullptr;
  const auto start = std::chrono::steady_clock::now();
  res = map ? map->resolution() : file->resolution();
  // A file's tree has no ROI of its own (OccupancyMap::load sets none).
  roi = options.roi ? options.roi : map ? (map->roi() ? map->roi() : map->knownBounds()) : file->knownBounds();
  use_grid = false;
  grid_unavailable = false;
  weighted = weights != nullptr;
  if (roi && wantsGrid(options, params)) {
    const VoxelIndex rlo = kernels::voxelOf(roi->min, res), rhi = kernels::voxelOf(roi->max, res);
    if (scoring::BrickGrid::fits(rlo, rhi)) {
      try {
        ThreadArena arena(options.threads);  // the slabs are poured in parallel
        arena.execute([&] {
          if (map) {
            grid.build(map->tree(), rlo, rhi, params, weights);
          } else {
            grid.build(file->index(), rlo, rhi, params);  // the bricks straight from the file's bytes
          }
        });
        use_grid = true;
      } catch (const std::length_error&) {
        grid_unavailable = true;
      }
    } else {
      grid_unavailable = true;
    }
    if (grid_unavailable && options.kernel == ScoreKernel::Grid)
      throw InputError("the grid kernel cannot hold this map: its ROI spans more than 2^26 bricks of 8 voxels, "
                       "or it has more than 65 535 distinct (P_o, weight) pairs");
  }
  if (!use_grid) grid.clear();
  boxes.clear();
  prob.clear();
  ent.clear();
  log_q.clear();
  weight.clear();
  step_p.clear();
  std::size_t leaves = 0;
  std::optional<OccupancyMap> read;  // the box kernel needs the file's tree
  if (roi && !use_grid && !map) map = &read.emplace(file->tree(options.threads));
  if (roi && !use_grid) {
    const octomap::OcTree& tree = map->tree();
    const VoxelIndex rlo = kernels::voxelOf(roi->min, res), rhi = kernels::voxelOf(roi->max, res);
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
    // Two passes over the tree's leaves in the ROI (leaf_walk.hpp): the cubes partition the ROI, so
    // every point of a ray lies in exactly one box.
    scoring::visitTreeLeaves(tree, rlo, rhi, weights, emit, &leaves);
    built.reserve(count);
    counting = false;
    leaves = 0;
    scoring::visitTreeLeaves(tree, rlo, rhi, weights, emit, &leaves);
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
  stats.leaves = use_grid ? grid.leaves() : leaves;
  stats.boxes = boxes.size();
  stats.grid = use_grid;
  stats.bricks = grid.bricks();
  stats.mixed_bricks = grid.mixedBricks();
  stats.scene_bytes = grid.bytes();
  stats.classes = use_grid ? grid.classes() - 1 : 0;
  stats.incremental = false;
  stats.poured_bricks = 0;
  stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Scorer::Impl::update(const OccupancyMap& map, const MapChanges& changes,
                          const kernels::InformationWeights* weights) {
  if (weights && weights->empty()) weights = nullptr;
  const std::optional<Aabb> want = options.roi ? options.roi : (map.roi() ? map.roi() : map.knownBounds());
  const bool same_roi = want && roi && want->min == roi->min && want->max == roi->max;
  if (!has_map || !use_grid || weights || weighted || map.resolution() != res || !same_roi) {
    build(map, weights);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  ThreadArena arena(options.threads);  // the bricks are poured in parallel, stored in order
  arena.execute([&] { stats.poured_bricks = grid.update(map.tree(), changes, params); });
  stats.incremental = true;
  stats.mixed_bricks = grid.mixedBricks();
  stats.scene_bytes = grid.bytes();
  stats.classes = grid.classes() - 1;
  stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace vantage
