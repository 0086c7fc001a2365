// Simulated LiDAR scan action (SPEC §1 step 1): a Velodyne VLP-16 on a quadruped that rolls its base
// from +40° to −40° while standing, ray cast with Embree against a Scene's triangles.
#pragma once

#include <cstdint>
#include <memory>

#include "vantage/engine/scene.hpp"
#include "vantage/kernels/geometry.hpp"

namespace vantage {

/// The scan action's sensor model. Defaults: SPEC §1 step 1 (paper Sec. III-A, IV-A) and the
/// Velodyne VLP-16 datasheet.
struct LidarOptions {
  int beams = 16;                     ///< VLP-16: 16 lasers
  double min_elevation_deg = -15.0;   ///< VLP-16: −15° … +15° …
  double max_elevation_deg = 15.0;    ///< … every 2°
  int firings_per_revolution = 1800;  ///< 0.2° azimuth resolution at 10 Hz (VLP-16 datasheet; SPEC default)
  double rotation_hz = 10.0;          ///< VLP-16 default spin rate (SPEC default); sets the roll's duration
  int revolutions = 40;               ///< revolutions collected over the roll (SPEC default: 1.15 M rays)
  double roll_start_deg = 40.0;       ///< paper Sec. III-A: base rolls from +40° …
  double roll_end_deg = -40.0;        ///< … to −40°
  double mount_height = 0.70;         ///< sensor origin above the ground at the standing pose (SPEC §1)
  double max_range = 100.0;           ///< VLP-16 range; farther or no surface = void ray (SPEC §1)
  double range_noise_sigma = 0.03;    ///< Gaussian range noise, m (VLP-16 accuracy ±3 cm; SPEC §1)

  /// Throws vantage::InputError for non-positive counts, a non-finite or negative value, or
  /// min_elevation_deg > max_elevation_deg.
  void validate() const;
  [[nodiscard]] std::int64_t raysPerSweep() const noexcept {
    return static_cast<std::int64_t>(beams) * firings_per_revolution * revolutions;
  }
};

/// Ray r of a sweep (r = (revolution · firings + firing) · beams + beam) in the sensor's standing
/// frame (x forward along the robot's yaw, z up), before the noise: the laser's direction in the
/// VLP-16 frame — azimuth firing · 360°/firings, elevation min + beam · (max − min)/(beams − 1) — rotated
/// by the base roll φ about the robot's forward (x) axis through the sensor origin. φ varies
/// linearly with the firing time over the whole roll: φ = start + (end − start) · f / (F − 1), with f
/// the firing's index in the sweep (revolution · firings + firing) and F = revolutions · firings, so
/// the first firing is at exactly +40° and the last at −40° (4 s at 10 Hz: 20°/s).
/// Returned in the map frame for the given yaw.
[[nodiscard]] Eigen::Vector3d lidarRayDirection(const LidarOptions& options, std::int64_t ray, double yaw);

/// The standard normal draw for ray `ray` of scan `scan` of a mission seeded with `seed`: a
/// counter-based generator (SplitMix64 finaliser over the three counters, then Box–Muller), so
/// every ray's noise is fixed by its index alone, whatever the thread count or order.
[[nodiscard]] double lidarNoise(std::uint64_t seed, std::uint64_t scan, std::uint64_t ray) noexcept;

/// Casts sweeps against one Scene with Embree (one BVH over the object and environment triangles,
/// built once).
///
/// Output order: returns and void directions in ray order; a return is origin + d·(t + σ·n) with t
/// the true hit distance (float, Embree) and n = lidarNoise(seed, scan, ray), computed in double and
/// stored as float. A ray whose surface is farther than max_range, or which hits nothing, is void.
/// The result is bitwise identical for any thread count and from run to run (per-ray work depends on
/// the ray index only; blocks are written to fixed slots).
/// \note Threading guarantees: simulate() is const and may be called concurrently; the Scene must
/// outlive the simulator.
class LidarSimulator {
 public:
  /// threads <= 0: all hardware threads (as ThreadArena). Throws for invalid options.
  explicit LidarSimulator(const Scene& scene, LidarOptions options = {}, int threads = 0);
  ~LidarSimulator();
  LidarSimulator(const LidarSimulator&) = delete;
  LidarSimulator& operator=(const LidarSimulator&) = delete;

  [[nodiscard]] const LidarOptions& options() const noexcept { return options_; }

  /// Sensor origin for a standing pose: (x, y, scene.groundHeight(x, y) + mount_height). Throws
  /// vantage::InputError for a non-finite pose or one with no ground under it.
  [[nodiscard]] Eigen::Vector3d sensorOrigin(const Pose2& pose) const;

  /// One scan action at `pose`; `scan` numbers the scans of a mission (noise stream).
  [[nodiscard]] Sweep simulate(const Pose2& pose, std::uint64_t seed, std::uint64_t scan = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const Scene& scene_;
  LidarOptions options_;
};

/// One-shot convenience: builds a LidarSimulator and runs one scan.
[[nodiscard]] Sweep simulateSweep(const Scene& scene, const Pose2& pose, const LidarOptions& options,
                                  std::uint64_t seed, int threads = 0, std::uint64_t scan = 0);

}  // namespace vantage
