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
};

/// Unit ray directions in structure-of-arrays form.
/// \note Threading guarantees: immutable after construction; safe to share between threads.
class RayPattern {
 public:
  /// Builds the pattern; throws vantage::InputError for a non-positive or non-finite step, an
  /// empty elevation range or a non-positive range.
  explicit RayPattern(const RayPatternOptions& options = {});

  [[nodiscard]] std::size_t size() const noexcept { return dx_.size(); }
  [[nodiscard]] std::size_t elevationCount() const noexcept { return n_elevation_; }
  [[nodiscard]] std::size_t azimuthCount() const noexcept { return n_azimuth_; }
  [[nodiscard]] const RayPatternOptions& options() const noexcept { return options_; }

  /// Sensor-frame unit direction components; ray index = elevation_index * azimuthCount() + azimuth_index.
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
