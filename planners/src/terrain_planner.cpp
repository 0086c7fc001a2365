// OMPL RRT (scan candidates) and RRT* (paths) over the traversability map, with caller-seeded streams.
#include "vantage/planners/terrain_planner.hpp"

#include <ompl/base/Goal.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <memory>
#include <unordered_map>

#include "grid_nearest_neighbors.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::planners {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitMix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Uniform SE(2) sampler drawing from its own stream, seeded by Vantage (not by OMPL's global seed).
class SeededSE2Sampler final : public ob::StateSampler {
 public:
  SeededSE2Sampler(const ob::StateSpace* space, std::uint32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
    const auto& b = space->as<ob::SE2StateSpace>()->getBounds();
    lo_x_ = b.low[0];
    hi_x_ = b.high[0];
    lo_y_ = b.low[1];
    hi_y_ = b.high[1];
  }
  void sampleUniform(ob::State* state) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.uniformReal(lo_x_, hi_x_));
    s->setY(rng_.uniformReal(lo_y_, hi_y_));
    s->setYaw(rng_.uniformReal(-kPi, kPi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.uniformReal(n->getX() - distance, n->getX() + distance));
    s->setY(rng_.uniformReal(n->getY() - distance, n->getY() + distance));
    s->setYaw(rng_.uniformReal(-kPi, kPi));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.gaussian(m->getX(), stddev));
    s->setY(rng_.gaussian(m->getY(), stddev));
    s->setYaw(rng_.uniformReal(-kPi, kPi));
    space_->enforceBounds(state);
  }

 private:
  double lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0;
};

/// A goal no state satisfies: the RRT grows for its candidates only (SPEC §1 step 6).
class NeverSatisfiedGoal final : public ob::Goal {
 public:
  explicit NeverSatisfiedGoal(const ob::SpaceInformationPtr& si) : ob::Goal(si) {}
  bool isSatisfied(const ob::State* /*state*/) const override { return false; }
};

/// OMPL's RRT with its goal-bias stream seeded and its tree readable.
class SeededRRT final : public og::RRT {
 public:
  SeededRRT(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRT(si) { rng_.setLocalSeed(seed); }
  [[nodiscard]] std::size_t nodes() const { return nn_ ? nn_->size() : 0; }
  /// Tree in insertion order (GridNearestNeighbors lists in insertion order): index 0 is the root.
  void tree(std::vector<Pose2>& poses, std::vector<int>& parent) const {
    std::vector<Motion*> motions;
    if (nn_) nn_->list(motions);
    std::unordered_map<const Motion*, int> index;
    index.reserve(motions.size());
    poses.clear();
    parent.clear();
    for (const Motion* m : motions) {
      const auto* s = m->state->as<ob::SE2StateSpace::StateType>();
      index[m] = static_cast<int>(poses.size());
      poses.push_back({s->getX(), s->getY(), s->getYaw()});
      parent.push_back(m->parent ? index.at(m->parent) : -1);  // parents are inserted before children
    }
  }
};

/// OMPL's RRT* with its goal-bias stream seeded.
class SeededRRTstar final : public og::RRTstar {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

void validate(const Pose2& p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw InputError(std::string("planner: non-finite ") + what + " pose");
}

void validate(const PlannerOptions& o) {
  if (!(std::isfinite(o.rewire_factor) && o.rewire_factor > 0.0) ||
      !(std::isfinite(o.range) && o.range >= 0.0) ||
      !(std::isfinite(o.motion_resolution) && o.motion_resolution > 0.0 && o.motion_resolution <= 1.0) ||
      !(std::isfinite(o.yaw_weight) && o.yaw_weight >= 0.0))
    throw InputError(
        "planner: range >= 0, motion_resolution in (0, 1], yaw_weight >= 0 and rewire_factor > 0 are "
        "required");
}

/// SE(2) space over the map's window with the seeded sampler, validity by footprint, and motion checks
/// every `motion_resolution` cells.
ob::SpaceInformationPtr makeSpace(const TraversabilityMap& map, const PlannerOptions& o, std::uint32_t seed) {
  // OMPL reports progress at info level; planning runs every decision, so keep only its warnings.
  if (ompl::msg::getLogLevel() < ompl::msg::LOG_WARN) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  const Eigen::Vector2d lo = map.windowMin(), hi = map.windowMax();
  bounds.setLow(0, lo.x());
  bounds.setHigh(0, hi.x());
  bounds.setLow(1, lo.y());
  bounds.setHigh(1, hi.y());
  space->setBounds(bounds);
  space->setSubspaceWeight(1, o.yaw_weight);
  // Every sampler a planner allocates gets its own stream, numbered in allocation order.
  auto allocated = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, allocated](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    const auto k = (*allocated)++;
    return std::make_shared<SeededSE2Sampler>(
        s, static_cast<std::uint32_t>(splitMix64((static_cast<std::uint64_t>(seed) << 20) ^ k)));
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&map](const ob::State* state) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    return map.isPoseValid(s->getX(), s->getY());
  });
  si->setStateValidityCheckingResolution(o.motion_resolution * map.cell() / space->getMaximumExtent());
  si->setup();
  return si;
}

