// Elevation map and traversability on synthetic terrains whose answers are known (issue: flat ground,
// 20° and 35° ramps, a 0.25 m kerb, a stairwell hole, an open deck edge, a thin stanchion, unknown
// cells, overhangs), and the footprint test against its brute-force reference.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>

#include "planners/terrain_fixtures.hpp"
#include "vantage/kernels/error.hpp"

using namespace vantage;
using namespace vantage::planners;
using vantage::test::buildMap;
using vantage::test::kDeg;
using vantage::test::kNaN;
using vantage::test::sampleTerrain;

namespace {
/// Fraction of the window cells within `r` of (x, y) that are safe.
double safeFraction(const TraversabilityMap& t, double x, double y, double r) {
  int n = 0, safe = 0;
  for (double dy = -r; dy <= r; dy += 0.05)
    for (double dx = -r; dx <= r; dx += 0.05) {
      if (dx * dx + dy * dy > r * r) continue;
      ++n;
      safe += t.safeAt(x + dx, y + dy) ? 1 : 0;
    }
  return n ? static_cast<double>(safe) / n : 0.0;
}
/// Mean slope of the cells within `r` of (x, y), rad.
double meanSlope(const TraversabilityMap& t, double x, double y, double r) {
  double sum = 0.0;
  int n = 0;
  for (double dy = -r; dy <= r; dy += 0.05)
    for (double dx = -r; dx <= r; dx += 0.05) {
      int i = 0, j = 0;
      if (dx * dx + dy * dy > r * r || !t.cellOf(x + dx, y + dy, i, j)) continue;
      sum += t.slope(i, j);
      ++n;
    }
  return sum / n;
}
}  // namespace

TEST_CASE("elevation map: max-below-clearance height rule, unknown cells, re-centring keeps data", "[unit]") {
  ElevationMap map;
  CHECK_FALSE(map.height(0.0, 0.0).has_value());
  CHECK(map.knownCells() == 0);
  CHECK(map.size() == 240);  // 12 m / 0.05 m
  PointCloud cloud;
  // One column at (0.02, 0.02): ground points, a kerb-like top at 0.25, an overhang at 1.5 m.
  for (float z : {0.0f, 0.01f, 0.25f, 0.24f, 1.5f, 1.52f}) cloud.emplace_back(0.02f, 0.02f, z);
  // A single stray return below the ground does not become the floor of its column.
  for (float z : {-1.0f, 0.10f, 0.11f}) cloud.emplace_back(1.02f, 0.02f, z);
  map.insert(cloud);
  map.recenter(0.0, 0.0);
  REQUIRE(map.height(0.02, 0.02).has_value());
  CHECK(*map.height(0.02, 0.02) ==
        Approx(0.25f));  // top of the kerb; 1.5 m is an overhang above 0.9 m clearance
  CHECK(*map.height(1.02, 0.02) == Approx(0.11f));
  CHECK_FALSE(map.height(0.07, 0.02).has_value());  // neighbour column: no data
  int i = 0, j = 0;
  REQUIRE(map.cellOf(0.02, 0.02, i, j));
  CHECK(map.windowHeight(i, j) == Approx(0.25f));
  CHECK(std::isnan(map.windowHeight(i + 1, j)));
  CHECK(map.knownCells() == 2);
  // Walk away (the column leaves the window) and come back: nothing is lost.
  map.recenter(50.0, 50.0);
  CHECK_FALSE(map.cellOf(0.02, 0.02, i, j));
  CHECK(map.knownCells() == 0);
  CHECK(*map.height(0.02, 0.02) == Approx(0.25f));  // the store is world-fixed
  map.recenter(0.3, -0.2);
  REQUIRE(map.cellOf(0.02, 0.02, i, j));
  CHECK(map.windowHeight(i, j) == Approx(0.25f));
  // A later sweep lowering the floor re-evaluates the ceiling: only points up to floor + 0.9 m count.
  map.insert(PointCloud{{0.02f, 0.02f, -0.82f}, {0.02f, 0.02f, -0.83f}});
  CHECK(*map.height(0.02, 0.02) == Approx(0.01f));
  CHECK_THROWS_AS(ElevationMap(ElevationMapOptions{0.0}), InputError);
  CHECK_THROWS_AS(map.recenter(kNaN, 0.0), InputError);
}

