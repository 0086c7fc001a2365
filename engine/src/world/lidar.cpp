// VLP-16 roll-scan simulation over Embree (rtcIntersect1 per ray, blocks of firings in parallel).
#include "vantage/engine/lidar.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <cmath>
#include <string>
#include <vector>

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
/// Firings per parallel block: 64 firings = 1 024 rays, ~1 100 blocks a sweep — enough to balance
/// two to a few dozen threads, few enough that per-block vectors cost nothing.
constexpr std::int64_t kFiringsPerBlock = 64;

std::uint64_t mix64(std::uint64_t z) noexcept {  // SplitMix64 finaliser (Steele et al., 2014)
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double elevationRad(const LidarOptions& o, int beam) {
  const double step = o.beams > 1 ? (o.max_elevation_deg - o.min_elevation_deg) / (o.beams - 1) : 0.0;
  return (o.min_elevation_deg + beam * step) * kDeg;
}
double azimuthRad(const LidarOptions& o, std::int64_t firing_in_rev) {
  return 2.0 * kPi * static_cast<double>(firing_in_rev) / o.firings_per_revolution;
}
double rollRad(const LidarOptions& o, std::int64_t firing) {
  const std::int64_t total = static_cast<std::int64_t>(o.firings_per_revolution) * o.revolutions;
  const double u = total > 1 ? static_cast<double>(firing) / static_cast<double>(total - 1) : 0.0;
  return (o.roll_start_deg + (o.roll_end_deg - o.roll_start_deg) * u) * kDeg;
}

struct Trig {
  double c, s;
};
Trig trig(double a) {
  return {std::cos(a), std::sin(a)};
}

/// The one formula for a ray's direction, shared by lidarRayDirection() and the kernel.
inline Eigen::Vector3d direction(Trig elev, Trig azim, Trig roll, Trig yaw) {
  const double x = elev.c * azim.c, y = elev.c * azim.s, z = elev.s;
  const double yr = y * roll.c - z * roll.s, zr = y * roll.s + z * roll.c;  // roll about forward x
  return {yaw.c * x - yaw.s * yr, yaw.s * x + yaw.c * yr, zr};
}

void checkPose(const Pose2& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw InputError("scan pose must be finite");
}

}  // namespace

void LidarOptions::validate() const {
  auto bad = [](const std::string& what) { throw InputError("invalid LiDAR options: " + what); };
  if (beams <= 0 || firings_per_revolution <= 0 || revolutions <= 0)
    bad("beams, firings and revolutions must be positive");
  for (double v : {min_elevation_deg, max_elevation_deg, rotation_hz, roll_start_deg, roll_end_deg,
                   mount_height, max_range, range_noise_sigma})
    if (!std::isfinite(v)) bad("values must be finite");
  if (min_elevation_deg > max_elevation_deg) bad("min_elevation_deg > max_elevation_deg");
  if (rotation_hz <= 0.0 || max_range <= 0.0) bad("rotation_hz and max_range must be positive");
  if (range_noise_sigma < 0.0 || mount_height < 0.0) bad("range_noise_sigma and mount_height must be >= 0");
}

Eigen::Vector3d lidarRayDirection(const LidarOptions& o, std::int64_t ray, double yaw) {
  const int beam = static_cast<int>(ray % o.beams);
  const std::int64_t firing = ray / o.beams;
  return direction(trig(elevationRad(o, beam)), trig(azimuthRad(o, firing % o.firings_per_revolution)),
                   trig(rollRad(o, firing)), trig(yaw));
}

double lidarNoise(std::uint64_t seed, std::uint64_t scan, std::uint64_t ray) noexcept {
  const std::uint64_t base = mix64(mix64(seed ^ 0x9e3779b97f4a7c15ull) ^ scan);
  const std::uint64_t a = mix64(base ^ (ray << 1)), b = mix64(base ^ ((ray << 1) | 1ull));
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

struct LidarSimulator::Impl {
  explicit Impl(int threads) : arena(threads) {}
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  ThreadArena arena;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

LidarSimulator::LidarSimulator(const Scene& scene, LidarOptions options, int threads)
    : impl_(std::make_unique<Impl>(threads)), scene_(scene), options_(options) {
  options_.validate();
  // No "threads=N" config: that would set a process-wide TBB limit; the arena bounds the build.
  impl_->device = rtcNewDevice(nullptr);
  if (impl_->device == nullptr) throw std::runtime_error("Embree device creation failed");
  impl_->scene = rtcNewScene(impl_->device);
  // Robust mode: no missed hits on shared edges of the coarse procedural meshes.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (const TriangleMesh* mesh : {&scene.object(), &scene.environment()}) {
    if (mesh->empty()) continue;
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh->vertices.size()));
    for (std::size_t i = 0; i < mesh->vertices.size(); ++i)
      for (int c = 0; c < 3; ++c) v[3 * i + static_cast<std::size_t>(c)] = mesh->vertices[i][c];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh->triangles.size()));
    for (std::size_t i = 0; i < mesh->triangles.size(); ++i)
      for (int c = 0; c < 3; ++c)
        idx[3 * i + static_cast<std::size_t>(c)] = static_cast<unsigned>(mesh->triangles[i][c]);
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
  }
  impl_->arena.execute([this] {
    enableFlushDenormals();
    rtcCommitScene(impl_->scene);
  });
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree scene build failed");
}

