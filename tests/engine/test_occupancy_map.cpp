// OccupancyMap: OctoMap files in and out, ROI, unknown space, bad files.
#include <catch2/catch.hpp>

#include <octomap/OcTree.h>

#include "test_util.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/error.hpp"

using vantage::OccupancyMap;

TEST_CASE("the real geb079.bt loads with OctoMap's statistics", "[integration]") {
  const auto map = OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  CHECK(map.resolution() == Approx(0.08));
  CHECK(map.leafCount() == 428144);  // PROVENANCE.txt: leafs=428144 occupied_leafs=143729
  CHECK(map.occupiedLeafCount() == 143729);
  const auto b = map.knownBounds();
  REQUIRE(b);
  CHECK(b->min.x() == Approx(-8.0).margin(1e-4));
  CHECK(b->max.x() == Approx(30.96).margin(1e-4));
  CHECK(b->max.z() == Approx(2.8).margin(1e-4));
}

TEST_CASE("maps round-trip through .ot with log-odds and through .bt at the clamping bounds", "[unit]") {
  OccupancyMap map(0.05);
  map.tree().updateNode(octomap::point3d(0.01f, 0.01f, 0.01f), true);
  map.tree().updateNode(octomap::point3d(0.51f, 0.01f, 0.01f), false);
  const auto dir = vantage::test::scratchDir("map-roundtrip");
  map.save((dir / "m.ot").string());
  map.save((dir / "m.bt").string());
  const auto ot = OccupancyMap::load((dir / "m.ot").string());
  const auto bt = OccupancyMap::load((dir / "m.bt").string());
  CHECK(ot.probability({0.01, 0.01, 0.01}) == Approx(0.7).epsilon(1e-6));
  CHECK(ot.probability({0.51, 0.01, 0.01}) == Approx(0.4).epsilon(1e-6));
  CHECK(bt.probability({0.01, 0.01, 0.01}) == Approx(0.971).epsilon(1e-5));
  CHECK(bt.probability({0.51, 0.01, 0.01}) == Approx(0.1192).epsilon(1e-5));
  CHECK(ot.probability({5.0, 5.0, 5.0}) == 0.5);
  CHECK_FALSE(ot.isKnown({5.0, 5.0, 5.0}));
  CHECK(ot.isKnown({0.01, 0.01, 0.01}));
  CHECK_THROWS_AS(map.save((dir / "m.txt").string()), vantage::InputError);
}

TEST_CASE("bad map files are rejected with clear errors", "[unit]") {
  const auto dir = vantage::test::scratchDir("map-bad");
  CHECK_THROWS_AS(OccupancyMap::load((dir / "missing.bt").string()), vantage::FileError);
  vantage::test::writeFile(dir / "empty.bt", "");
  CHECK_THROWS_AS(OccupancyMap::load((dir / "empty.bt").string()), vantage::InputError);
  vantage::test::writeFile(dir / "text.bt", "hello world\n");
  CHECK_THROWS_AS(OccupancyMap::load((dir / "text.bt").string()), vantage::InputError);
  const std::string real = vantage::test::readFile(vantage::test::dataDir() / "octree_bt" / "geb079.bt");
  vantage::test::writeFile(dir / "truncated.bt", real.substr(0, real.size() / 3));
  CHECK_THROWS_AS(OccupancyMap::load((dir / "truncated.bt").string()), vantage::InputError);
  vantage::test::writeFile(dir / "header-only.bt", real.substr(0, 120));
  CHECK_THROWS_AS(OccupancyMap::load((dir / "header-only.bt").string()), vantage::InputError);
}

TEST_CASE("ROI is validated and applied as OctoMap's bounding-box limit", "[unit]") {
  OccupancyMap map(0.05);
  CHECK_FALSE(map.roi());
  map.setRoi({{0, 0, 0}, {1, 2, 3}});
  REQUIRE(map.roi());
  CHECK(map.tree().bbxSet());
  CHECK_THROWS_AS(map.setRoi({{1, 0, 0}, {0, 2, 3}}), vantage::InputError);
  CHECK_THROWS_AS(OccupancyMap(0.0), vantage::InputError);
  map.clearRoi();
  CHECK_FALSE(map.tree().bbxSet());
}
