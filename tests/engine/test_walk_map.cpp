// The walk map of goals.geodesic: walks round what the traversability windows have shown to be
// blocked, through ground never seen, remembered beyond the window.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "vantage/engine/walk_map.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/planners/elevation_map.hpp"
#include "vantage/planners/traversability.hpp"

using vantage::WalkMap;

namespace {

/// A 4 m traversability window centred on (cx, 0) over flat ground, with a wall (1.5 m tall) along
/// x = wall_x for y in [y0, y1] when y1 > y0.
vantage::planners::TraversabilityMap window(double cx, double wall_x, double y0, double y1) {
  vantage::planners::ElevationMapOptions eo;
  eo.length = 4.0;
  vantage::planners::ElevationMap elevation(eo);
  vantage::PointCloud points;
  for (double x = cx - 2.0 + 0.025; x < cx + 2.0; x += 0.05)
    for (double y = -2.0 + 0.025; y < 2.0; y += 0.05) {
      const bool wall = y1 > y0 && std::abs(x - wall_x) < 0.15 && y >= y0 && y <= y1;
      for (int k = 0; k < 2; ++k) points.emplace_back(x, y, wall ? 1.5 : 0.0);
    }
  elevation.insert(points);
  elevation.recenter(cx, 0.0);
  return vantage::planners::TraversabilityMap(elevation);
}

}  // namespace

TEST_CASE("walk map: over unseen ground a walk is the 8-connected grid's", "[unit]") {
  const WalkMap walk({-5.0, -5.0}, {5.0, 5.0}, 0.25);
  CHECK(walk.nx() == 40);
  CHECK(walk.ny() == 40);
  const auto field = walk.distancesFrom({-4.0, 0.1});
  CHECK(walk.distanceIn(field, {-4.0, 0.1}) == Approx(0.0).margin(1e-12));
  CHECK(walk.distanceIn(field, {4.0, 0.1}) == Approx(8.0));  // along a row
  // A diagonal and a row: 3 m along x, 3 m along y: 3 sqrt 2 on the grid (the straight line's length).
  CHECK(walk.distanceIn(field, {-1.0, 3.1}) == Approx(3.0 * std::sqrt(2.0)));
  // Beyond the grid: to its nearest edge cell (9 m on), plus the straight line from there (4 m).
  CHECK(walk.distanceIn(field, {9.0, 0.1}) == Approx(9.0 + 4.0).margin(0.3));
  // Symmetric where no cell is blocked.
  const auto back = walk.distancesFrom({-1.0, 3.1});
  CHECK(walk.distanceIn(back, {-4.0, 0.1}) == Approx(walk.distanceIn(field, {-1.0, 3.1})));
}