LidarSimulator::~LidarSimulator() = default;

Eigen::Vector3d LidarSimulator::sensorOrigin(const Pose2& pose) const {
  checkPose(pose);
  const double g = scene_.groundHeight(pose.x, pose.y);
  if (!std::isfinite(g))
    throw InputError("scene '" + scene_.name() + "' has no ground under (" + std::to_string(pose.x) + ", " +
                     std::to_string(pose.y) + ")");
  return {pose.x, pose.y, g + options_.mount_height};
}

Sweep LidarSimulator::simulate(const Pose2& pose, std::uint64_t seed, std::uint64_t scan) const {
  const LidarOptions& o = options_;
  Sweep sweep;
  sweep.origin = sensorOrigin(pose);
  const Eigen::Vector3d origin = sweep.origin;
  const std::int64_t firings = static_cast<std::int64_t>(o.firings_per_revolution) * o.revolutions;
  const std::int64_t blocks = (firings + kFiringsPerBlock - 1) / kFiringsPerBlock;

  // Tables: the same trig values lidarRayDirection() computes, evaluated once.
  std::vector<Trig> elev(static_cast<std::size_t>(o.beams)),
      azim(static_cast<std::size_t>(o.firings_per_revolution));
  for (int b = 0; b < o.beams; ++b) elev[static_cast<std::size_t>(b)] = trig(elevationRad(o, b));
  for (int f = 0; f < o.firings_per_revolution; ++f)
    azim[static_cast<std::size_t>(f)] = trig(azimuthRad(o, f));
  const Trig yaw = trig(pose.yaw);

  struct Block {
    PointCloud points;
    std::vector<Eigen::Vector3f> voids;
  };
  std::vector<Block> out(static_cast<std::size_t>(blocks));
  RTCScene rtc = impl_->scene;
  const float max_range = static_cast<float>(o.max_range);
  const double sigma = o.range_noise_sigma;

  impl_->arena.execute([&] {
    par::parallel_for(
        tbb::blocked_range<std::int64_t>(0, blocks, 1),
        [&](const tbb::blocked_range<std::int64_t>& range) {
          enableFlushDenormals();
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // the 16 beams of a firing are coherent
          for (std::int64_t blk = range.begin(); blk != range.end(); ++blk) {
            Block& res = out[static_cast<std::size_t>(blk)];
            const std::int64_t f0 = blk * kFiringsPerBlock, f1 = std::min(firings, f0 + kFiringsPerBlock);
            res.points.reserve(static_cast<std::size_t>((f1 - f0) * o.beams));
            for (std::int64_t f = f0; f < f1; ++f) {
              const Trig roll = trig(rollRad(o, f));
              const Trig az = azim[static_cast<std::size_t>(f % o.firings_per_revolution)];
              for (int b = 0; b < o.beams; ++b) {
                const Eigen::Vector3d d = direction(elev[static_cast<std::size_t>(b)], az, roll, yaw);
                RTCRayHit rh;
                rh.ray.org_x = static_cast<float>(origin.x());
                rh.ray.org_y = static_cast<float>(origin.y());
                rh.ray.org_z = static_cast<float>(origin.z());
                rh.ray.dir_x = static_cast<float>(d.x());
                rh.ray.dir_y = static_cast<float>(d.y());
                rh.ray.dir_z = static_cast<float>(d.z());
                rh.ray.tnear = 0.0f;
                rh.ray.tfar = max_range;
                rh.ray.time = 0.0f;
                rh.ray.mask = 0xffffffffu;
                rh.ray.id = 0;
                rh.ray.flags = 0;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(rtc, &ctx, &rh);
                if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                  res.voids.push_back(d.cast<float>());
                  continue;
                }
                const std::uint64_t ray = static_cast<std::uint64_t>(f * o.beams + b);
                const double r =
                    std::max(0.0, static_cast<double>(rh.ray.tfar) + sigma * lidarNoise(seed, scan, ray));
                res.points.push_back((origin + r * d).cast<float>());
              }
            }
          }
        },
        tbb::simple_partitioner());
  });

  std::size_t n_points = 0, n_voids = 0;
  for (const auto& b : out) {
    n_points += b.points.size();
    n_voids += b.voids.size();
  }
  sweep.points.reserve(n_points);
  sweep.void_directions.reserve(n_voids);
  for (auto& b : out) {  // fixed block order: the output does not depend on scheduling
    sweep.points.insert(sweep.points.end(), b.points.begin(), b.points.end());
    sweep.void_directions.insert(sweep.void_directions.end(), b.voids.begin(), b.voids.end());
  }
  return sweep;
}

Sweep simulateSweep(const Scene& scene, const Pose2& pose, const LidarOptions& options, std::uint64_t seed,
                    int threads, std::uint64_t scan) {
  const LidarSimulator sim(scene, options, threads);
  return sim.simulate(pose, seed, scan);
}

}  // namespace vantage