TEST_CASE("elevation heights equal the height rule applied to all raw points of a column", "[property]") {
  // Random columns with ground, strays below it, walls, overhangs and skirts, inserted in random order:
  // the store's compression (bins, returns above the ceiling dropped) must not change any height.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointCloud cloud;
  for (int c = 0; c < 400; ++c) {
    const double x = (c % 20) * 0.05 + 0.025 + 3.0, y = (c / 20) * 0.05 + 0.025 - 2.0;
    const double ground = 0.5 * u(rng) - 0.25;
    const int kind = c % 5;
    const int n = 1 + static_cast<int>(u(rng) * 30);
    for (int k = 0; k < n; ++k) {
      double z = ground + 0.03 * (u(rng) - 0.5);
      if (kind == 1 && u(rng) < 0.5) z = ground + 4.0 * u(rng);        // wall
      if (kind == 2 && u(rng) < 0.3) z = ground + 1.2 + 0.5 * u(rng);  // overhang
      if (kind == 3 && u(rng) < 0.3) z = ground + 0.3 + 0.8 * u(rng);  // skirt / clutter
      if (kind == 4 && k == 0) z = ground - 1.0 - u(rng);              // a stray below ground
      cloud.emplace_back(static_cast<float>(x + 0.04 * (u(rng) - 0.5)),
                         static_cast<float>(y + 0.04 * (u(rng) - 0.5)), static_cast<float>(z));
    }
  }
  std::shuffle(cloud.begin(), cloud.end(), rng);
  ElevationMap map;
  map.insert(cloud);
  const ElevationMapOptions o;
  int checked = 0;
  for (int c = 0; c < 400; ++c) {
    const double x = (c % 20) * 0.05 + 0.025 + 3.0, y = (c / 20) * 0.05 + 0.025 - 2.0;
    // Reference: bins from every raw point of the column.
    std::map<int, std::array<double, 3>> bins;  // iz -> count, zmin, zmax
    for (const auto& p : cloud) {
      if (std::floor(p.x() / o.cell) != std::floor(x / o.cell) ||
          std::floor(p.y() / o.cell) != std::floor(y / o.cell))
        continue;
      const int iz = static_cast<int>(std::floor(static_cast<double>(p.z()) / o.bin_height));
      auto it = bins.find(iz);
      if (it == bins.end())
        bins[iz] = {1.0, p.z(), p.z()};
      else
        it->second = {it->second[0] + 1.0, std::min<double>(it->second[1], p.z()),
                      std::max<double>(it->second[2], p.z())};
    }
    REQUIRE(!bins.empty());
    auto floor = bins.begin();
    for (auto it = bins.begin(); it != bins.end(); ++it)
      if (it->second[0] >= o.min_floor_points) {
        floor = it;
        break;
      }
    double h = floor->second[2];
    for (auto it = std::next(floor); it != bins.end(); ++it)
      if (it->second[1] <= static_cast<float>(floor->second[1]) + o.clearance) h = std::max(h, it->second[2]);
    REQUIRE(map.height(x, y).has_value());
    CHECK(*map.height(x, y) == Approx(h).margin(1e-6));
    ++checked;
  }
  CHECK(checked == 400);
}

TEST_CASE("elevation map keeps only returns within max_distance of the sensor", "[unit]") {
  ElevationMapOptions o;
  o.max_distance = 5.0;
  ElevationMap map(o);
  vantage::Sweep sweep;
  sweep.origin = {1.0, 1.0, 0.7};
  sweep.points = {{1.0f, 5.9f, 0.0f}, {1.0f, 6.1f, 0.0f}, {5.0f, 4.0f, 2.0f}};
  map.insert(sweep);
  CHECK(map.pointCount() == 2);
  CHECK(map.height(1.0, 5.9).has_value());
  CHECK_FALSE(map.height(1.0, 6.1).has_value());
  CHECK(*map.height(5.0, 4.0) == Approx(2.0));  // 5 m away horizontally: kept, whatever its height
  CHECK_THROWS_AS(map.insert(sweep.points, Eigen::Vector3d(kNaN, 0.0, 0.0)), InputError);
}

