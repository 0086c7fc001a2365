// The candidate ray set R_c of SPEC §2: the scan action's field of view (elevation -55°…+55°,
// azimuth 0…360° relative to the candidate's yaw) on a regular grid of step Δ at cell centres, so
// that no ray of the pattern is parallel to a voxel face. Generated once and shared by every
// candidate as structure-of-arrays unit directions in the sensor frame (yaw = 0).
#pragma once

#include <cstddef>
#include <vector>

namespace vantage::kernels {

/// Parameters of the ray pattern. Defaults are SPEC §2's (`ig.*` keys).
struct RayPatternOptions {
  double angular_step_deg = 1.0;     ///< Δ, `ig.angular_step_deg` (SPEC §2 default 1.0°)
  double min_elevation_deg = -55.0;  ///< scan action's effective vertical FOV (paper Sec. III-A, ±55°)
  double max_elevation_deg = 55.0;
  double max_range = 20.0;  ///< r_max in metres, `ig.max_range` (SPEC §2 default 20 m)
  /// `ig.fov: roll_scan` (SPEC §2b): keep only the grid's directions that the rolling sweep samples.
  /// Its beams lie within [beam_min_deg, beam_max_deg] of the sensor's horizontal plane and the base
  /// rolls them about the heading (x) axis through [roll_min_deg, roll_max_deg]: the sides are seen
  /// from −55° to +55°, but ahead and behind only within about ±20°. false: the whole band (SPEC §2).
  bool roll_scan = false;
  double beam_min_deg = -15.0;  ///< VLP-16's lowest beam
  double beam_max_deg = 15.0;
  double roll_min_deg = -40.0;  ///< the paper's roll, +40° to −40°
  double roll_max_deg = 40.0;
};

/// Whether the unit sensor-frame direction (x, y, z) is sampled by a sweep whose beams span
/// [beam_min, beam_max] about the horizontal plane while the sensor rolls about x through
/// [roll_min, roll_max] (all in degrees): whether some roll ρ brings it into the beams' band, i.e.
/// sin(beam_min) <= −y·sin ρ + z·cos ρ <= sin(beam_max). The continuous sweep: the gaps between
/// beams and between firings are not modelled.
[[nodiscard]] bool rollScanCovers(double x, double y, double z, double beam_min_deg, double beam_max_deg,
                                  double roll_min_deg, double roll_max_deg) noexcept;

/// Unit ray directions in structure-of-arrays form.
/// \note Threading guarantees: immutable after construction; safe to share between threads.
class RayPattern {
 public:
  /// Builds the pattern; throws vantage::InputError for a non-positive or non-finite step, an
  /// empty elevation range, a non-positive range, or (roll_scan) an empty or non-finite beam or roll
  /// range or one that leaves no ray. Rays outside a roll-scan field of view are left out; the rest
  /// keep the grid's order.
  explicit RayPattern(const RayPatternOptions& options = {});

  [[nodiscard]] std::size_t size() const noexcept { return dx_.size(); }
  [[nodiscard]] std::size_t elevationCount() const noexcept { return n_elevation_; }
  [[nodiscard]] std::size_t azimuthCount() const noexcept { return n_azimuth_; }
  [[nodiscard]] const RayPatternOptions& options() const noexcept { return options_; }

  /// Sensor-frame unit direction components; without roll_scan, ray index = elevation_index *
  /// azimuthCount() + azimuth_index (the grid's counts stay those of the whole band either way).
  [[nodiscard]] const double* dx() const noexcept { return dx_.data(); }
  [[nodiscard]] const double* dy() const noexcept { return dy_.data(); }
  [[nodiscard]] const double* dz() const noexcept { return dz_.data(); }

 private:
  RayPatternOptions options_;
  std::size_t n_elevation_ = 0;
  std::size_t n_azimuth_ = 0;
  std::vector<double> dx_, dy_, dz_;
};

}  // namespace vantage::kernels