/// The heading in OMPL's SO(2) interval [-pi, pi). std::remainder alone gives [-pi, pi], and a state at
/// +pi fails SO2StateSpace::satisfiesBounds: a start there is skipped as out of bounds ("There are no
/// valid initial states"), and a goal or motion end there trips the bounds assertion of
/// SO2StateSpace::distance. +pi is the heading of a robot facing -x (atan2(+0, -1)), so it is folded
/// onto -pi, the same heading; every other heading is unchanged.
double headingInOmplBounds(double yaw) noexcept {
  const double h = std::remainder(yaw, 2.0 * kPi);
  return h >= kPi ? h - 2.0 * kPi : h;
}

void setPose(ob::State* state, const Pose2& p) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setX(p.x);
  s->setY(p.y);
  s->setYaw(headingInOmplBounds(p.yaw));
}

bool checkMotion(const ob::SpaceInformationPtr& si, const Pose2& a, const Pose2& b) {
  ob::ScopedState<ob::SE2StateSpace> sa(si), sb(si);
  setPose(sa.get(), a);
  setPose(sb.get(), b);
  return si->isValid(sa.get()) && si->checkMotion(sa.get(), sb.get());
}

bool checkPath(const ob::SpaceInformationPtr& si, const std::vector<Pose2>& path) {
  if (path.empty()) return false;
  if (path.size() == 1) return checkMotion(si, path[0], path[0]);
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    if (!checkMotion(si, path[k], path[k + 1])) return false;
  return true;
}

