// Costs and utility of a scan candidate (paper Sec. III-C/D, Eqs. 1, 8–10; SPEC §3):
// position cost P_c, traversal cost T_c, utility U_c = G_c (1 - P_c)(1 - T_c), the NBV choice with
// its deterministic tie-break, and the termination test.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage::planners {

/// Options of the cost terms. Defaults are SPEC §3's (`cost.*` keys).
struct CostOptions {
  double visited_threshold = 2.0;  ///< d_thres for visited scan poses, m (`cost.position.visited_threshold`)
  double object_threshold =
      1.0;              ///< d_thres for the object's occupied voxels, m (`cost.position.object_threshold`)
  double behind = 0.3;  ///< added to T_c when c lies behind the robot (`cost.behind`)
};

/// f(d; d_thres) = 1 - d / d_thres for 0 <= d <= d_thres, else 0 (Eq. 8).
[[nodiscard]] double proximityFalloff(double d, double d_thres) noexcept;

/// Position cost (Eq. 8): P_c = max(f(d_visited; visited_threshold), f(d_object; object_threshold)).
/// Pass +infinity for a distance that does not exist (no visited pose, no occupied voxel yet).
[[nodiscard]] double positionCost(double d_visited, double d_object,
                                  const CostOptions& options = {}) noexcept;

/// True when c lies behind the robot: |bearing(robot -> c) - heading| > 90°. A candidate at the
/// robot's own position has no bearing and is not behind.
[[nodiscard]] bool isBehind(const Pose2& robot, const Pose2& candidate) noexcept;

/// Traversal cost (Eq. 9): 1 when no valid path reaches c, else 0; plus `behind` when c is behind
/// the robot. Capped at 1 so that utility stays non-negative.
[[nodiscard]] double traversalCost(bool reachable, bool behind, const CostOptions& options = {}) noexcept;

/// Utility (Eq. 1): U_c = G_c (1 - P_c) (1 - T_c).
[[nodiscard]] double utility(double gain, double position_cost, double traversal_cost) noexcept;

/// Index of the largest utility; ties go to the lower index (SPEC §1 step 8), NaN never wins.
/// Empty input gives std::nullopt.
[[nodiscard]] std::optional<std::size_t> bestCandidate(const std::vector<double>& utilities) noexcept;

/// Termination test of Eq. 10 in its two forms: absolute (U_best < u_thres) and relative
/// (U_best < fraction * U_best of the first scan). A non-positive threshold disables that form.
struct TerminationRule {
  double absolute = 0.0;  ///< u_thres in gain units (nats); 0 disables
  double relative = 0.0;  ///< fraction of the first decision's U_best; 0 disables
  [[nodiscard]] bool shouldStop(double u_best, double first_u_best) const noexcept;
};

/// Horizontal (x, y) distance from a query to the nearest of a fixed point set, exact up to a cut-off:
/// what Eq. 8 needs for d_visited and d_object, since f(d; d_thres) is 0 beyond d_thres. Points are
/// bucketed on a square grid of side `cutoff`, so a query reads 3 × 3 buckets.
/// \note Threading guarantees: immutable after construction; distance() may be called concurrently.
class HorizontalNearest {
 public:
  /// Throws vantage::InputError for a non-positive or non-finite cut-off. Non-finite points are skipped.
  HorizontalNearest(const std::vector<Eigen::Vector2d>& points, double cutoff);
  /// Occupied voxel centres (or any 3-D points): z is ignored.
  [[nodiscard]] static HorizontalNearest fromPoints(const PointCloud& points, double cutoff);
  /// Visited scan poses: the yaw is ignored.
  [[nodiscard]] static HorizontalNearest fromPoses(const std::vector<Pose2>& poses, double cutoff);

  /// Distance to the nearest point when it is closer than the cut-off, else +infinity.
  [[nodiscard]] double distance(double x, double y) const noexcept;
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] double cutoff() const noexcept { return cutoff_; }

 private:
  [[nodiscard]] std::int64_t bucket(double v) const noexcept;
  double cutoff_;
  std::size_t count_ = 0;
  std::unordered_map<std::uint64_t, std::vector<Eigen::Vector2d>> buckets_;
};

}  // namespace vantage::planners
