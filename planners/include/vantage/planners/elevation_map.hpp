// Robot-centred 2.5-D elevation map (paper Sec. III-B, SPEC §1 step 4): a height per grid cell, built
// from every return of the sweeps so far, unknown where no point fell, re-centred as the robot moves.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage::planners {

/// Options of the elevation map.
struct ElevationMapOptions {
  /// Side of the square window centred on the robot, m. Paper Sec. IV: "a 12 × 12 m² elevation map centred
  /// around the robot" (SPEC §1 step 4 default).
  double length = 12.0;
  /// Cell side, m. 0.05 m: the OctoMap resolution of SPEC §1 step 3, so a 5 cm stanchion or a kerb edge
  /// falls in one cell rather than being averaged over two, and it is half the 0.12 m critical step, so a
  /// step shows as a jump between neighbouring cells. A 12 m window is then 240 × 240 cells, small enough
  /// to rebuild and filter every planning step (bench_planning).
  double cell = 0.05;
  /// Overhang clearance above a column's floor, m: points higher than floor + clearance are ignored, so
  /// the robot may walk under a fuselage or an overhang whose underside is higher than this. The robot
  /// stands about 0.70 m tall at its sensor (SPEC §1 step 1); 0.90 m leaves 0.20 m margin. Anything
  /// lower (a skirt, a table) is part of the column and shows as a step.
  double clearance = 0.90;
  /// Height of the vertical bins a column keeps, m (resolution of the floor and ceiling tests; heights
  /// themselves are kept exactly). Equal to the cell side.
  double bin_height = 0.05;
  /// A bin needs this many points to define the floor of its column (a single stray return below the
  /// ground must not become the floor); a column whose bins all hold fewer uses its lowest bin.
  int min_floor_points = 2;
  /// Holes in the window no wider than this in x and in y (connected unknown cells, not touching the
  /// window's border) are filled from their rim, m; 0 disables. traversability_estimation's
  /// `max_gap_width` (config/robot.yaml: 0.3 m), the gap a legged robot steps over. A roll sweep leaves
  /// such pinholes between returns a few metres out, and one unknown cell makes a footprint invalid;
  /// a stairwell or the void past a deck edge is far larger and stays unknown.
  double max_gap = 0.30;
  /// Returns farther than this from the sweep's sensor (horizontally) are not stored, m. Beyond ~10 m
  /// the VLP-16's rings on the ground are metres apart (2° beams from 0.70 m), so far returns give no
  /// usable 5 cm cells but would fill the store; 20 m is the 12 m window's half diagonal (8.5 m) plus
  /// the longest edge of a tree (3.4 m) and a margin, and takes in a facade across the road.
  double max_distance = 20.0;
  /// Threads for insert() (0 = all hardware threads). The store is identical for any count.
  int threads = 1;
};

/// A 2.5-D grid of heights around the robot, built from points in the map frame.
///
/// **Store.** Every inserted point is kept, compressed, in a world-fixed store of columns on the cell
/// lattice (column (i, j) covers [i·cell, (i+1)·cell) × [j·cell, (j+1)·cell)); each column keeps vertical
/// bins of `bin_height` with the count, lowest and highest z of their points (returns in bins above the
/// column's current ceiling are dropped: the floor only moves down, so they can never count). Returns
/// farther than `max_distance` from the sweep's sensor are not stored. The store is world-fixed
/// rather than a rolling window so that nothing is lost or resampled when the robot walks away and
/// comes back, and a re-centre is only a re-read of the store (no re-projection of old sweeps).
///
/// **Height rule.** Floor = the lowest bin with at least `min_floor_points` points (else the lowest bin).
/// Height = the highest point of the bins that start at or below floor + `clearance`. So the top of a kerb
/// or a deck edge is its height (the max rule sees the top, not an average); a wall's foot column is as
/// high as the wall up to the clearance; an overhang higher than the clearance above seen ground (a
/// fuselage, a roof edge) is ignored and the ground under it is kept. Overhangs whose ground was never
/// seen give the overhang's height (conservative: a high step). A column with no point is unknown.
///
/// **Window.** recenter() snaps a `length` × `length` window to the cell lattice around the robot and
/// rebuilds the window's height grid from the store; the window is what traversability reads. Then
/// every 4-connected hole of unknown cells that fits in `max_gap` × `max_gap` and does not touch the
/// border gets, per cell, the inverse-square-distance weighted mean of the hole's rim (the known cells
/// 8-adjacent to it); windowFilled() tells those cells apart. height() reads the store only.
///
/// \note Threading guarantees: const member functions may be called concurrently; insert(),
/// addGroundDisc() and recenter() need exclusive access. insert() runs inside its own tbb::task_arena
/// of `threads` threads and gives the same store for any thread count.
class ElevationMap {
 public:
  /// Throws vantage::InputError for non-positive or non-finite sizes.
  explicit ElevationMap(ElevationMapOptions options = {});
  ~ElevationMap();
  ElevationMap(ElevationMap&&) noexcept;
  ElevationMap& operator=(ElevationMap&&) noexcept;