TEST_CASE("traversability: flat noisy ground is safe everywhere inside the window", "[unit]") {
  const auto map = buildMap(sampleTerrain([](double, double) { return 0.0; }));
  const TraversabilityMap t(map);
  CHECK(safeFraction(t, 0.0, 0.0, 5.5) == 1.0);
  CHECK(t.isPoseValid(0.0, 0.0));
  CHECK(t.isPoseValid(5.0, -5.0));
  CHECK_FALSE(t.isPoseValid(5.8, 0.0));  // footprint leaves the 12 m window
  int i = 0, j = 0;
  REQUIRE(t.cellOf(1.0, 1.0, i, j));
  CHECK(meanSlope(t, 0.0, 0.0, 1.0) < 3.0 * kDeg);
  CHECK(t.slope(i, j) < 8.0 * kDeg);
  CHECK(t.roughness(i, j) < 0.025f);
  CHECK(t.step(i, j) == 0.0f);
  CHECK(t.traversability(i, j) > 0.7f);
}

TEST_CASE("traversability: a 20 degree ramp is safe, a 35 degree ramp is not", "[unit]") {
  for (const double deg : {20.0, 35.0}) {
    const double g = std::tan(deg * kDeg);
    const auto map = buildMap(sampleTerrain([g](double x, double) { return g * x; }));
    const TraversabilityMap t(map);
    int i = 0, j = 0;
    REQUIRE(t.cellOf(0.5, 0.5, i, j));
    CHECK(meanSlope(t, 0.0, 0.0, 1.0) == Approx(deg * kDeg).margin(1.0 * kDeg));
    if (deg < 30.0) {
      CHECK(safeFraction(t, 0.0, 0.0, 5.0) == 1.0);
      CHECK(t.isPoseValid(0.0, 0.0));
    } else {
      CHECK(safeFraction(t, 0.0, 0.0, 5.0) == 0.0);
      CHECK_FALSE(t.isPoseValid(0.0, 0.0));
      // The mean alone would call it safe: only the slope limit makes it unsafe (see TraversabilityOptions).
      CHECK(t.traversability(i, j) > 0.5f);
    }
  }
}

TEST_CASE("traversability: a 0.25 m kerb is unsafe at its edge and safe a footprint away", "[unit]") {
  const auto map = buildMap(sampleTerrain([](double x, double) { return x > 1.0 ? 0.25 : 0.0; }));
  const TraversabilityMap t(map);
  CHECK(*map.height(1.02, 0.0) == Approx(0.25).margin(0.031));  // the top of the kerb is seen
  CHECK_FALSE(t.safeAt(0.98, 0.0));
  CHECK_FALSE(t.safeAt(1.02, 0.0));
  int i = 0, j = 0;
  REQUIRE(t.cellOf(1.02, 0.0, i, j));
  CHECK(t.step(i, j) > 0.2f);
  for (const double x : {0.6, 1.0, 1.4}) CHECK_FALSE(t.isPoseValid(x, 0.0));
  CHECK(t.isPoseValid(1.0 - 0.45 - 0.2, 0.0));  // a footprint (0.45 m) plus the filter windows away
  CHECK(t.isPoseValid(1.0 + 0.45 + 0.2, 0.0));
}

