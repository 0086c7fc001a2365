// Where the robot can walk, remembered beyond the elevation window (`goals.distance: geodesic`).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "vantage/planners/traversability.hpp"

namespace vantage {

/// A coarse 2-D grid over a fixed region that keeps, cell by cell, what the traversability windows of
/// the mission have shown: never seen, walkable or blocked. The elevation map is robot-centred and
/// forgets what falls out of its 12 m window, and the occupancy map holds only the ROI, so without it
/// the robot cannot know, beyond its window, the wall it walked along a few scans ago. Distances are
/// walks over the grid (8-connected, no corner cut between two blocked cells) through cells that are
/// walkable or never seen: unknown ground is assumed walkable until a window shows otherwise, so a goal
/// the robot has not yet found a way to stays reachable until the walls round it have been seen.
class WalkMap {
 public:
  enum class State : std::uint8_t { kUnknown = 0, kFree = 1, kBlocked = 2 };
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();
  /// Cells (Chebyshev) round a walk's start and end that may be blocked: the robot stands there.
  static constexpr int kStance = 2;

  WalkMap() = default;
  /// The grid over [min, max] (xy, m) with square cells of side `cell` (m). Throws vantage::InputError
  /// for a non-finite or inverted region, a cell that is not positive, or more than 2^26 cells.
  WalkMap(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double cell);

  /// Overwrites every grid cell that holds the centre of a known window cell with what the window now
  /// shows: blocked when at least `blocked_share` of its known window cells are unsafe, else walkable.
  /// Cells the window does not reach, or reaches only where it has not seen the ground, keep their state.
  void update(const planners::TraversabilityMap& window, double blocked_share = 0.25);

  /// Walk distances from p to every cell (row-major, nx() × ny()); kUnreachable where no walk leads.
  /// A p outside the grid starts from the nearest grid cell, plus the straight line to it. Blocked cells
  /// within kStance cells of p's are walked through all the same: the robot, or a goal, stands where it
  /// stands, and a coarse cell that also holds the foot of a wall must not wall it in.
  [[nodiscard]] std::vector<double> distancesFrom(const Eigen::Vector2d& p) const;
  /// The walk distance to q in a field from distancesFrom(): q's cell or, where the field does not reach
  /// it, the nearest cell within kStance cells plus the straight step, plus the line from outside the grid.
  [[nodiscard]] double distanceIn(const std::vector<double>& field, const Eigen::Vector2d& q) const;

  [[nodiscard]] bool empty() const noexcept { return nx_ == 0; }
  [[nodiscard]] int nx() const noexcept { return nx_; }
  [[nodiscard]] int ny() const noexcept { return ny_; }
  [[nodiscard]] double cell() const noexcept { return cell_; }
  [[nodiscard]] Eigen::Vector2d min() const noexcept { return min_; }
  [[nodiscard]] State state(int i, int j) const noexcept { return static_cast<State>(state_[index(i, j)]); }
  /// The states, row-major (for checkpoints); restore() takes them back.
  [[nodiscard]] const std::vector<std::uint8_t>& states() const noexcept { return state_; }
  /// Throws vantage::InputError unless `states` has nx() × ny() entries, each a State.
  void restore(const std::vector<std::uint8_t>& states);

 private:
  /// Row-major index of cell (i, j), in the states and in a field from distancesFrom().
  [[nodiscard]] std::size_t index(int i, int j) const noexcept {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
  }
  /// The cell holding p, clamped into the grid; `outside` is the straight line from p to that cell's
  /// nearest point (0 inside).
  void clampedCell(const Eigen::Vector2d& p, int& i, int& j, double& outside) const noexcept;

  Eigen::Vector2d min_ = Eigen::Vector2d::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> state_;
};

}  // namespace vantage
