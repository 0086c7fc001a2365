// The Scorer and its box kernel (SPEC §2): Embree over the octree's leaves. The box scene, one box per
// homogeneous run of leaves, is built in scene_build.cpp. The grid kernel (the default model's OA and
// UV) walks the bricks of brick_grid.cpp; its per-ray loop, gridRayBlock(), is here beside rayBlock().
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
#include "scorer_impl.hpp"

namespace vantage {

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

void Scorer::Impl::rayBlock(const CandidateView& c, const kernels::TerrainHorizon* horizon, std::size_t r0,
                            std::size_t r1, double& gain, std::size_t& voxels) const {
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
      const double ground = groundEnd(c, horizon, d, t1);
      if (!kernels::groundLeavesSegment(t0, t1, ground, res)) continue;
      t1 = ground;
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
      const Eigen::Vector3d ro(ray.o[0], ray.o[1], ray.o[2]), rd(ray.d[0], ray.d[1], ray.d[2]);
      // The frontier's entry cosine (ig.frontier_weight.incidence), only while the frontier is unset.
      const auto cosAt = [&](const VoxelIndex& v) { return kernels::entryCosine(ro, rd, res, v); };
      // The voxel the walk enters after v on its way to `to` (v != to).
      const auto after = [&](VoxelIndex v, const VoxelIndex& to) {
        double t_unused;
        const int a = kernels::nextAxis(ro, rd, res, v, to, t_unused);
        if (a >= 0) v[a] += rd[a] > 0.0 ? 1 : -1;
        return v;
      };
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
              const double cv = acc.needsIncidence() ? cosAt(c) : 1.0;
              more = v == kNoBox ? acc.add(p_gap, h_gap, 1, log_q_gap, t_c, cv)
                                 : acc.add(step_p[v], ent[v], 1, log_q[v], t_c, cv);
            }
          } else {
            const double cv = acc.needsIncidence() ? cosAt(have_prev ? after(prev, bf) : L.first) : 1.0;
            more = acc.add(p_gap, h_gap, gap, log_q_gap, have_prev ? t_cur : L.t_start, cv);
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
        const double cv = acc.needsIncidence() ? cosAt(bf) : 1.0;
        if (!acc.add(step_p[id], ent[id], k, log_q[id], t_entry, cv) || tx >= t_end) {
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
          const double cv = acc.needsIncidence() ? cosAt(have_prev ? after(prev, L.last) : L.first) : 1.0;
          acc.add(p_gap, h_gap, k, log_q_gap, have_prev ? t_cur : L.t_start, cv);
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

// The grid kernel: per ray, SPEC §2's clipped segment and end voxels (as the reference walk takes
// them), then the DDA over the bricks (BrickGrid::walk).
void Scorer::Impl::gridRayBlock(const CandidateView& c, const kernels::TerrainHorizon* horizon,
                                std::size_t r0, std::size_t r1, double& gain, std::size_t& voxels) const {
  const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
  const double range = pattern.options().max_range;
  double total = 0.0;
  std::size_t total_voxels = 0;
  for (std::size_t r = r0; r < r1; ++r) {
    const Eigen::Vector3d d = kernels::worldDirection(pattern, r, cy, sy);
    double t0, t1;
    if (!kernels::clipSegment(c.origin, d, range, *roi, t0, t1)) continue;
    const double ground = groundEnd(c, horizon, d, t1);
    if (!kernels::groundLeavesSegment(t0, t1, ground, res)) continue;
    t1 = ground;
    VoxelIndex first, last;
    kernels::segmentEndVoxels(c.origin, d, t0, t1, res, first, last);
    kernels::RayGainAccumulator acc(params);
    total_voxels += static_cast<std::size_t>(grid.walk(c.origin, d, res, t0, first, last, acc));
    total += acc.gain();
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
      // The terrain's horizon from each candidate first (one task per candidate): it lets most rays
      // that climb skip the clip. It changes no result, so the partition of the work is free.
      std::vector<kernels::TerrainHorizon> horizons(terrain.empty() ? 0 : n);
      if (!horizons.empty())
        par::parallel_for(
            tbb::blocked_range<std::size_t>(0, n, 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
              for (std::size_t i = range.begin(); i != range.end(); ++i)
                horizons[i] = terrain.horizon(cands[i].origin, pattern.options().max_range);
            },
            tbb::simple_partitioner());
      // simple_partitioner + grain 1: a fixed partition into (candidate, block) tasks (SPEC §5).
      par::parallel_for(
          tbb::blocked_range<std::size_t>(0, n * blocks, 1),
          [&](const tbb::blocked_range<std::size_t>& range) {
            FlushDenormalsScope ftz;
            for (std::size_t t = range.begin(); t != range.end(); ++t) {
              const std::size_t ci = t / blocks, b = t % blocks;
              const std::size_t r0 = b * kRayBlock, r1 = std::min(rays, r0 + kRayBlock);
              block(cands[ci], horizons.empty() ? nullptr : &horizons[ci], r0, r1, slot_gain[t],
                    slot_voxels[t]);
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

ScoreKernel parseScoreKernel(const std::string& name) {
  if (name == "auto") return ScoreKernel::Automatic;
  if (name == "boxes") return ScoreKernel::Boxes;
  if (name == "grid") return ScoreKernel::Grid;
  throw InputError("unknown scoring kernel '" + name + "' (expected auto, boxes or grid)");
}

const char* scoreKernelName(ScoreKernel kernel) noexcept {
  switch (kernel) {
    case ScoreKernel::Boxes:
      return "boxes";
    case ScoreKernel::Grid:
      return "grid";
    case ScoreKernel::Automatic:
      break;
  }
  return "auto";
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
  p.weight_incidence = o.weight_incidence;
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

void Scorer::setMap(const MapFile& file) {
  impl_->build(file);
}

void Scorer::updateMap(const OccupancyMap& map, const MapChanges& changes,
                       const kernels::InformationWeights* weights) {
  impl_->update(map, changes, weights);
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
  // A scene is the one setMap() would build now only if the kernel it chose is still the one chosen.
  const bool same_kernel =
      (impl_->wantsGrid(options, impl_->params) && !impl_->grid_unavailable) == impl_->use_grid;
  if (!same_roi || !same_band || (impl_->free_dropped && rear_side) || !same_kernel) {
    impl_->has_map = false;
    return;
  }
  if (impl_->use_grid) impl_->grid.setParams(impl_->params);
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
  // thread, and with terrain in chunks of kHorizonChunk (each candidate's TerrainHorizon is 24 KiB:
  // 12 MiB a chunk however many candidates); the per-ray arithmetic and the summation order are the
  // same either way.
  constexpr std::size_t kHorizonChunk = 512;
  const std::size_t chunk = progress                  ? 8
                            : !impl_->terrain.empty() ? kHorizonChunk
                                                      : std::max<std::size_t>(candidates.size(), 1);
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
            impl_->block(candidate, nullptr, r, r + 1, out[r], voxels);  // each ray clipped on its own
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