  [[nodiscard]] const ElevationMapOptions& options() const noexcept { return options_; }

  /// Adds the returns of one sweep (map frame) taken from `sensor` to the store, except those farther
  /// than `max_distance` from it horizontally. Non-finite points are skipped. Does not rebuild the
  /// window: call recenter(). Throws vantage::InputError for a non-finite sensor position.
  void insert(const PointCloud& points, const Eigen::Vector3d& sensor);
  /// Same with the sweep's origin and returns.
  void insert(const Sweep& sweep) { insert(sweep.points, sweep.origin); }
  /// Adds points with no distance limit (synthetic terrains, fixtures).
  void insert(const PointCloud& points);
  /// Adds the ground the robot stands on: one point at height z at every cell centre within `radius` of
  /// (x, y). The LiDAR cannot see the ground right under the robot (SPEC §1 step 1: at 0.70 m and −55°
  /// at most, nothing closer than ~0.5 m; along the roll axis nothing closer than 2.6 m), yet the robot
  /// knows it stands there. Use at least footprint + filter windows (~0.8 m with the defaults) at each
  /// scan pose, or the standing pose is valid but cut off from the seen ground (bench_planning).
  void addGroundDisc(double x, double y, double z, double radius);
  /// Moves the window so that it is centred on the cell containing (x, y) and rebuilds it from the store.
  /// Throws vantage::InputError for non-finite input.
  void recenter(double x, double y);

  /// Height at (x, y) by the height rule of its column, from the store (valid inside and outside the
  /// window); std::nullopt when no point fell in the column.
  [[nodiscard]] std::optional<double> height(double x, double y) const;

  /// Floor at (x, y): the highest point of the column's floor bin (the lowest bin with
  /// `min_floor_points` points, else its lowest bin), from the store; std::nullopt when no point fell
  /// in the column. The ground under an overhang or a wall's foot, not the top of what stands on it:
  /// what a candidate's rays may not pass below (SPEC §2b).
  [[nodiscard]] std::optional<double> floorHeight(double x, double y) const;

  /// Number of points inserted so far (including ground discs).
  [[nodiscard]] std::uint64_t pointCount() const noexcept { return point_count_; }

  // ---- the window (valid after recenter()) ----
  /// Cells per side of the window.
  [[nodiscard]] int size() const noexcept { return size_; }
  /// Cell side, m.
  [[nodiscard]] double cell() const noexcept { return options_.cell; }
  /// Lattice index of the window's first column / row (cell (0, 0) of the window).
  [[nodiscard]] std::int64_t originIndexX() const noexcept { return origin_ix_; }
  [[nodiscard]] std::int64_t originIndexY() const noexcept { return origin_iy_; }
  /// Centre of window cell (i, j) in the map frame.
  [[nodiscard]] Eigen::Vector2d cellCentre(int i, int j) const noexcept;
  /// Window cell containing (x, y); false when outside the window.
  [[nodiscard]] bool cellOf(double x, double y, int& i, int& j) const noexcept;
  /// Height of window cell (i, j); NaN when unknown. Row-major, i fastest: heights()[j * size() + i].
  [[nodiscard]] float windowHeight(int i, int j) const noexcept {
    return window_[static_cast<std::size_t>(j) * size_ + i];
  }
  [[nodiscard]] const std::vector<float>& windowHeights() const noexcept { return window_; }
  /// Whether window cell (i, j) was an unknown cell filled as part of a small hole.
  [[nodiscard]] bool windowFilled(int i, int j) const noexcept {
    return filled_[static_cast<std::size_t>(j) * size_ + i] != 0;
  }
  /// Number of window cells with a height.
  [[nodiscard]] std::size_t knownCells() const noexcept;

 private:
  struct Store;
  [[nodiscard]] std::int64_t latticeIndex(double v) const noexcept;
  void insertPoint(double x, double y, double z);
  void fillSmallHoles();

  ElevationMapOptions options_;
  std::unique_ptr<Store> store_;
  std::uint64_t point_count_ = 0;
  int size_ = 0;
  std::int64_t origin_ix_ = 0;
  std::int64_t origin_iy_ = 0;
  std::vector<float> window_;
  std::vector<std::uint8_t> filled_;
};

}  // namespace vantage::planners
