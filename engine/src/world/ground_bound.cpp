// The ground-visible bound (SPEC §4b): a pose grid over the walkable ground reachable from the start,
// and one exact occlusion ray per (sample, pose) pair tried, against every mesh of the scene (Embree).
#include "vantage/engine/ground_bound.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// One Embree scene of the object and the environment (every mesh the LiDAR sees).
class OcclusionScene {
 public:
  OcclusionScene(const Scene& scene, ThreadArena& arena) {
    device_ = rtcNewDevice(nullptr);  // never "threads=N": that installs a process-wide TBB limit
    if (device_ == nullptr) throw std::runtime_error("Embree device creation failed");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);  // no missed hits on shared edges
    for (const TriangleMesh* mesh : {&scene.object(), &scene.environment()}) {
      if (mesh->empty()) continue;
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh->vertices.size()));
      for (std::size_t i = 0; i < mesh->vertices.size(); ++i)
        for (int c = 0; c < 3; ++c) v[3 * i + static_cast<std::size_t>(c)] = mesh->vertices[i][c];
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh->triangles.size()));
      for (std::size_t i = 0; i < mesh->triangles.size(); ++i)
        for (int c = 0; c < 3; ++c)
          idx[3 * i + static_cast<std::size_t>(c)] = static_cast<unsigned>(mesh->triangles[i][c]);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene_, g);
      rtcReleaseGeometry(g);
    }
    arena.execute([this] {
      enableFlushDenormals();
      rtcCommitScene(scene_);
    });
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("Embree scene build failed");
  }
  ~OcclusionScene() {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    if (device_ != nullptr) rtcReleaseDevice(device_);
  }
  OcclusionScene(const OcclusionScene&) = delete;
  OcclusionScene& operator=(const OcclusionScene&) = delete;

  /// Whether a surface lies on the ray o + t·d (d unit), t in [0, tfar].
  [[nodiscard]] bool occluded(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    ray.org_x = static_cast<float>(o.x());
    ray.org_y = static_cast<float>(o.y());
    ray.org_z = static_cast<float>(o.z());
    ray.dir_x = static_cast<float>(d.x());
    ray.dir_y = static_cast<float>(d.y());
    ray.dir_z = static_cast<float>(d.z());
    ray.tnear = 0.0f;
    ray.tfar = static_cast<float>(tfar);
    ray.mask = 0xFFFFFFFFu;
    rtcOccluded1(scene_, &context, &ray);
    return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
  }
  /// The segment from a to b.
  [[nodiscard]] bool blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const Eigen::Vector3d v = b - a;
    const double len = v.norm();
    return len > 0.0 && occluded(a, v / len, len);
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

void checkFinite(double v, const char* name) {
  if (!std::isfinite(v)) throw InputError(std::string("ground bound: ") + name + " must be finite");
}