TEST_CASE("walk map: a seen wall is walked round, and a closed one walls the goal in", "[unit]") {
  WalkMap walk({-6.0, -6.0}, {6.0, 6.0}, 0.25);
  const double straight = 2.0;  // from (-1, 0) to (1, 0)
  CHECK(walk.distanceIn(walk.distancesFrom({-1.0, 0.0}), {1.0, 0.0}) == Approx(straight));
  // A window centred on the origin shows a wall along x = 0 for y in [-1, 1]: the walk goes round its
  // end, longer than the straight line, shorter than the window.
  walk.update(window(0.0, 0.0, -1.0, 1.0));
  int blocked = 0, free = 0, unknown = 0;
  for (int j = 0; j < walk.ny(); ++j)
    for (int i = 0; i < walk.nx(); ++i) {
      const auto s = walk.state(i, j);
      blocked += s == WalkMap::State::kBlocked;
      free += s == WalkMap::State::kFree;
      unknown += s == WalkMap::State::kUnknown;
    }
  CHECK(blocked > 8);                                     // the wall's 2 m, at 0.25 m cells
  CHECK(free > 100);                                      // the open ground round it
  CHECK(unknown > 1000);                                  // beyond the 4 m window: never seen
  CHECK(walk.state(24, 24) == WalkMap::State::kBlocked);  // the cell of (0.1, 0.1): the wall
  CHECK(walk.state(4, 24) == WalkMap::State::kUnknown);   // (-4.9, 0.1): beyond the window
  const double round = walk.distanceIn(walk.distancesFrom({-1.0, 0.0}), {1.0, 0.0});
  CHECK(round > straight + 1.0);
  CHECK(round < 8.0);
  CHECK(walk.distanceIn(walk.distancesFrom({1.0, 0.0}), {-1.0, 0.0}) == Approx(round));

  // The same wall, 4 m long (y in [-2, 2], the window's whole height): the walk leaves the window
  // through ground never seen, which counts as walkable.
  WalkMap open({-6.0, -6.0}, {6.0, 6.0}, 0.25);
  open.update(window(0.0, 0.0, -2.0, 2.0));
  const double beyond = open.distanceIn(open.distancesFrom({-1.0, 0.0}), {1.0, 0.0});
  CHECK(beyond > round);
  CHECK(beyond < WalkMap::kUnreachable);

  // Walls the robot has seen all round a goal: unreachable. Three windows of walls at x = -2 and
  // x = 2 across the whole grid's height are emulated by a grid no taller than the wall.
  WalkMap closed({-3.0, -1.5}, {3.0, 1.5}, 0.25);
  closed.update(window(0.0, 2.0, -2.0, 2.0));  // a wall at x = 2 across the grid, seen whole
  CHECK(closed.distanceIn(closed.distancesFrom({0.0, 0.0}), {2.75, 0.0}) == WalkMap::kUnreachable);
  CHECK(closed.distanceIn(closed.distancesFrom({0.0, 0.0}), {-2.75, 0.0}) < WalkMap::kUnreachable);
}

TEST_CASE("walk map: what a window shows stays when the window moves on, and a new look overwrites it",
          "[unit]") {
  WalkMap walk({-10.0, -3.0}, {10.0, 3.0}, 0.25);
  walk.update(window(0.0, 0.0, -1.0, 1.0));
  const auto states = walk.states();
  // The window moves 6 m east, over flat ground: the wall at x = 0 lies outside it and is kept.
  walk.update(window(6.0, 100.0, 0.0, 0.0));
  CHECK(walk.state(40, 12) == WalkMap::State::kBlocked);  // (0.1, 0.1)
  CHECK(walk.state(64, 12) == WalkMap::State::kFree);     // (6.1, 0.1)
  // Back at the origin, and the wall is gone (the map of the same place, seen again): free.
  walk.update(window(0.0, 100.0, 0.0, 0.0));
  CHECK(walk.state(40, 12) == WalkMap::State::kFree);
  // restore() takes states back, and refuses what is not a state of this grid.
  walk.restore(states);
  CHECK(walk.states() == states);
  CHECK(walk.state(40, 12) == WalkMap::State::kBlocked);
  CHECK_THROWS_AS(walk.restore(std::vector<std::uint8_t>(3, 0)), vantage::InputError);
  auto bad = states;
  bad[0] = 7;
  CHECK_THROWS_AS(walk.restore(bad), vantage::InputError);
}

TEST_CASE("walk map: bad regions and cells are refused", "[unit]") {
  CHECK_THROWS_AS(WalkMap({0.0, 0.0}, {0.0, 1.0}, 0.25), vantage::InputError);
  CHECK_THROWS_AS(WalkMap({0.0, 0.0}, {1.0, 1.0}, 0.0), vantage::InputError);
  CHECK_THROWS_AS(WalkMap({0.0, 0.0}, {1.0, std::nan("")}, 0.25), vantage::InputError);
  CHECK_THROWS_AS(WalkMap({0.0, 0.0}, {1e6, 1e6}, 0.01), vantage::InputError);
  CHECK(WalkMap().empty());
  CHECK(WalkMap().distanceIn({}, {0.0, 0.0}) == WalkMap::kUnreachable);
}