TEST_CASE("traversability: a stairwell hole is unknown and not traversable", "[unit]") {
  // A 1 m × 2 m hole in the deck, nothing seen inside it.
  const auto map = buildMap(sampleTerrain(
      [](double x, double y) { return (std::abs(x - 2.0) < 0.5 && std::abs(y) < 1.0) ? kNaN : 0.0; }));
  const TraversabilityMap t(map);
  int i = 0, j = 0;
  REQUIRE(t.cellOf(2.0, 0.0, i, j));
  CHECK(std::isnan(t.traversability(i, j)));
  CHECK_FALSE(t.safe(i, j));
  CHECK_FALSE(map.height(2.0, 0.0).has_value());
  for (const double x : {1.2, 2.0, 2.8}) CHECK_FALSE(t.isPoseValid(x, 0.0));
  CHECK(t.isPoseValid(2.0 - 0.5 - 0.5, 0.0));
  CHECK(t.isPoseValid(2.0, 1.0 + 0.5));
  // The same hole seen to its bottom 3 m below: a drop, unsafe at the rim.
  const auto deep = buildMap(sampleTerrain(
      [](double x, double y) { return (std::abs(x - 2.0) < 0.5 && std::abs(y) < 1.0) ? -3.0 : 0.0; }));
  const TraversabilityMap td(deep);
  CHECK_FALSE(td.safeAt(1.52, 0.0));
  CHECK_FALSE(td.safeAt(1.47, 0.0));
  CHECK_FALSE(td.isPoseValid(1.3, 0.0));
  CHECK(td.isPoseValid(0.9, 0.0));
}

TEST_CASE("traversability: an open deck edge cannot be approached closer than the footprint", "[unit]") {
  // Deck at 2 m for x < 3, nothing beyond (unknown) ...
  const auto open = buildMap(sampleTerrain([](double x, double) { return x < 3.0 ? 2.0 : kNaN; }));
  const TraversabilityMap t(open);
  CHECK_FALSE(t.safeAt(3.2, 0.0));
  CHECK_FALSE(t.isPoseValid(2.8, 0.0));
  CHECK(t.isPoseValid(3.0 - 0.45 - 0.15, 0.0));
  // ... or the ground 2 m below seen beyond it: the edge cells are a step.
  const auto seen = buildMap(sampleTerrain([](double x, double) { return x < 3.0 ? 2.0 : 0.0; }));
  const TraversabilityMap ts(seen);
  CHECK_FALSE(ts.safeAt(2.98, 0.0));
  CHECK_FALSE(ts.safeAt(3.02, 0.0));
  CHECK_FALSE(ts.isPoseValid(2.8, 0.0));
  CHECK(ts.isPoseValid(3.0 - 0.45 - 0.2, 0.0));
}

TEST_CASE("traversability: a thin 5 cm stanchion blocks the poses around it", "[unit]") {
  auto cloud = sampleTerrain([](double, double) { return 0.0; });
  vantage::test::addPost(cloud, 2.0, 1.0, 0.05, 0.0, 1.1);
  const auto map = buildMap(cloud);
  const TraversabilityMap t(map);
  REQUIRE(map.height(2.0, 1.0).has_value());
  CHECK(*map.height(2.0, 1.0) > 0.85);  // the post, up to the clearance
  CHECK_FALSE(t.safeAt(2.0, 1.0));
  CHECK_FALSE(t.safeAt(2.07, 1.0));
  CHECK_FALSE(t.isPoseValid(2.0, 1.0));
  CHECK_FALSE(t.isPoseValid(2.4, 1.0));
  CHECK(t.isPoseValid(2.0 + 0.45 + 0.2, 1.0));
  CHECK(t.isPoseValid(2.0, 1.0 - 0.45 - 0.2));
}

TEST_CASE("traversability: overhangs above the clearance are walked under, a low skirt is not", "[unit]") {
  auto cloud = sampleTerrain([](double, double) { return 0.0; });
  vantage::test::addSlab(cloud, 1.0, 3.0, -1.0, 1.0, 1.5);    // fuselage underside at 1.5 m
  vantage::test::addSlab(cloud, -3.0, -1.0, -1.0, 1.0, 0.5);  // skirt at 0.5 m
  const auto map = buildMap(cloud);
  const TraversabilityMap t(map);
  CHECK(*map.height(2.0, 0.0) < 0.05);
  CHECK(t.isPoseValid(2.0, 0.0));
  CHECK(*map.height(-2.0, 0.0) == Approx(0.5).margin(1e-6));
  CHECK_FALSE(t.safeAt(-1.0, 0.0));  // the skirt's edge is a 0.5 m step
}

