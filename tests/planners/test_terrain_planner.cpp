// RRT scan candidates and RRT* paths on a synthetic terrain: counts, validity of every node, state and
// motion, RRT* against the RRT branch, and determinism from the seed (SPEC §5).
#include <catch2/catch.hpp>

#include <cmath>

#include "planners/terrain_fixtures.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/planners/terrain_planner.hpp"

using namespace vantage;
using namespace vantage::planners;
using vantage::test::kNaN;

namespace {

/// Ground with a 0.25 m kerb strip, a stairwell hole and a stanchion: obstacles the trees must avoid.
const ElevationMap& courseMap() {
  static const ElevationMap map = [] {
    auto cloud = vantage::test::sampleTerrain([](double x, double y) {
      if (std::abs(x + 2.5) < 0.5 && std::abs(y - 1.5) < 1.0) return kNaN;  // stairwell
      if (x > 1.5 && x < 2.0 && y > -4.0) return 0.25;                      // kerb strip
      return 0.0;
    });
    vantage::test::addPost(cloud, -1.0, -2.0, 0.05, 0.0, 1.1);
    return vantage::test::buildMap(cloud);
  }();
  return map;
}

const TraversabilityMap& courseTraversability(int threads = 1) {
  static const TraversabilityMap one(courseMap(), [] {
    TraversabilityOptions o;
    o.threads = 1;
    return o;
  }());
  static const TraversabilityMap two(courseMap(), [] {
    TraversabilityOptions o;
    o.threads = 2;
    return o;
  }());
  return threads == 2 ? two : one;
}

bool samePoses(const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].x != b[k].x || a[k].y != b[k].y || a[k].yaw != b[k].yaw) return false;
  return true;
}

}  // namespace

TEST_CASE("RRT gives exactly N valid candidates whose branches are valid motions", "[integration]") {
  const auto& t = courseTraversability();
  const Pose2 robot{0.0, 0.0, 0.3};
  REQUIRE(t.isPoseValid(robot.x, robot.y));
  PlannerOptions o;
  const auto c = growCandidates(t, robot, o, 11u);
  REQUIRE(c.status == ScanCandidates::Status::kComplete);
  REQUIRE(c.size() == 150);
  REQUIRE(c.parent.size() == 150);
  int beyond_kerb = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    INFO("node " << k);
    CHECK(t.isPoseValid(c.poses[k].x, c.poses[k].y));
    CHECK(t.isPoseValidBruteForce(c.poses[k].x, c.poses[k].y));
    REQUIRE(c.parent[k] < static_cast<int>(k));  // parents precede children
    const Pose2& from = c.parent[k] < 0 ? c.root : c.poses[static_cast<std::size_t>(c.parent[k])];
    CHECK(isMotionValid(t, from, c.poses[k], o));
    beyond_kerb += c.poses[k].x > 2.0 ? 1 : 0;
  }
  CHECK(beyond_kerb > 0);  // the tree went round the kerb strip's open end
  // A smaller N is honoured exactly as well.
  o.candidates = 75;
  CHECK(growCandidates(t, robot, o, 11u).size() == 75);
}

TEST_CASE("RRT* paths are valid and never longer than the RRT branch to the same node", "[integration]") {
  const auto& t = courseTraversability();
  const Pose2 robot{0.0, 0.0, 0.0};
  const PlannerOptions o;
  const auto c = growCandidates(t, robot, o, 5u);
  REQUIRE(c.size() == 150);
  int raw_shorter = 0, checked = 0;
  for (std::size_t k = 0; k < c.size(); k += 15) {
    INFO("node " << k);
    const auto branch = c.branch(k);
    const auto p = planPath(t, robot, c.poses[k], o, deriveSeed(5, k, 1), &branch);
    REQUIRE(p.status == PlannedPath::Status::kFound);
    REQUIRE(p.states.size() >= 2);
    CHECK(p.states.front().x == robot.x);
    CHECK(p.states.back().x == c.poses[k].x);
    CHECK(p.states.back().y == c.poses[k].y);
    CHECK(p.length == Approx(horizontalLength(p.states)));
    CHECK(p.length <= c.branchLength(k) + 1e-12);
    CHECK(p.length >= std::hypot(c.poses[k].x, c.poses[k].y) - 1e-9);  // no shorter than the straight line
    for (const auto& s : p.states) CHECK(t.isPoseValid(s.x, s.y));
    for (std::size_t m = 0; m + 1 < p.states.size(); ++m)
      CHECK(isMotionValid(t, p.states[m], p.states[m + 1], o));
    // RRT* alone (no hint) is also valid, and on this course it is at most the branch's length.
    const auto raw = planPath(t, robot, c.poses[k], o, deriveSeed(5, k, 1));
    REQUIRE(raw.status == PlannedPath::Status::kFound);
    for (const auto& s : raw.states) CHECK(t.isPoseValid(s.x, s.y));
    raw_shorter += raw.length <= c.branchLength(k) + 1e-9 ? 1 : 0;
    ++checked;
  }
  CHECK(raw_shorter == checked);
}

