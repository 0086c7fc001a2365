// Cost and utility formulas (Eqs. 1, 8–10).
#include "vantage/planners/costs.hpp"

#include <algorithm>
#include <cmath>

namespace vantage::planners {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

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

}  // namespace vantage::planners