TEST_CASE("elevation map fills pinholes up to max_gap from their rim and nothing larger", "[unit]") {
  // Ground at 0.1 m with a 0.15 m pinhole at (1, 1), a 0.5 m hole at (-2, 0) and a step under a pinhole.
  const auto cloud = sampleTerrain(
      [](double x, double y) {
        if (std::abs(x - 1.0) < 0.075 && std::abs(y - 1.0) < 0.075) return kNaN;
        if (std::abs(x + 2.0) < 0.25 && std::abs(y) < 0.25) return kNaN;
        return 0.1;
      },
      6.5, 4, 0.0);
  const auto map = buildMap(cloud);
  int i = 0, j = 0;
  REQUIRE(map.cellOf(1.0, 1.0, i, j));
  CHECK(map.windowFilled(i, j));
  CHECK(map.windowHeight(i, j) == Approx(0.1f));
  CHECK_FALSE(map.height(1.0, 1.0).has_value());  // the store itself has no data there
  REQUIRE(map.cellOf(-2.0, 0.0, i, j));
  CHECK_FALSE(map.windowFilled(i, j));
  CHECK(std::isnan(map.windowHeight(i, j)));
  const TraversabilityMap t(map);
  CHECK(t.isPoseValid(1.0, 1.0));
  CHECK_FALSE(t.isPoseValid(-2.0, 0.0));
  ElevationMapOptions none;
  none.max_gap = 0.0;
  ElevationMap raw(none);
  raw.insert(cloud);
  raw.recenter(0.0, 0.0);
  REQUIRE(raw.cellOf(1.0, 1.0, i, j));
  CHECK(std::isnan(raw.windowHeight(i, j)));
  CHECK_FALSE(TraversabilityMap(raw).isPoseValid(1.0, 1.0));
}

TEST_CASE("traversability: unknown cells are never traversable", "[unit]") {
  ElevationMap empty;
  const TraversabilityMap t(empty);
  CHECK(t.safeCells() == 0);
  CHECK_FALSE(t.isPoseValid(0.0, 0.0));
  // One known patch too small for a plane fit is unknown as well.
  ElevationMap lone;
  lone.insert(PointCloud{{0.02f, 0.02f, 0.0f}, {0.07f, 0.02f, 0.0f}});
  lone.recenter(0.0, 0.0);
  const TraversabilityMap tl(lone);
  CHECK(tl.safeCells() == 0);
  int i = 0, j = 0;
  REQUIRE(tl.cellOf(0.02, 0.02, i, j));
  CHECK(std::isnan(tl.traversability(i, j)));
  // A ground disc (the robot's own stance) makes the ground under the robot known and safe.
  ElevationMap stance;
  stance.addGroundDisc(0.0, 0.0, 0.0, 0.7);
  stance.recenter(0.0, 0.0);
  const TraversabilityMap ts(stance);
  CHECK(ts.isPoseValid(0.0, 0.0));
  CHECK_FALSE(ts.isPoseValid(0.3, 0.0));
  CHECK_THROWS_AS(TraversabilityMap(stance, TraversabilityOptions{-1.0}), InputError);
}

TEST_CASE("footprint test by row prefix sums equals the cell-by-cell reference", "[property]") {
  auto cloud = sampleTerrain([](double x, double y) {
    if (std::abs(x + 2.0) < 0.4 && std::abs(y - 1.0) < 0.8) return kNaN;
    return x > 1.0 ? 0.25 : 0.0;
  });
  vantage::test::addPost(cloud, -1.0, -2.0, 0.05, 0.0, 1.0);
  const auto map = buildMap(cloud, 0.013, -0.021);
  for (const double radius : {0.0, 0.02, 0.45, 0.61}) {
    TraversabilityOptions o;
    o.footprint_radius = radius;
    const TraversabilityMap t(map, o);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-6.5, 6.5);
    int valid = 0;
    for (int k = 0; k < 4000; ++k) {
      const double x = u(rng), y = u(rng);
      const bool fast = t.isPoseValid(x, y);
      REQUIRE(fast == t.isPoseValidBruteForce(x, y));
      valid += fast ? 1 : 0;
    }
    CHECK(valid > 1000);  // both outcomes are exercised
    CHECK(valid < 3900);
  }
}

