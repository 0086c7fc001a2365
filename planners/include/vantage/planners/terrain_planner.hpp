// Sampling-based planning on the traversability map (paper Sec. III-D, SPEC §1 steps 6 and 9): an OMPL
// RRT grown without a goal gives the scan candidates, an OMPL RRT* gives the path to the chosen one.
// Every random draw comes from a stream seeded by the caller (SPEC §5), never from OMPL's process-wide
// seed, so a mission is reproducible from its seed however many missions ran before it in the process.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/kernels/geometry.hpp"
#include "vantage/planners/traversability.hpp"

namespace vantage::planners {

/// Options shared by both planners.
struct PlannerOptions {
  /// Scan candidates per decision (SPEC §1 step 6 default; paper Sec. IV: 150 in simulation, 75 on the
  /// robot).
  std::size_t candidates = 150;
  /// The RRT stops when this many iterations did not give `candidates` nodes (a robot boxed in by unsafe
  /// terrain); an iteration count, never wall time (SPEC §5).
  std::uint64_t candidate_max_iterations = 100000;
  /// Longest edge of either tree, m; 0 = OMPL's own default (0.2 × the window's diagonal, ~3.4 m for
  /// 12 m), which the paper's OMPL planners used.
  double range = 0.0;
  /// Spacing of the validity checks along a motion, as a fraction of a cell (0.25 → 1.25 cm at 5 cm
  /// cells): finer than a cell, so no cell a motion crosses is skipped.
  double motion_resolution = 0.25;
  /// Weight of yaw in the SE(2) distance. 0: a circular footprint does not care about heading, so RRT*
  /// minimises the horizontal length walked (SPEC §4 d_t) and lengths are comparable between trees.
  double yaw_weight = 0.0;
  /// RRT* iterations (its stopping rule; never wall time). 500, measured on the planner tests' course
  /// (kerb strip, stairwell, stanchion; 10 goals across the 12 m window): after simplification the paths
  /// total 40.42 m at 500 iterations, 40.25 m at 1000 and 40.18 m at 2000 (0.6 % longer in about a
  /// seventh of the time, 41 vs 301 ms a path there; RRT*'s cost per iteration grows with the tree).
  unsigned path_iterations = 500;
  /// RRT*'s rewiring factor (OMPL's setRewireFactor; its default is 1.1). RRT* rewires among the
  /// k = factor · 2^(d+1) e (1 + 1/d) · log n nearest nodes with d = 3 for SE(2), ~60 log n, which makes
  /// each iteration touch hundreds of nodes; at 500 iterations lowering it changed neither the lengths
  /// nor the time much, so OMPL's default is kept.
  double rewire_factor = 1.1;
  /// Greedy, deterministic shortcutting of the RRT* path (and of a hint path).
  bool simplify = true;
};

/// The RRT's nodes: the scan candidates C (SPEC §1 step 6). Node k's parent is parent[k], −1 for the
/// root (the robot's pose, which is not a candidate). Parents precede children.
struct ScanCandidates {
  enum class Status {
    kComplete,      ///< exactly `candidates` nodes
    kIncomplete,    ///< the iteration cap was reached first (fewer nodes)
    kInvalidStart,  ///< the robot's own pose is not valid: no tree
  };
  Status status = Status::kInvalidStart;
  Pose2 root;
  std::vector<Pose2> poses;
  std::vector<int> parent;

  [[nodiscard]] std::size_t size() const noexcept { return poses.size(); }
  /// Poses from the root to node k (both included).
  [[nodiscard]] std::vector<Pose2> branch(std::size_t k) const;
  /// Horizontal length of branch(k), m.
  [[nodiscard]] double branchLength(std::size_t k) const;
};

/// A path from the robot to a goal (SPEC §1 step 9).
struct PlannedPath {
  enum class Status {
    kFound,     ///< states run from the start to the goal, every state and motion valid
    kNotFound,  ///< the iteration budget ran out (and no valid hint was given)
    kInvalidStart,
    kInvalidGoal,
  };
  Status status = Status::kNotFound;
  std::vector<Pose2> states;
  double length = 0.0;     ///< horizontal length, m
  bool from_hint = false;  ///< the (simplified) hint was shorter than the RRT* path, or RRT* found none
};

/// Horizontal length of a polyline of poses, m.
[[nodiscard]] double horizontalLength(const std::vector<Pose2>& poses) noexcept;

/// A 32-bit seed for one planner call, derived from the mission seed and a call's identity (e.g. the
/// decision index and 0 for candidates, 1 for the path) by SplitMix64, so streams never overlap by accident.
[[nodiscard]] std::uint32_t deriveSeed(std::uint64_t mission_seed, std::uint64_t step,
                                       std::uint64_t purpose) noexcept;

/// OMPL RRT in SE(2) over the valid poses of `map`, grown from `robot` with a goal that is never satisfied
/// until it has `options.candidates` nodes. Poses may have any finite heading: the planners hand OMPL
/// its equivalent in [-pi, pi) (+pi itself lies outside OMPL's SO(2) bounds), so +pi and -pi give the
/// same tree. Deterministic for a seed. Throws vantage::InputError for a non-finite pose or bad options.
[[nodiscard]] ScanCandidates growCandidates(const TraversabilityMap& map, const Pose2& robot,
                                            const PlannerOptions& options, std::uint32_t seed);

/// OMPL RRT* from `start` to `goal` minimising length, stopped after `options.path_iterations`
/// iterations, then simplified. If `hint` (a path known to be valid, e.g. the RRT branch to the goal) is
/// given and checks valid on `map`, the result is the shorter of the two, so it is never longer than the
/// hint. Deterministic for a seed. Throws vantage::InputError for non-finite poses or bad options.
[[nodiscard]] PlannedPath planPath(const TraversabilityMap& map, const Pose2& start, const Pose2& goal,
                                   const PlannerOptions& options, std::uint32_t seed,
                                   const std::vector<Pose2>* hint = nullptr);

/// Whether the straight motion a → b is valid on `map` at `options.motion_resolution` (the planners' own
/// test).
[[nodiscard]] bool isMotionValid(const TraversabilityMap& map, const Pose2& a, const Pose2& b,
                                 const PlannerOptions& options = {});

}  // namespace vantage::planners