TEST_CASE("planners report invalid starts, goals and unreachable goals as values", "[unit]") {
  const auto& t = courseTraversability();
  const PlannerOptions o;
  const auto c = growCandidates(t, {-2.5, 1.5, 0.0}, o, 1u);  // inside the stairwell
  CHECK(c.status == ScanCandidates::Status::kInvalidStart);
  CHECK(c.size() == 0);
  CHECK(planPath(t, {-2.5, 1.5, 0.0}, {0.0, 0.0, 0.0}, o, 1u).status == PlannedPath::Status::kInvalidStart);
  CHECK(planPath(t, {0.0, 0.0, 0.0}, {-2.5, 1.5, 0.0}, o, 1u).status == PlannedPath::Status::kInvalidGoal);
  // A robot boxed in by unknown ground: the tree stops on its iteration cap with fewer nodes.
  ElevationMap island;
  island.addGroundDisc(0.0, 0.0, 0.0, 0.8);
  island.addGroundDisc(4.0, 0.0, 0.0, 0.8);
  island.recenter(0.0, 0.0);
  const TraversabilityMap ti(island);
  PlannerOptions capped;
  capped.candidate_max_iterations = 2000;
  const auto small = growCandidates(ti, {0.0, 0.0, 0.0}, capped, 1u);
  CHECK(small.status == ScanCandidates::Status::kIncomplete);
  CHECK(small.size() < 150);
  for (const auto& p : small.poses) CHECK(std::hypot(p.x, p.y) < 0.5);
  capped.path_iterations = 300;
  CHECK(planPath(ti, {0.0, 0.0, 0.0}, {4.0, 0.0, 0.0}, capped, 1u).status == PlannedPath::Status::kNotFound);
  CHECK_THROWS_AS(growCandidates(t, {kNaN, 0.0, 0.0}, o, 1u), InputError);
  PlannerOptions bad;
  bad.motion_resolution = 0.0;
  CHECK_THROWS_AS(planPath(t, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, bad, 1u), InputError);
}

TEST_CASE("same seed, same candidates and paths: run to run, 1 and 2 threads, missions in sequence",
          "[determinism]") {
  const Pose2 robot{0.2, -0.1, 1.0};
  const PlannerOptions o;
  struct Result {
    ScanCandidates candidates;
    PlannedPath path;
  };
  const auto mission = [&](std::uint64_t seed, int threads) {
    const auto& t = courseTraversability(threads);
    Result r;
    r.candidates = growCandidates(t, robot, o, deriveSeed(seed, 0, 0));
    const std::size_t goal = r.candidates.size() - 1;
    const auto hint = r.candidates.branch(goal);
    r.path = planPath(t, robot, r.candidates.poses[goal], o, deriveSeed(seed, 0, 1), &hint);
    return r;
  };
  const Result a = mission(42, 1);
  const Result other = mission(43, 1);  // another mission in between draws from its own streams
  const Result b = mission(42, 1);
  const Result c = mission(42, 2);
  REQUIRE(a.candidates.size() == 150);
  REQUIRE(a.path.status == PlannedPath::Status::kFound);
  for (const Result* r : {&b, &c}) {
    CHECK(samePoses(a.candidates.poses, r->candidates.poses));
    CHECK(a.candidates.parent == r->candidates.parent);
    CHECK(samePoses(a.path.states, r->path.states));
    CHECK(a.path.length == r->path.length);
  }
  CHECK_FALSE(samePoses(a.candidates.poses, other.candidates.poses));  // the seed matters
  CHECK(deriveSeed(42, 0, 0) != deriveSeed(42, 0, 1));
  CHECK(deriveSeed(42, 0, 0) != deriveSeed(42, 1, 0));
}

TEST_CASE("a heading of exactly +pi is a valid start and goal of both planners", "[unit]") {
  // A robot facing -x has the heading atan2(0, -1) = +pi, which is where OMPL's SO(2) interval [-pi, pi)
  // ends: handed to OMPL as +pi, the state fails its bounds test and the RRT has no start.
  constexpr double kPi = 3.14159265358979323846;
  const auto& t = courseTraversability();
  const Pose2 west{0.0, 0.0, kPi};
  REQUIRE(t.isPoseValid(west.x, west.y));
  const PlannerOptions o;
  const auto c = growCandidates(t, west, o, 3u);
  CHECK(c.status == ScanCandidates::Status::kComplete);
  REQUIRE(c.size() == 150);
  CHECK(c.root.yaw == kPi);  // the root is the robot's pose as given
  // The same heading written as -pi, or a whole number of turns away, gives the same tree.
  for (const double yaw : {-kPi, 3.0 * kPi, -5.0 * kPi}) {
    INFO("yaw " << yaw);
    const auto same = growCandidates(t, {west.x, west.y, yaw}, o, 3u);
    CHECK(samePoses(c.poses, same.poses));
    CHECK(c.parent == same.parent);
  }
  for (const auto& p : c.poses) CHECK((p.yaw >= -kPi && p.yaw < kPi));
  // RRT* alone (no hint) from and to a heading of +pi.
  const Pose2 goal{0.5, 4.0, kPi};
  REQUIRE(t.isPoseValid(goal.x, goal.y));
  const auto path = planPath(t, west, goal, o, 4u);
  REQUIRE(path.status == PlannedPath::Status::kFound);
  CHECK_FALSE(path.from_hint);
  REQUIRE(path.states.size() >= 2);
  CHECK(path.states.front().x == west.x);
  CHECK(path.states.front().y == west.y);
  CHECK(path.states.back().x == goal.x);
  CHECK(path.states.back().y == goal.y);
  CHECK(path.length >= std::hypot(goal.x - west.x, goal.y - west.y) - 1e-9);
  CHECK(isMotionValid(t, west, {0.5, 0.0, kPi}, o));
}
