// The NBV decision (Eqs. 1, 8–10) against hand-computed values, and the cut-off nearest-point search
// of the position cost against a brute-force scan.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "vantage/kernels/error.hpp"
#include "vantage/planners/nbv_selector.hpp"

using namespace vantage;
using namespace vantage::planners;

TEST_CASE("cut-off horizontal nearest distance equals a brute-force scan", "[property]") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  PointCloud pts;
  for (int k = 0; k < 500; ++k)
    pts.emplace_back(static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(u(rng)));
  const auto near = HorizontalNearest::fromPoints(pts, 1.0);
  CHECK(near.size() == 500);
  int finite = 0;
  for (int q = 0; q < 2000; ++q) {
    const double x = 1.3 * u(rng), y = 1.3 * u(rng);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& p : pts) best = std::min(best, std::hypot(p.x() - x, p.y() - y));
    const double expected = best < 1.0 ? best : std::numeric_limits<double>::infinity();
    const double got = near.distance(x, y);
    if (std::isinf(expected)) {
      REQUIRE(std::isinf(got));
    } else {
      REQUIRE(got == Approx(expected).epsilon(1e-12));
      ++finite;
    }
  }
  CHECK(finite > 1000);
  CHECK(std::isinf(HorizontalNearest({}, 2.0).distance(0.0, 0.0)));
  CHECK_THROWS_AS(HorizontalNearest({}, 0.0), InputError);
}

TEST_CASE("NBV decision: costs, utilities, choice and termination by hand", "[unit]") {
  NbvSelector selector(CostOptions{}, TerminationRule{0.0, 0.1});
  const Pose2 robot{0.0, 0.0, 0.0};  // facing +x
  const std::vector<Pose2> visited{{0.0, 0.0, 0.0}};
  const PointCloud occupied{{3.0f, 0.5f, 1.0f}};  // one object voxel
  const std::vector<Pose2> candidates{
      {1.0, 0.0, 0.0},   // d_visited 1 -> f 0.5; d_object 2.06 -> 0. P 0.5, ahead
      {3.0, 0.0, 0.0},   // d_visited 3 -> 0; d_object 0.5 -> 0.5. P 0.5, ahead
      {-3.0, 0.0, 0.0},  // P 0, behind -> T 0.3
      {4.0, 4.0, 0.0},   // P 0, ahead
  };
  const std::vector<double> gains{100.0, 100.0, 100.0, 60.0};
  const auto d = selector.decide(candidates, gains, robot, visited, occupied);
  REQUIRE(d.utilities.size() == 4);
  CHECK(d.position_costs[0] == Approx(0.5));
  CHECK(d.position_costs[1] == Approx(0.5));
  CHECK(d.position_costs[2] == 0.0);
  CHECK(d.position_costs[3] == 0.0);
  CHECK(d.traversal_costs == std::vector<double>{0.0, 0.0, 0.3, 0.0});
  CHECK(d.utilities[0] == Approx(50.0));
  CHECK(d.utilities[1] == Approx(50.0));
  CHECK(d.utilities[2] == Approx(70.0));
  CHECK(d.utilities[3] == Approx(60.0));
  REQUIRE(d.best == 2u);
  CHECK(d.best_utility == Approx(70.0));
  CHECK_FALSE(d.terminate);
  CHECK(*selector.firstBestUtility() == Approx(70.0));

  // Second decision through the gain interface: U_best 6.5 < 0.1 * 70 -> the relative rule ends the mission;
  // candidates 0 and 1 tie at 6.5, the lower index wins.
  const GainFunction gain = [](const std::vector<Pose2>& poses) {
    return std::vector<double>(poses.size(), 6.5);
  };
  const std::vector<Pose2> far{{5.0, 1.0, 0.0}, {5.0, -1.0, 0.0}};
  const auto d2 = selector.decide(far, gain, robot, visited, occupied);
  REQUIRE(d2.best == 0u);
  CHECK(d2.utilities[0] == d2.utilities[1]);
  CHECK(d2.best_utility == Approx(6.5));
  CHECK(d2.terminate);
  CHECK(*selector.firstBestUtility() == Approx(70.0));  // the reference stays the first decision's

  // An unreachable candidate has T = 1 and utility 0; no candidate at all ends the mission.
  const std::vector<bool> reachable{false, true};
  const auto d3 = selector.decide(far, std::vector<double>{10.0, 8.0}, robot, visited, occupied, &reachable);
  CHECK(d3.utilities[0] == 0.0);
  CHECK(d3.best == 1u);
  const auto d4 = selector.decide({}, std::vector<double>{}, robot, visited, occupied);
  CHECK_FALSE(d4.best.has_value());
  CHECK(d4.terminate);
  CHECK_THROWS_AS(selector.decide(far, std::vector<double>{1.0}, robot, visited, occupied), InputError);
}

TEST_CASE("NBV decision: candidates from turn_free_from on are not charged for lying behind", "[unit]") {
  NbvSelector selector;
  const Pose2 robot{0.0, 0.0, 0.0};  // facing +x
  // Two RRT candidates (one behind), then two goals (one behind): only the RRT's is charged.
  const std::vector<Pose2> poses{{3.0, 0.0, 0.0}, {-3.0, 0.0, 0.0}, {9.0, 0.0, 0.0}, {-9.0, 0.0, 0.0}};
  const std::vector<double> gains{10.0, 10.0, 10.0, 12.0};
  const auto charged = selector.decide(poses, gains, robot, {}, {});
  CHECK(charged.traversal_costs == std::vector<double>{0.0, 0.3, 0.0, 0.3});
  CHECK(charged.best == 0u);  // 12 x 0.7 < 10, and 0 and 2 tie
  const auto free = selector.decide(poses, gains, robot, {}, {}, nullptr, 2);
  CHECK(free.traversal_costs == std::vector<double>{0.0, 0.3, 0.0, 0.0});
  CHECK(free.utilities[3] == Approx(12.0));
  CHECK(free.best == 3u);
  // Unreachable stays charged whatever the index.
  const std::vector<bool> reachable{true, true, true, false};
  CHECK(selector.decide(poses, gains, robot, {}, {}, &reachable, 2).utilities[3] == 0.0);
}

TEST_CASE("absolute termination and the default thresholds of Eq. 8", "[unit]") {
  NbvSelector selector(CostOptions{}, TerminationRule{5.0, 0.0});
  const Pose2 robot{0.0, 0.0, 0.0};
  const std::vector<Pose2> c{{1.5, 0.0, 0.0}};
  // d_visited 1.5 with the 2 m threshold -> 0.25; d_object 0.25 with the 1 m threshold -> 0.75.
  const auto d =
      selector.decide(c, std::vector<double>{8.0}, robot, {robot}, PointCloud{{1.5f, 0.25f, 0.0f}});
  CHECK(d.position_costs[0] == Approx(0.75));
  CHECK(d.utilities[0] == Approx(2.0));
  CHECK(d.terminate);  // 2 < 5
}
