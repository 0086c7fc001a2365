// `vantage map`: a real scan to .ot/.bt, identical to OctoMap's own insertion; one-line errors.
#include <catch2/catch.hpp>

#include <octomap/OcTree.h>

#include <algorithm>

#include "test_util.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/io/point_cloud_io.hpp"

using vantage::test::runCli;

TEST_CASE("vantage map builds OctoMap's tree from a real scan", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-map");
  const auto scan = vantage::test::dataDir() / "lidar_octomap_scan" / "scan.dat.bz2";
  const auto r = runCli("map --cloud \"" + scan.string() + "\" --origin 0,0,0 --resolution 0.2 --out \"" +
                            (dir / "m.ot").string() + "\"",
                        "map-ot");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("\"points\": 88206"));

  octomap::OcTree ref(0.2);
  octomap::Pointcloud pc;
  for (const auto& p : vantage::io::readPointCloud(scan.string())) pc.push_back(p.x(), p.y(), p.z());
  ref.insertPointCloud(pc, octomap::point3d(0, 0, 0));
  REQUIRE(ref.write((dir / "ref.ot").string()));
  CHECK(vantage::test::readFile(dir / "m.ot") == vantage::test::readFile(dir / "ref.ot"));

  const auto b = runCli("map --cloud \"" + scan.string() + "\" --resolution 0.2 --threads 1 --out \"" +
                            (dir / "m.bt").string() + "\"",
                        "map-bt");
  REQUIRE(b.status == 0);
  const auto bt = vantage::OccupancyMap::load((dir / "m.bt").string());
  CHECK(bt.leafCount() == ref.getNumLeafNodes());
}

TEST_CASE("vantage map rejects bad arguments and files in one line with status 2", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-map-bad");
  vantage::test::writeFile(dir / "bad.pcd", "VERSION 0.7\nFIELDS x y z\n");
  vantage::test::writeFile(dir / "ok.txt", "1 2 3\n");
  const std::string ok = "\"" + (dir / "ok.txt").string() + "\"";
  const std::string out = "\"" + (dir / "m.ot").string() + "\"";
  for (const std::string& args :
       {"map --cloud \"" + (dir / "missing.pcd").string() + "\" --out " + out,
        "map --cloud \"" + (dir / "bad.pcd").string() + "\" --out " + out,
        "map --cloud " + ok + " --out \"" + (dir / "m.txt").string() + "\"",
        "map --cloud " + ok + " --origin 1,2 --out " + out,
        "map --cloud " + ok + " --resolution -1 --out " + out, "map --out " + out}) {
    const auto r = runCli(args, "map-bad");
    INFO(args << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Catch::StartsWith("vantage: error: "));
  }
}
