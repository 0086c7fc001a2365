// Next-Best-View decision (Eqs. 1, 8–10).
#include "vantage/planners/nbv_selector.hpp"

#include <cmath>

#include "vantage/kernels/error.hpp"

namespace vantage::planners {

NbvSelector::NbvSelector(CostOptions costs, TerminationRule termination)
    : costs_(costs), termination_(termination) {}

NbvDecision NbvSelector::decide(const std::vector<Pose2>& candidates, const std::vector<double>& gains,
                                const Pose2& robot, const std::vector<Pose2>& visited,
                                const PointCloud& occupied, const std::vector<bool>* reachable,
                                std::size_t turn_free_from) {
  if (gains.size() != candidates.size()) throw InputError("NbvSelector: one gain per candidate is required");
  if (reachable && reachable->size() != candidates.size())
    throw InputError("NbvSelector: one reachability flag per candidate is required");
  if (!std::isfinite(robot.x) || !std::isfinite(robot.y) || !std::isfinite(robot.yaw))
    throw InputError("NbvSelector: non-finite robot pose");
  for (const auto& c : candidates)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.yaw))
      throw InputError("NbvSelector: non-finite candidate pose");

  const auto near_visited = HorizontalNearest::fromPoses(visited, costs_.visited_threshold);
  const auto near_object = HorizontalNearest::fromPoints(occupied, costs_.object_threshold);
  NbvDecision d;
  d.gains = gains;
  d.position_costs.resize(candidates.size());
  d.traversal_costs.resize(candidates.size());
  d.utilities.resize(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Pose2& c = candidates[k];
    d.position_costs[k] =
        positionCost(near_visited.distance(c.x, c.y), near_object.distance(c.x, c.y), costs_);
    d.traversal_costs[k] =
        traversalCost(reachable ? bool((*reachable)[k]) : true, k < turn_free_from && isBehind(robot, c), costs_);
    d.utilities[k] = utility(gains[k], d.position_costs[k], d.traversal_costs[k]);
  }
  d.best = bestCandidate(d.utilities);
  if (!d.best) {
    d.terminate = true;
    return d;
  }
  d.best_utility = d.utilities[*d.best];
  if (!first_best_) first_best_ = d.best_utility;
  d.terminate = termination_.shouldStop(d.best_utility, *first_best_);
  return d;
}

NbvDecision NbvSelector::decide(const std::vector<Pose2>& candidates, const GainFunction& gain,
                                const Pose2& robot, const std::vector<Pose2>& visited,
                                const PointCloud& occupied, const std::vector<bool>* reachable) {
  if (!gain) throw InputError("NbvSelector: empty gain function");
  return decide(candidates, gain(candidates), robot, visited, occupied, reachable);
}

}  // namespace vantage::planners