namespace {
// Window cells whose heights differ between two elevation maps (NaN equals NaN).
int windowDifferences(const ElevationMap& a, const ElevationMap& b) {
  int differ = 0;
  for (std::size_t k = 0; k < a.windowHeights().size(); ++k) {
    const float ha = a.windowHeights()[k], hb = b.windowHeights()[k];
    differ += (std::isnan(ha) && std::isnan(hb)) || ha == hb ? 0 : 1;
  }
  return differ;
}
}  // namespace

TEST_CASE("elevation store is identical for 1 and 2 insert threads", "[determinism]") {
  auto cloud =
      sampleTerrain([](double x, double y) { return 0.2 * std::sin(x) + (y > 2.0 ? 0.25 : 0.0); }, 9.0, 2);
  vantage::test::addPost(cloud, 2.0, 1.0, 0.05, 0.0, 3.0);
  vantage::test::addSlab(cloud, -3.0, -1.0, -2.0, 0.0, 1.4);
  std::shuffle(cloud.begin(), cloud.end(), std::mt19937(4));
  REQUIRE(cloud.size() > 65536);  // large enough for the parallel path
  ElevationMapOptions one, two;
  one.threads = 1;
  two.threads = 2;
  ElevationMap a(one), b(two);
  a.insert(cloud, Eigen::Vector3d(0.5, 0.5, 0.7));
  b.insert(cloud, Eigen::Vector3d(0.5, 0.5, 0.7));
  a.recenter(0.3, 0.2);
  b.recenter(0.3, 0.2);
  CHECK(a.pointCount() == b.pointCount());
  int differ = windowDifferences(a, b);
  for (const auto& p : cloud) {
    const auto ha = a.height(p.x(), p.y()), hb = b.height(p.x(), p.y());
    differ += (ha.has_value() == hb.has_value() && (!ha || *ha == *hb)) ? 0 : 1;
  }
  CHECK(differ == 0);
  CHECK(a.knownCells() > 50000);
}

TEST_CASE("parallel elevation insert starting in tile (-1, -1) equals the serial one", "[determinism]") {
  // Regression: tile (-1, -1) has the key ~0, which the parallel parts' tile cache also used for
  // "no tile yet"; a sweep whose first return fell there crashed the insert.
  auto cloud = sampleTerrain([](double x, double y) { return 0.1 * std::cos(x + y); }, 9.0, 2);
  REQUIRE(cloud.size() > 65536);
  cloud.insert(cloud.begin(), Eigen::Vector3f(-0.12f, -0.37f, 0.05f));  // column (-3, -8): tile (-1, -1)
  ElevationMapOptions one, two;
  one.threads = 1;
  two.threads = 2;
  ElevationMap a(one), b(two);
  a.insert(cloud, Eigen::Vector3d(0.0, 0.0, 0.7));
  b.insert(cloud, Eigen::Vector3d(0.0, 0.0, 0.7));
  CHECK(a.pointCount() == b.pointCount());
  a.recenter(0.0, 0.0);
  b.recenter(0.0, 0.0);
  int differ = windowDifferences(a, b);
  CHECK(differ == 0);
  CHECK(b.height(-0.12, -0.37).has_value());
}

TEST_CASE("traversability is bitwise identical for 1 and 2 threads", "[determinism]") {
  auto cloud = sampleTerrain(
      [](double x, double y) { return 0.1 * std::sin(x) * std::cos(2 * y) + (x > 1.0 ? 0.2 : 0.0); });
  vantage::test::addPost(cloud, 2.0, 1.0, 0.05, 0.0, 1.1);
  const auto map = buildMap(cloud);
  TraversabilityOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  const TraversabilityMap a(map, o1), b(map, o2);
  int differ = 0;
  for (int j = 0; j < a.size(); ++j)
    for (int i = 0; i < a.size(); ++i) {
      const float ta = a.traversability(i, j), tb = b.traversability(i, j);
      if (!((std::isnan(ta) && std::isnan(tb)) || ta == tb) || a.safe(i, j) != b.safe(i, j)) ++differ;
    }
  CHECK(differ == 0);
  CHECK(a.safeCells() > 40000);
  CHECK(a.safeCells() < 57600);
}
