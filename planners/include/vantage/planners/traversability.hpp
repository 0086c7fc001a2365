// Traversability of the elevation map's window (paper Sec. III-D, SPEC §1 step 5) after Fankhauser et
// al.'s traversability_estimation (slope, step and roughness filters), reimplemented without ROS, and
// the footprint test that decides whether a robot pose is valid.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vantage/planners/elevation_map.hpp"

namespace vantage::planners {

/// Options of the traversability estimate. Critical values are traversability_estimation's robot
/// configuration (config/robot_filter_parameter.yaml: slope 1.0 rad, step 0.12 m with 4 critical cells,
/// roughness 0.05 m, combined by an equally weighted normalised sum, i.e. the mean). Windows are scaled
/// to our 0.05 m cells by keeping them a few cells wide.
struct TraversabilityOptions {
  double slope_critical = 1.0;  ///< rad; t_slope = 1 − slope / crit, 0 beyond (slopeFilter critical_value)
  double step_critical = 0.12;  ///< m; stepFilter critical_value
  int step_critical_cells = 4;  ///< stepFilter critical_cell_number
  double roughness_critical = 0.05;  ///< m; roughnessFilter critical_value
  /// Radius of the disc over which the plane is fitted (PCA normal → slope; residual std → roughness), m.
  /// 0.15 m = 3 cells (29 cells): under ±3 cm range noise the slope error is then ~1° (measured on the
  /// synthetic 20° ramp: 20.3 ± 1.3°, worst of 40 000 cells 25.9°), well inside slope_limit; 2 cells
  /// (13 cells) gave 20.7 ± 3.0° with cells past 30°.
  double surface_radius = 0.15;
  /// Radii of the step filter's two windows, m: 1.5 cells = the 3 × 3 block around a cell.
  double step_first_radius = 0.075;
  double step_second_radius = 0.075;
  /// Hard limit on the slope, rad (30°). The mean alone cannot separate the ramps the robot must take
  /// from those it must not: with slope crit 1.0 rad a clean 35° plane still scores (0.39 + 1 + 1) / 3 =
  /// 0.80, higher than a noisy 20° ramp. So a cell steeper than this is unsafe whatever the mean; 30°
  /// lies midway between the 20° ramp that must pass and the 35° ramp that must not.
  double slope_limit = 0.5235987755982988;
  /// A cell is safe when its mean traversability is at least this and no term is 0 (a term at its
  /// critical value is critical by definition) and the slope is within slope_limit. 0.5: the neutral
  /// traversability (traversability_estimation's default for unknown footprint cells).
  double safe_threshold = 0.5;
  /// Radius of the robot's circular footprint, m (SPEC §1 step 5 default).
  double footprint_radius = 0.45;
  /// Threads for the per-cell filters (0 = all hardware threads). Results do not depend on it.
  int threads = 1;
};

/// Per-cell traversability of an elevation map's window, and the footprint validity of poses.
///
/// For every window cell with a height: the surface normal n from PCA over the known cells of a disc of
/// `surface_radius` (needs at least 3), slope = acos(n_z), roughness = residual standard deviation of the
/// heights about that plane (√(Σ d² / (k − 1)), as traversability_estimation), step = the stepFilter's
/// two-window rule (max − min height over the first window; then over the second window the largest such
/// step s_max and the count k of cells above critical: step = min(s_max, k / critical_cells · s_max)).
/// Each term gives t = 1 − x / crit (0 beyond crit); traversability = their mean. Unknown cells (no height,
/// or too few neighbours for the plane fit) are not traversable. A pose (x, y, ·) is valid when every
/// window cell whose centre lies within `footprint_radius` of (x, y) is safe (and the disc lies in the
/// window), and so is the cell under (x, y) itself; yaw does not matter for a circular footprint.
///
/// \note Threading guarantees: immutable after construction; every const member function may be called
/// concurrently. Construction runs its filters inside its own tbb::task_arena of `threads` threads, with
/// per-cell results that do not depend on the partition.
class TraversabilityMap {
 public:
  /// Computes the filters over `map`'s current window. `obstructed` (optional, one entry per window cell,
  /// row-major like ElevationMap::windowHeights()) marks cells where something stands within the robot's
  /// body height above the floor that the 2.5-D heights cannot show (the unseen underside of a car body,
  /// a low overhang seen only from one side); those cells are unsafe. Throws vantage::InputError for bad
  /// options or a mask of the wrong size.
  explicit TraversabilityMap(const ElevationMap& map, TraversabilityOptions options = {},
                             const std::vector<std::uint8_t>* obstructed = nullptr);

  [[nodiscard]] const TraversabilityOptions& options() const noexcept { return options_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] double cell() const noexcept { return cell_; }
  /// Window bounds in the map frame: [min, max] in x and y.
  [[nodiscard]] Eigen::Vector2d windowMin() const noexcept;
  [[nodiscard]] Eigen::Vector2d windowMax() const noexcept;

  /// Window cell containing (x, y); false when outside.
  [[nodiscard]] bool cellOf(double x, double y, int& i, int& j) const noexcept;
  /// Mean traversability of cell (i, j) in [0, 1]; NaN when unknown.
  [[nodiscard]] float traversability(int i, int j) const noexcept { return trav_[index(i, j)]; }
  [[nodiscard]] float slope(int i, int j) const noexcept {
    return slope_[index(i, j)];
  }                                                                                     ///< rad, NaN unknown
  [[nodiscard]] float step(int i, int j) const noexcept { return step_[index(i, j)]; }  ///< m, NaN unknown
  [[nodiscard]] float roughness(int i, int j) const noexcept {
    return rough_[index(i, j)];
  }  ///< m, NaN unknown
  [[nodiscard]] bool safe(int i, int j) const noexcept { return safe_[index(i, j)] != 0; }
  /// Whether the cell containing (x, y) is safe (false outside the window).
  [[nodiscard]] bool safeAt(double x, double y) const noexcept;
  [[nodiscard]] std::size_t safeCells() const noexcept;

  /// Distance from the centre of cell (i, j) to the nearest unsafe or out-of-window cell centre, m.
  [[nodiscard]] float clearance(int i, int j) const noexcept { return clearance_[index(i, j)]; }

  /// Footprint test (see class doc): O(1) from the clearance of the cell under (x, y) unless the
  /// footprint's rim passes within half a cell of an unsafe cell, then O(footprint rows) by per-row
  /// prefix sums of unsafe cells. Same answer as isPoseValidBruteForce().
  [[nodiscard]] bool isPoseValid(double x, double y) const noexcept;
  /// The same test cell by cell: the reference isPoseValid() is checked against.
  [[nodiscard]] bool isPoseValidBruteForce(double x, double y) const noexcept;

 private:
  [[nodiscard]] std::size_t index(int i, int j) const noexcept {
    return static_cast<std::size_t>(j) * size_ + i;
  }
  [[nodiscard]] bool insideFootprint(int i, int j, double x, double y) const noexcept;

  TraversabilityOptions options_;
  int size_ = 0;
  double cell_ = 0.0;
  std::int64_t origin_ix_ = 0, origin_iy_ = 0;
  std::vector<float> slope_, step_, rough_, trav_;
  std::vector<std::uint8_t> safe_;
  std::vector<float> clearance_;             ///< m, see clearance()
  std::vector<std::int32_t> unsafe_prefix_;  ///< per row, size_ + 1 entries: unsafe cells before column i
};

}  // namespace vantage::planners