/// FNV-1a over bytes (a stable key across runs and machines of one byte order).
class Fnv1a {
 public:
  void add(const void* data, std::size_t n) noexcept {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void add(double v) noexcept { add(&v, sizeof v); }
  void add(const TriangleMesh& m) noexcept {
    const std::uint64_t nv = m.vertices.size(), nt = m.triangles.size();
    add(&nv, sizeof nv);
    add(&nt, sizeof nt);
    for (const auto& v : m.vertices) add(v.data(), 3 * sizeof(float));
    for (const auto& t : m.triangles) add(t.data(), 3 * sizeof(int));
  }
  [[nodiscard]] std::uint64_t value() const noexcept { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace

void GroundBoundOptions::validate() const {
  for (const auto& [v, name] : {std::pair{grid, "grid"}, std::pair{reach, "reach"}, std::pair{min_reach, "min_reach"},
                                std::pair{reach_per_height, "reach_per_height"}, std::pair{mount_height, "mount_height"},
                                std::pair{min_elevation_deg, "min_elevation_deg"},
                                std::pair{max_elevation_deg, "max_elevation_deg"}, std::pair{roll_deg, "roll_deg"},
                                std::pair{max_range, "max_range"}, std::pair{footprint_radius, "footprint_radius"},
                                std::pair{step_height, "step_height"}, std::pair{clearance, "clearance"},
                                std::pair{noise_margin, "noise_margin"}})
    checkFinite(v, name);
  if (!(grid > 0.0)) throw InputError("ground bound: grid must be > 0 m");
  if (!(max_range > 0.0)) throw InputError("ground bound: max_range must be > 0 m");
  if (!(coverage.sample_spacing > 0.0) || !(coverage.radius > 0.0))
    throw InputError("ground bound: the sample spacing and radius must be > 0 m");
  if (min_elevation_deg > max_elevation_deg)
    throw InputError("ground bound: min_elevation_deg must not exceed max_elevation_deg");
  if (footprint_radius < 0.0 || step_height < 0.0 || clearance <= step_height || mount_height <= 0.0 ||
      roll_deg < 0.0 || min_reach < 0.0 || reach_per_height < 0.0 || noise_margin < 0.0)
    throw InputError("ground bound: footprint, heights, roll and reach must be >= 0, clearance above the step");
}

double GroundBoundOptions::reachFor(const Scene& scene) const {
  if (reach > 0.0) return reach;
  const Aabb box = scene.objectBounds();
  const Pose2 s = scene.startPose();
  const double ground = scene.groundHeight(s.x, s.y);
  const double height = box.max.z() - (std::isfinite(ground) ? ground : box.min.z());
  return std::max(min_reach, reach_per_height * std::max(0.0, height));
}

std::uint64_t groundBoundKey(const Scene& scene, const GroundBoundOptions& o) {
  Fnv1a h;
  const char tag[] = "vantage ground bound v1";
  h.add(tag, sizeof tag);
  h.add(scene.object());
  h.add(scene.environment());
  const Pose2 s = scene.startPose();
  for (double v : {s.x, s.y, s.yaw, scene.groundPlaneHeight().value_or(std::nan("")), scene.roiMargin(),
                   o.grid, o.reachFor(scene), o.mount_height, o.min_elevation_deg, o.max_elevation_deg, o.roll_deg,
                   o.max_range, o.footprint_radius, o.step_height, o.clearance, o.coverage.sample_spacing,
                   o.coverage.radius, o.noise_margin})
    h.add(v);
  h.add(&o.coverage.seed, sizeof o.coverage.seed);
  const std::uint64_t cap = o.max_samples;
  h.add(&cap, sizeof cap);
  for (const auto& part : scene.surroundings()) {
    const char walkable = part.walkable ? 1 : 0;
    h.add(&walkable, 1);
  }
  return h.value();
}

GroundBound groundVisibleBound(const Scene& scene, const GroundBoundOptions& options) {
  options.validate();
  ThreadArena arena(options.threads);
  const OcclusionScene occ(scene, arena);
  GroundBound out;
  out.reach = options.reachFor(scene);

  // ---- The pose grid, aligned on the start pose.
  const double g = options.grid;
  const Pose2 start = scene.startPose();
  const Aabb roi = scene.roi();
  const auto lo = [&](double min, double s) { return static_cast<long>(std::floor((min - out.reach - s) / g)); };
  const auto hi = [&](double max, double s) { return static_cast<long>(std::ceil((max + out.reach - s) / g)); };
  const long i0 = std::min(0L, lo(roi.min.x(), start.x)), i1 = std::max(0L, hi(roi.max.x(), start.x));
  const long j0 = std::min(0L, lo(roi.min.y(), start.y)), j1 = std::max(0L, hi(roi.max.y(), start.y));
  const auto nx = static_cast<std::size_t>(i1 - i0 + 1), ny = static_cast<std::size_t>(j1 - j0 + 1);
  out.grid_nodes = nx * ny;
  std::vector<double> ground(out.grid_nodes, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> walkable(out.grid_nodes, 0);
  const auto nodeXY = [&](std::size_t n) {
    const auto i = static_cast<long>(n % nx) + i0, j = static_cast<long>(n / nx) + j0;
    return Eigen::Vector2d(start.x + static_cast<double>(i) * g, start.y + static_cast<double>(j) * g);
  };

  const double r = options.footprint_radius;
  const auto freeFootprint = [&](const Eigen::Vector2d& c, double h) {
    // Vertical rays from the step height to the clearance at the centre and on two rings, and
    // horizontal chords across the disc at three heights: no surface of the scene in the footprint's
    // cylinder between the step the robot takes and the overhang it walks under.
    const double z0 = h + options.step_height, z1 = h + options.clearance;
    const Eigen::Vector3d up(0, 0, 1);
    if (occ.occluded({c.x(), c.y(), z0}, up, z1 - z0)) return false;
    for (int k = 0; k < 8; ++k) {
      const double a = k * kPi / 4.0;
      for (double rr : {0.5 * r, r}) {
        const Eigen::Vector3d o(c.x() + rr * std::cos(a), c.y() + rr * std::sin(a), z0);
        if (occ.occluded(o, up, z1 - z0)) return false;
      }
    }
    for (int k = 0; k < 4; ++k) {
      const double a = k * kPi / 4.0;
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      for (double z : {z0, 0.5 * (z0 + z1), z1}) {
        const Eigen::Vector3d a3(c.x() - r * d.x(), c.y() - r * d.y(), z);
        const Eigen::Vector3d b3(c.x() + r * d.x(), c.y() + r * d.y(), z);
        if (occ.blocked(a3, b3)) return false;
      }
    }
    return true;
  };
  const auto enclosed = [&](const Eigen::Vector3d& sensor) {
    // Walls all round and a roof: inside a building (a doorway the flood came through, a courtyard
    // under a roof). 16 horizontal directions and straight up must all meet a surface in range.
    if (!occ.occluded(sensor, {0, 0, 1}, options.max_range)) return false;
    for (int k = 0; k < 16; ++k) {
      const double a = k * kPi / 8.0;
      if (!occ.occluded(sensor, {std::cos(a), std::sin(a), 0.0}, options.max_range)) return false;
    }
    return true;
  };

  arena.execute([&] {
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, out.grid_nodes, 64),
        [&](const tbb::blocked_range<std::size_t>& range) {
          enableFlushDenormals();
          for (std::size_t n = range.begin(); n < range.end(); ++n) {
            const Eigen::Vector2d c = nodeXY(n);
            const double h = scene.groundHeight(c.x(), c.y());
            if (!std::isfinite(h)) continue;
            ground[n] = h;
            walkable[n] = freeFootprint(c, h) && !enclosed({c.x(), c.y(), h + options.mount_height}) ? 1 : 0;
          }
        },
        tbb::simple_partitioner());
  });
  out.walkable = static_cast<std::size_t>(std::count(walkable.begin(), walkable.end(), 1));

  // ---- Reachable from the start: an 8-connected flood over walkable nodes, each step a free walk
  // (the straight segments at knee and sensor height between the two nodes, a slope of at most 30°).
  const std::size_t start_node = static_cast<std::size_t>(-i0) + static_cast<std::size_t>(-j0) * nx;
  if (walkable[start_node] == 0)
    throw InputError("ground bound: scene '" + scene.name() +
                     "': the start pose has no free footprint (a surface lies within " + std::to_string(r) +
                     " m of it between " + std::to_string(options.step_height) + " and " +
                     std::to_string(options.clearance) + " m above the ground, or it is enclosed)");
  std::vector<char> reached(out.grid_nodes, 0);
  std::deque<std::size_t> queue{start_node};
  reached[start_node] = 1;
  const double max_slope = std::tan(30.0 * kPi / 180.0);
  const auto point = [&](std::size_t n, double above) {
    const Eigen::Vector2d c = nodeXY(n);
    return Eigen::Vector3d(c.x(), c.y(), ground[n] + above);
  };
  while (!queue.empty()) {
    const std::size_t n = queue.front();
    queue.pop_front();
    const auto i = static_cast<long>(n % nx), j = static_cast<long>(n / nx);
    for (long dj = -1; dj <= 1; ++dj)
      for (long di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const long ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= static_cast<long>(nx) || jj >= static_cast<long>(ny)) continue;
        const std::size_t m = static_cast<std::size_t>(ii) + static_cast<std::size_t>(jj) * nx;
        if (reached[m] != 0 || walkable[m] == 0) continue;
        const double run = g * std::hypot(static_cast<double>(di), static_cast<double>(dj));
        if (std::abs(ground[m] - ground[n]) > max_slope * run) continue;
        if (occ.blocked(point(n, 0.3), point(m, 0.3)) ||
            occ.blocked(point(n, options.mount_height), point(m, options.mount_height)))
          continue;
        reached[m] = 1;
        queue.push_back(m);
      }
  }
  for (std::size_t n = 0; n < out.grid_nodes; ++n)
    if (reached[n] != 0) out.sensors.push_back(point(n, options.mount_height));
  out.poses = out.sensors.size();

  // ---- The samples, as c_p has them, and one exact ray per (sample, pose) tried.
  CoverageOptions cov = options.coverage;
  cov.threads = options.threads;
  const CoverageEvaluator evaluator(scene.object(), cov);
  const PointCloud& all = evaluator.groundTruth();
  out.ground_truth = all.size();
  out.stride = options.max_samples == 0 || all.size() <= options.max_samples
                   ? 1
                   : (all.size() + options.max_samples - 1) / options.max_samples;
  PointCloud samples;
  std::vector<Facing> facings;
  for (std::size_t i = 0; i < all.size(); i += out.stride) {
    samples.push_back(all[i]);
    facings.push_back(evaluator.facing(i));
  }
  out.samples = samples.size();
  out.visible.assign(out.samples, false);
  // The sweep's elevations in the world frame, any yaw: a beam at elevation b on a base rolled by φ
  // reaches b + φ where it points sideways, so the union is [min − roll, max + roll].
  const double sin_lo = std::sin(std::max(-90.0, options.min_elevation_deg - options.roll_deg) * kPi / 180.0);
  const double sin_hi = std::sin(std::min(90.0, options.max_elevation_deg + options.roll_deg) * kPi / 180.0);
  const double tol = options.coverage.radius + options.noise_margin;
  // Fixed chunks (simple_partitioner, a fixed grain) each starting afresh: the ray count, like the
  // answer, is the same for any thread count.
  constexpr std::size_t kChunk = 512;
  const std::size_t chunks = (out.samples + kChunk - 1) / kChunk;
  std::vector<std::uint64_t> chunk_rays(chunks, 0);
  std::vector<char> seen(out.samples, 0);
  arena.execute([&] {
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          enableFlushDenormals();
          std::vector<std::uint32_t> order(out.poses);
          std::vector<double> dist2(out.poses);
          for (std::size_t c = range.begin(); c < range.end(); ++c) {
            const std::size_t s0 = c * kChunk, s1 = std::min(out.samples, s0 + kChunk);
            // Poses nearest the chunk's first sample first: they are in range and least occluded.
            const Eigen::Vector3d ref = samples[s0].cast<double>();
            for (std::size_t p = 0; p < out.poses; ++p) dist2[p] = (out.sensors[p] - ref).squaredNorm();
            std::iota(order.begin(), order.end(), 0u);
            std::sort(order.begin(), order.end(),
                      [&](std::uint32_t a, std::uint32_t b) { return dist2[a] < dist2[b] || (dist2[a] == dist2[b] && a < b); });
            std::uint64_t rays = 0;
            std::size_t last = out.poses;  // the pose that saw the previous sample, tried first
            const auto sees = [&](std::size_t p, const Eigen::Vector3d& s) {
              const Eigen::Vector3d v = s - out.sensors[p];
              const double d = v.norm();
              if (d <= tol) return true;
              if (d > options.max_range) return false;
              const double sz = v.z() / d;
              if (sz < sin_lo || sz > sin_hi) return false;
              ++rays;
              return !occ.occluded(out.sensors[p], v / d, d - tol);
            };
            for (std::size_t i = s0; i < s1; ++i) {
              const Eigen::Vector3d s = samples[i].cast<double>();
              bool ok = last < out.poses && sees(last, s);
              for (std::size_t k = 0; !ok && k < out.poses; ++k) {
                const std::size_t p = order[k];
                if (p == last) continue;
                if (sees(p, s)) {
                  ok = true;
                  last = p;
                }
              }
              seen[i] = ok ? 1 : 0;
            }
            chunk_rays[c] = rays;
          }
        },
        tbb::simple_partitioner());
  });
  for (std::size_t i = 0; i < out.samples; ++i) {
    out.visible[i] = seen[i] != 0;
    auto& f = out.by_facing[static_cast<std::size_t>(facings[i])];
    ++f.ground_truth;
    if (seen[i] != 0) {
      ++f.observed;
      ++out.seen;
    }
  }
  out.rays = std::accumulate(chunk_rays.begin(), chunk_rays.end(), std::uint64_t{0});
  out.bound = out.samples == 0 ? 0.0 : static_cast<double>(out.seen) / static_cast<double>(out.samples);
  if (out.stride > 1)
    out.standard_error = std::sqrt(out.bound * (1.0 - out.bound) / static_cast<double>(out.samples));
  return out;
}

}  // namespace vantage
