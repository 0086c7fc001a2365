// Next-Best-View decision (paper Sec. III-C/D, SPEC §1 steps 7–8): costs of every candidate, utility
// U_c = G_c (1 − P_c)(1 − T_c) (Eq. 1), argmax with the lower-index tie-break and the termination test
// (Eq. 10). Gains come from outside through an interface: planners never see the map or the scorer.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "vantage/kernels/geometry.hpp"
#include "vantage/planners/costs.hpp"

namespace vantage::planners {

/// Scores a batch of candidate poses: one gain G_c per pose, in order (the mission wires the real scorer).
using GainFunction = std::function<std::vector<double>(const std::vector<Pose2>&)>;

/// What one decision saw and chose.
struct NbvDecision {
  std::vector<double> gains;
  std::vector<double> position_costs;   ///< P_c (Eq. 8)
  std::vector<double> traversal_costs;  ///< T_c (Eq. 9)
  std::vector<double> utilities;        ///< U_c (Eq. 1)
  std::optional<std::size_t> best;      ///< argmax U_c, lower index on ties; none without candidates
  double best_utility = 0.0;            ///< U_best (0 without candidates)
  bool terminate = false;               ///< Eq. 10 in its absolute or relative form, or no candidate at all
};

/// The decision step of the loop. It remembers the first decision's U_best, the reference of the
/// relative termination rule, so one selector serves one mission.
/// \note Threading guarantees: none; one selector per mission, used from one thread at a time.
class NbvSelector {
 public:
  explicit NbvSelector(CostOptions costs = {}, TerminationRule termination = {});

  /// Decides among `candidates` with their `gains` (same length, else vantage::InputError). `visited`
  /// are the scan poses so far (the current one included), `occupied` the occupied voxel centres of the
  /// ROI map (only x, y are used). `reachable` (optional, same length) marks candidates a valid path
  /// reaches; RRT nodes all are, which is the default. Candidates from index `turn_free_from` on are
  /// not charged `CostOptions::behind` (view goals several steps away, whose walk ends facing its own
  /// way); by default every candidate is.
  [[nodiscard]] NbvDecision decide(const std::vector<Pose2>& candidates, const std::vector<double>& gains,
                                   const Pose2& robot, const std::vector<Pose2>& visited,
                                   const PointCloud& occupied, const std::vector<bool>* reachable = nullptr,
                                   std::size_t turn_free_from = static_cast<std::size_t>(-1));
  /// Same, with the gains from `gain` (called once with all candidates).
  [[nodiscard]] NbvDecision decide(const std::vector<Pose2>& candidates, const GainFunction& gain,
                                   const Pose2& robot, const std::vector<Pose2>& visited,
                                   const PointCloud& occupied, const std::vector<bool>* reachable = nullptr);

  /// U_best of the first decision, once there was one with a candidate.
  [[nodiscard]] std::optional<double> firstBestUtility() const noexcept { return first_best_; }
  /// Sets what firstBestUtility() returns: a mission resumed from a checkpoint continues with the
  /// reference its first decision set.
  void restoreFirstBestUtility(std::optional<double> u) noexcept { first_best_ = u; }
  [[nodiscard]] const CostOptions& costOptions() const noexcept { return costs_; }

 private:
  CostOptions costs_;
  TerminationRule termination_;
  std::optional<double> first_best_;
};

}  // namespace vantage::planners