/// Greedy shortcutting: from each kept state jump to the farthest later state reachable by one valid
/// motion. Deterministic (no random picks, unlike OMPL's PathSimplifier) and, by the triangle
/// inequality, never longer than its input.
std::vector<Pose2> shortcut(const ob::SpaceInformationPtr& si, const std::vector<Pose2>& path) {
  if (path.size() <= 2) return path;
  std::vector<Pose2> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !checkMotion(si, path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace

std::vector<Pose2> ScanCandidates::branch(std::size_t k) const {
  if (k >= poses.size()) throw InputError("ScanCandidates::branch: node index out of range");
  std::vector<Pose2> out;
  for (int n = static_cast<int>(k); n >= 0; n = parent[static_cast<std::size_t>(n)])
    out.push_back(poses[static_cast<std::size_t>(n)]);
  out.push_back(root);
  return {out.rbegin(), out.rend()};
}

double ScanCandidates::branchLength(std::size_t k) const {
  return horizontalLength(branch(k));
}

double horizontalLength(const std::vector<Pose2>& poses) noexcept {
  double len = 0.0;
  for (std::size_t k = 1; k < poses.size(); ++k)
    len += std::hypot(poses[k].x - poses[k - 1].x, poses[k].y - poses[k - 1].y);
  return len;
}

std::uint32_t deriveSeed(std::uint64_t mission_seed, std::uint64_t step, std::uint64_t purpose) noexcept {
  return static_cast<std::uint32_t>(splitMix64(splitMix64(splitMix64(mission_seed) ^ step) ^ purpose) >> 32);
}

ScanCandidates growCandidates(const TraversabilityMap& map, const Pose2& robot, const PlannerOptions& options,
                              std::uint32_t seed) {
  validate(robot, "robot");
  validate(options);
  ScanCandidates out;
  out.root = robot;
  if (!map.isPoseValid(robot.x, robot.y)) {
    out.status = ScanCandidates::Status::kInvalidStart;
    return out;
  }
  if (options.candidates == 0) {
    out.status = ScanCandidates::Status::kComplete;
    return out;
  }
  const auto si = makeSpace(map, options, splitMix64(seed) & 0xFFFFFFFFu);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> start(si);
  setPose(start.get(), robot);
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<NeverSatisfiedGoal>(si));

  auto rrt = std::make_shared<SeededRRT>(si, seed);
  rrt->setProblemDefinition(pdef);
  if (options.range > 0.0) rrt->setRange(options.range);
  // Exact, no random pivots, canonical order of ties (see grid_nearest_neighbors.hpp). Also sets up.
  rrt->setNearestNeighbors<detail::GridNearestNeighbors>();

  const std::size_t target = options.candidates + 1;  // the root is a tree node but not a candidate
  std::uint64_t iterations = 0;
  const ob::PlannerTerminationCondition ptc(
      [&] { return rrt->nodes() >= target || iterations++ >= options.candidate_max_iterations; });
  (void)rrt->solve(ptc);  // never solved by construction; the tree is the result

  std::vector<Pose2> poses;
  std::vector<int> parent;
  rrt->tree(poses, parent);
  if (poses.empty()) {  // OMPL refused the start (its own validity and bounds tests): no tree
    out.status = ScanCandidates::Status::kInvalidStart;
    return out;
  }
  // Drop the root (index 0) and renumber: parent −1 is the root.
  for (std::size_t k = 1; k < poses.size(); ++k) {
    out.poses.push_back(poses[k]);
    out.parent.push_back(parent[k] - 1);
  }
  out.status = out.poses.size() == options.candidates ? ScanCandidates::Status::kComplete
                                                      : ScanCandidates::Status::kIncomplete;
  return out;
}

PlannedPath planPath(const TraversabilityMap& map, const Pose2& start, const Pose2& goal,
                     const PlannerOptions& options, std::uint32_t seed, const std::vector<Pose2>* hint) {
  validate(start, "start");
  validate(goal, "goal");
  validate(options);
  if (hint)
    for (const auto& p : *hint) validate(p, "hint");
  PlannedPath out;
  if (!map.isPoseValid(start.x, start.y)) {
    out.status = PlannedPath::Status::kInvalidStart;
    return out;
  }
  if (!map.isPoseValid(goal.x, goal.y)) {
    out.status = PlannedPath::Status::kInvalidGoal;
    return out;
  }
  const auto si = makeSpace(map, options, splitMix64(seed) & 0xFFFFFFFFu);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> s(si), g(si);
  setPose(s.get(), start);
  setPose(g.get(), goal);
  pdef->setStartAndGoalStates(s, g);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));  // never "good enough": run the whole iteration budget
  pdef->setOptimizationObjective(objective);

  auto rrt_star = std::make_shared<SeededRRTstar>(si, seed);
  rrt_star->setProblemDefinition(pdef);
  if (options.range > 0.0) rrt_star->setRange(options.range);
  rrt_star->setRewireFactor(options.rewire_factor);
  rrt_star->setNearestNeighbors<detail::GridNearestNeighbors>();  // as for the RRT; also sets up
  const unsigned budget = options.path_iterations;
  const ob::PlannerTerminationCondition ptc([&] { return rrt_star->numIterations() >= budget; });
  const ob::PlannerStatus status = rrt_star->solve(ptc);

  std::vector<Pose2> path;
  if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
    const auto* geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t k = 0; k < geometric->getStateCount(); ++k) {
      const auto* st = geometric->getState(static_cast<unsigned>(k))->as<ob::SE2StateSpace::StateType>();
      path.push_back({st->getX(), st->getY(), st->getYaw()});
    }
    if (options.simplify) path = shortcut(si, path);
  }
  std::vector<Pose2> hinted;
  if (hint && hint->size() >= 2 && checkPath(si, *hint)) {
    hinted = options.simplify ? shortcut(si, *hint) : *hint;
    hinted.front() = start;  // the hint's ends are the request's (same positions; yaw as requested)
    hinted.back() = goal;
    const auto near = [](const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y) <= 1e-9; };
    if (!near(hint->front(), start) || !near(hint->back(), goal)) hinted.clear();  // hint for another request
  }
  if (!hinted.empty() && (path.empty() || horizontalLength(hinted) < horizontalLength(path))) {
    out.states = std::move(hinted);
    out.from_hint = true;
  } else {
    out.states = std::move(path);
  }
  out.status = out.states.empty() ? PlannedPath::Status::kNotFound : PlannedPath::Status::kFound;
  out.length = horizontalLength(out.states);
  return out;
}

bool isMotionValid(const TraversabilityMap& map, const Pose2& a, const Pose2& b,
                   const PlannerOptions& options) {
  validate(a, "motion start");
  validate(b, "motion end");
  validate(options);
  return checkMotion(makeSpace(map, options, 0), a, b);
}

}  // namespace vantage::planners
