// Costs, utility, tie-break and termination (Eqs. 1, 8–10) against hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "vantage/planners/costs.hpp"

using namespace vantage::planners;
using vantage::Pose2;

TEST_CASE("proximity falloff f(d; d_thres) of Eq. 8", "[unit]") {
  CHECK(proximityFalloff(0.0, 2.0) == 1.0);
  CHECK(proximityFalloff(0.5, 2.0) == 0.75);
  CHECK(proximityFalloff(2.0, 2.0) == 0.0);
  CHECK(proximityFalloff(2.5, 2.0) == 0.0);
  CHECK(proximityFalloff(std::numeric_limits<double>::infinity(), 2.0) == 0.0);
  CHECK(proximityFalloff(-1.0, 2.0) == 0.0);
  CHECK(proximityFalloff(std::nan(""), 2.0) == 0.0);
}

TEST_CASE("position cost is the larger of the visited and object terms", "[unit]") {
  const CostOptions o;                                // 2.0 m visited, 1.0 m object
  CHECK(positionCost(1.0, 0.8, o) == Approx(0.5));    // max(0.5, 0.2)
  CHECK(positionCost(1.8, 0.25, o) == Approx(0.75));  // max(0.1, 0.75)
  CHECK(positionCost(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), o) ==
        0.0);
}

TEST_CASE("behind-the-robot test and traversal cost of Eq. 9", "[unit]") {
  const Pose2 robot{0.0, 0.0, 0.0};
  CHECK_FALSE(isBehind(robot, {1.0, 0.0, 0.0}));
  CHECK_FALSE(isBehind(robot, {1.0, 0.99, 0.0}));  // 44.7 deg
  CHECK(isBehind(robot, {-1.0, 0.1, 0.0}));        // ~174 deg
  CHECK(isBehind(robot, {-0.01, 1.0, 0.0}));       // just past 90 deg
  CHECK_FALSE(isBehind(robot, {0.0, 0.0, 0.0}));   // no bearing
  const Pose2 facing_west{0.0, 0.0, M_PI};
  CHECK_FALSE(isBehind(facing_west, {-1.0, -0.1, 0.0}));  // heading wraps around +-pi
  CHECK(isBehind(facing_west, {1.0, 0.0, 0.0}));
  CHECK(traversalCost(true, false) == 0.0);
  CHECK(traversalCost(true, true) == Approx(0.3));
  CHECK(traversalCost(false, false) == 1.0);
  CHECK(traversalCost(false, true) == 1.0);
}

TEST_CASE("utility of Eq. 1 and the lower-index tie-break", "[unit]") {
  CHECK(utility(100.0, 0.25, 0.3) == Approx(100.0 * 0.75 * 0.7));
  CHECK(utility(5.0, 1.0, 0.0) == 0.0);
  CHECK(bestCandidate({}) == std::nullopt);
  CHECK(bestCandidate({1.0, 3.0, 2.0}) == 1u);
  CHECK(bestCandidate({3.0, 1.0, 3.0}) == 0u);  // tie -> lower index
  CHECK(bestCandidate({std::nan(""), 0.5, 0.5}) == 1u);
  CHECK(bestCandidate({std::nan("")}) == std::nullopt);
}

TEST_CASE("termination rule in absolute and relative form (Eq. 10)", "[unit]") {
  TerminationRule absolute{10.0, 0.0};
  CHECK(absolute.shouldStop(9.99, 1000.0));
  CHECK_FALSE(absolute.shouldStop(10.0, 1000.0));
  TerminationRule relative{0.0, 0.05};
  CHECK(relative.shouldStop(49.0, 1000.0));
  CHECK_FALSE(relative.shouldStop(51.0, 1000.0));
  TerminationRule none{};
  CHECK_FALSE(none.shouldStop(0.0, 1000.0));
}
