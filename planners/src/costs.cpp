// Cost and utility formulas (Eqs. 1, 8–10).
#include "vantage/planners/costs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/kernels/error.hpp"

namespace vantage::planners {
namespace {
constexpr double kPi = 3.14159265358979323846;

std::uint64_t bucketKey(std::int64_t bx, std::int64_t by) noexcept {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(bx)) << 32) | static_cast<std::uint32_t>(by);
}
}  // namespace

double proximityFalloff(double d, double d_thres) noexcept {
  if (!(d_thres > 0.0) || !(d >= 0.0) || d > d_thres) return 0.0;
  return 1.0 - d / d_thres;
}

double positionCost(double d_visited, double d_object, const CostOptions& options) noexcept {
  return std::max(proximityFalloff(d_visited, options.visited_threshold),
                  proximityFalloff(d_object, options.object_threshold));
}

bool isBehind(const Pose2& robot, const Pose2& candidate) noexcept {
  const double dx = candidate.x - robot.x, dy = candidate.y - robot.y;
  if (dx == 0.0 && dy == 0.0) return false;
  double diff = std::atan2(dy, dx) - robot.yaw;
  diff = std::remainder(diff, 2.0 * kPi);  // wrap to [-pi, pi]
  return std::abs(diff) > 0.5 * kPi;
}

double traversalCost(bool reachable, bool behind, const CostOptions& options) noexcept {
  double t = reachable ? 0.0 : 1.0;
  if (behind) t += options.behind;
  return std::min(t, 1.0);
}

double utility(double gain, double position_cost, double traversal_cost) noexcept {
  return gain * (1.0 - position_cost) * (1.0 - traversal_cost);
}

std::optional<std::size_t> bestCandidate(const std::vector<double>& utilities) noexcept {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < utilities.size(); ++i) {
    if (std::isnan(utilities[i])) continue;
    if (!best || utilities[i] > utilities[*best]) best = i;  // strict '>' keeps the lower index on ties
  }
  return best;
}

bool TerminationRule::shouldStop(double u_best, double first_u_best) const noexcept {
  if (absolute > 0.0 && u_best < absolute) return true;
  if (relative > 0.0 && first_u_best > 0.0 && u_best < relative * first_u_best) return true;
  return false;
}

HorizontalNearest::HorizontalNearest(const std::vector<Eigen::Vector2d>& points, double cutoff)
    : cutoff_(cutoff) {
  if (!std::isfinite(cutoff) || !(cutoff > 0.0))
    throw InputError("HorizontalNearest: cut-off must be positive and finite");
  for (const auto& p : points) {
    if (!p.allFinite() || std::abs(p.x()) > 1e9 || std::abs(p.y()) > 1e9) continue;
    buckets_[bucketKey(bucket(p.x()), bucket(p.y()))].push_back(p);
    ++count_;
  }
}

HorizontalNearest HorizontalNearest::fromPoints(const PointCloud& points, double cutoff) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(points.size());
  for (const auto& p : points) xy.emplace_back(p.x(), p.y());
  return HorizontalNearest(xy, cutoff);
}

HorizontalNearest HorizontalNearest::fromPoses(const std::vector<Pose2>& poses, double cutoff) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(poses.size());
  for (const auto& p : poses) xy.emplace_back(p.x, p.y);
  return HorizontalNearest(xy, cutoff);
}

std::int64_t HorizontalNearest::bucket(double v) const noexcept {
  return static_cast<std::int64_t>(std::floor(v / cutoff_));
}

double HorizontalNearest::distance(double x, double y) const noexcept {
  if (!std::isfinite(x) || !std::isfinite(y) || buckets_.empty())
    return std::numeric_limits<double>::infinity();
  const std::int64_t bx = bucket(x), by = bucket(y);
  double best2 = std::numeric_limits<double>::infinity();
  for (std::int64_t j = by - 1; j <= by + 1; ++j) {
    for (std::int64_t i = bx - 1; i <= bx + 1; ++i) {
      const auto it = buckets_.find(bucketKey(i, j));
      if (it == buckets_.end()) continue;
      for (const auto& p : it->second)
        best2 = std::min(best2, (p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y));
    }
  }
  const double d = std::sqrt(best2);
  return d < cutoff_ ? d : std::numeric_limits<double>::infinity();
}

}  // namespace vantage::planners
