// Fast sweep insertion against OctoMap's own insertPointCloud: same keys, same log-odds bit for
// bit, same tree structure and the same .ot bytes, on synthetic sweeps (box room, plane, spheres)
// with and without an ROI, on successive sweeps into one map, and with lazy evaluation.
#include <catch2/catch.hpp>

#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "support/synthetic_sweep.hpp"
#include "test_util.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/sweep_processing.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"

using vantage::InsertOptions;
using vantage::OccupancyMap;
using vantage::Sweep;
using vantage::test::SyntheticWorld;

namespace {

octomap::Pointcloud toOctomap(const vantage::PointCloud& pts) {
  octomap::Pointcloud pc;
  for (const auto& p : pts) pc.push_back(p.x(), p.y(), p.z());
  return pc;
}

octomap::point3d toPoint(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

std::string otBytes(const OccupancyMap& m) {
  std::stringstream s;
  m.tree().write(s);
  return s.str();
}

/// Every node (inner and leaf) in the same depth-first order with the same key, depth and log-odds
/// bits, the same node count, and the same .ot file.
void requireSameTree(const OccupancyMap& a, const OccupancyMap& b) {
  REQUIRE(a.tree().size() == b.tree().size());
  auto ia = a.tree().begin_tree(), ib = b.tree().begin_tree();
  const auto ea = a.tree().end_tree(), eb = b.tree().end_tree();
  std::size_t nodes = 0, mismatches = 0;
  for (; ia != ea && ib != eb; ++ia, ++ib, ++nodes) {
    const float la = ia->getLogOdds(), lb = ib->getLogOdds();
    if (!(ia.getKey() == ib.getKey()) || ia.getDepth() != ib.getDepth() ||
        std::memcmp(&la, &lb, sizeof la) != 0 || ia.isLeaf() != ib.isLeaf())
      ++mismatches;
  }
  CHECK(ia == ea);
  CHECK(ib == eb);
  CHECK(mismatches == 0);
  CHECK(nodes == a.tree().size());
  CHECK(otBytes(a) == otBytes(b));
}

struct Counts {
  std::size_t free = 0, occupied = 0;
};
Counts leafCounts(const OccupancyMap& m) {
  Counts c;
  for (auto it = m.tree().begin_leafs(); it != m.tree().end_leafs(); ++it)
    (m.tree().isNodeOccupied(*it) ? c.occupied : c.free)++;
  return c;
}

/// The volume of the free leaves, m^3: grows with every cell freed whatever pruning does to the count.
double freeVolume(const OccupancyMap& m) {
  double v = 0.0;
  for (auto it = m.tree().begin_leafs(); it != m.tree().end_leafs(); ++it)
    if (!m.tree().isNodeOccupied(*it)) v += it.getSize() * it.getSize() * it.getSize();
  return v;
}

void insertBoth(OccupancyMap& fast, OccupancyMap& ref, const Sweep& s, InsertOptions o) {
  vantage::insertSweep(fast, s, o);
  ref.tree().insertPointCloud(toOctomap(s.points), toPoint(s.origin), o.max_range, o.lazy_eval, false);
}

/// Reference insertion with void rays: OctoMap's own sets (occupied wins), each void ray a free-only
/// ray of `range` metres (its keys inside the map's ROI when one is set), applied key by key with
/// updateNode.
/// OctoMap's update plus, per void direction, computeRayKeys up to `range` filtered by the box; with
/// `through_roi`, also the box keys of every return that lies outside the box.
void bruteInsertWithVoidRays(OccupancyMap& brute, const Sweep& s, float range, bool through_roi = false) {
  octomap::OcTree& t = brute.tree();
  octomap::KeySet free_cells, occupied_cells;
  t.computeUpdate(toOctomap(s.points), toPoint(s.origin), free_cells, occupied_cells, -1.0);
  octomap::KeyRay ray;
  if (through_roi && t.bbxSet())
    for (const auto& q : s.points) {
      const octomap::point3d p(q.x(), q.y(), q.z());
      if (t.inBBX(p)) continue;
      REQUIRE(t.computeRayKeys(toPoint(s.origin), p, ray));
      for (const auto& k : ray)
        if (t.inBBX(k)) free_cells.insert(k);
    }
  for (const auto& d : s.void_directions) {
    const octomap::point3d end = toPoint(s.origin) + octomap::point3d(d.x(), d.y(), d.z()) * range;
    REQUIRE(t.computeRayKeys(toPoint(s.origin), end, ray));
    for (const auto& k : ray)
      if (!t.bbxSet() || t.inBBX(k)) free_cells.insert(k);
  }
  for (const auto& k : occupied_cells) free_cells.erase(k);
  for (const auto& k : free_cells) t.updateNode(k, false);
  for (const auto& k : occupied_cells) t.updateNode(k, true);
}

SyntheticWorld roomWithSpheres() {
  SyntheticWorld w;
  w.spheres = {{{2.0, 1.5, 1.0}, 0.8}, {{-2.5, -1.0, 0.6}, 0.5}, {{4.0, -2.0, 2.2}, 0.4}};
  return w;
}

}  // namespace

TEST_CASE("fast insertion equals OctoMap's insertPointCloud in a box room, any thread count", "[property]") {
  const Sweep s = vantage::test::syntheticSweep(roomWithSpheres(), {0.31, 0.17, 0.7}, 360, 3, 40.0, 0.03, 7);
  REQUIRE(s.points.size() > 15000);
  OccupancyMap ref(0.05);
  ref.tree().insertPointCloud(toOctomap(s.points), toPoint(s.origin));
  for (const int threads : {1, 2}) {
    OccupancyMap fast(0.05);
    InsertOptions o;
    o.threads = threads;
    vantage::insertSweep(fast, s, o);
    const Counts c = leafCounts(fast);
    CHECK(c.occupied > 1000);
    CHECK(c.free > 10000);
    requireSameTree(fast, ref);
  }
}

TEST_CASE("fast insertion equals OctoMap's with an ROI bounding box and a max range", "[property]") {
  const Sweep s = vantage::test::syntheticSweep(roomWithSpheres(), {0.02, -0.4, 0.7}, 360, 3, 40.0, 0.02, 3);
  struct Case {
    bool roi;
    double max_range;
  };
  for (const Case k : {Case{true, -1.0}, Case{false, 4.0}, Case{true, 5.0}}) {
    OccupancyMap fast(0.05), ref(0.05);
    if (k.roi) {
      // a box around the first sphere plus part of the floor; the sensor is outside it
      const vantage::Aabb roi{{0.5, 0.0, -0.2}, {4.5, 3.5, 2.5}};
      fast.setRoi(roi);
      ref.setRoi(roi);
    }
    InsertOptions o;
    o.max_range = k.max_range;
    o.threads = 2;
    insertBoth(fast, ref, s, o);
    CHECK(leafCounts(fast).occupied > 100);
    requireSameTree(fast, ref);
  }
}

TEST_CASE("successive sweeps into one map expand and prune exactly as OctoMap does", "[property]") {
  SyntheticWorld w = roomWithSpheres();
  w.has_room = false;
  w.has_ground = true;  // an open plane: long free rays, much pruning at a coarse resolution
  w.max_range = 12.0;
  for (const double res : {0.05, 0.2}) {
    OccupancyMap fast(res), ref(res);
    const Eigen::Vector3d origins[] = {{0.0, 0.0, 0.7}, {1.3, -0.8, 0.7}, {-0.7, 2.1, 0.9}, {0.0, 0.0, 0.7}};
    unsigned seed = 11;
    for (const auto& o : origins) {
      const Sweep s = vantage::test::syntheticSweep(w, o, 240, 3, 30.0, 0.03, seed++);
      insertBoth(fast, ref, s, {});
    }
    requireSameTree(fast, ref);
  }
}

TEST_CASE("lazy evaluation matches OctoMap's lazy insertPointCloud, before and after updateInnerOccupancy",
          "[property]") {
  const Sweep a = vantage::test::syntheticSweep(roomWithSpheres(), {0.3, 0.2, 0.7}, 180, 2, 20.0, 0.03, 5);
  const Sweep b = vantage::test::syntheticSweep(roomWithSpheres(), {-1.1, 0.9, 0.7}, 180, 2, 20.0, 0.03, 6);
  OccupancyMap fast(0.1), ref(0.1);
  InsertOptions o;
  o.lazy_eval = true;
  insertBoth(fast, ref, a, o);
  insertBoth(fast, ref, b, o);
  requireSameTree(fast, ref);
  fast.tree().updateInnerOccupancy();
  ref.tree().updateInnerOccupancy();
  requireSameTree(fast, ref);
}

TEST_CASE("void rays leave the map alone by default and clear free space when enabled", "[unit]") {
  SyntheticWorld w;
  w.has_room = false;
  w.has_ground = true;
  w.max_range = 30.0;
  const Sweep s = vantage::test::syntheticSweep(w, {0.0, 0.0, 0.7}, 180, 1, 0.0, 0.0, 1);
  REQUIRE(!s.void_directions.empty());

  OccupancyMap plain(0.1), ref(0.1);
  insertBoth(plain, ref, s, {});
  requireSameTree(plain, ref);

  // Reference for clearing: bruteInsertWithVoidRays.
  for (const bool roi : {false, true}) {
    OccupancyMap fast(0.1), brute(0.1);
    const vantage::Aabb box{{-3.0, -3.0, -0.5}, {3.0, 3.0, 2.5}};
    if (roi) {
      fast.setRoi(box);
      brute.setRoi(box);
    }
    InsertOptions o;
    o.clear_void_rays = true;
    o.void_ray_range = 4.0;
    vantage::insertSweep(fast, s, o);
    bruteInsertWithVoidRays(brute, s, 4.0f);
    requireSameTree(fast, brute);
    // 2 m along an upward (void) beam: cleared when enabled (inside the ROI), unknown in the plain map
    const Eigen::Vector3d up = s.origin + 2.0 * s.void_directions.back().cast<double>();
    CHECK(fast.probability(up) < 0.5);
    CHECK_FALSE(plain.isKnown(up));
  }
}

TEST_CASE("rays that start outside the ROI, graze its faces or end on them: the same keys as OctoMap's",
          "[property]") {
  // The walk skips rays that miss the box and stops where a ray leaves it; both must give exactly
  // the keys of computeRayKeys filtered by the box. Adversarial rays: origins inside and outside,
  // end points and directions on the box's faces, edges and voxel boundaries.
  std::mt19937_64 rng(20261216);
  const double res = 0.1;
  const vantage::Aabb box{{-1.0, -0.8, -0.3}, {1.2, 0.9, 1.0}};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto onGrid = [&](double v) { return std::round(v / res) * res; };
  for (int trial = 0; trial < 12; ++trial) {
    INFO("trial " << trial);
    Sweep s;
    s.origin = trial % 3 == 0 ? Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.3)
                              : Eigen::Vector3d(3.0 * u(rng), 3.0 * u(rng), 0.3 + 1.5 * u(rng));
    if (trial % 4 == 1) s.origin = s.origin.unaryExpr(onGrid);  // on voxel faces
    for (int i = 0; i < 1500; ++i) {
      Eigen::Vector3d p(box.min.x() + (box.max.x() - box.min.x()) * (0.5 + 0.6 * u(rng)),
                        box.min.y() + (box.max.y() - box.min.y()) * (0.5 + 0.6 * u(rng)),
                        box.min.z() + (box.max.z() - box.min.z()) * (0.5 + 0.6 * u(rng)));
      const int axis = i % 3;
      if (i % 5 == 0) p[axis] = (i % 2) ? box.min[axis] : box.max[axis];  // on a face
      if (i % 7 == 0) p = p.unaryExpr(onGrid);                           // on voxel corners
      s.points.emplace_back(p.cast<float>());
      Eigen::Vector3d d = p - s.origin + Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
      if (i % 11 == 0) d[axis] = 0.0;  // parallel to a face
      if (d.norm() > 1e-6) s.void_directions.emplace_back(d.normalized().cast<float>());
    }
    for (const bool roi : {false, true}) {
      INFO("roi " << roi);
      OccupancyMap fast(res), brute(res);
      if (roi) {
        fast.setRoi(box);
        brute.setRoi(box);
      }
      InsertOptions o;
      o.clear_void_rays = true;
      o.void_ray_range = 6.0;
      vantage::insertSweep(fast, s, o);
      bruteInsertWithVoidRays(brute, s, 6.0f);
      requireSameTree(fast, brute);
      // Returns beyond the box clearing the box cells of their rays (map.clear_through_roi).
      OccupancyMap through(res), through_brute(res);
      if (roi) {
        through.setRoi(box);
        through_brute.setRoi(box);
      }
      o.clear_through_roi = true;
      vantage::insertSweep(through, s, o);
      bruteInsertWithVoidRays(through_brute, s, 6.0f, true);
      requireSameTree(through, through_brute);
      if (roi) CHECK(freeVolume(through) > freeVolume(fast));
    }
  }
}

TEST_CASE("degenerate sweeps: empty, a point at the origin, bad input", "[unit]") {
  OccupancyMap map(0.05);
  Sweep s;
  vantage::insertSweep(map, s, {});
  CHECK(map.empty());
  s.points.push_back({0.01f, 0.01f, 0.01f});  // the sensor's own cell: occupied, no free cells
  OccupancyMap ref(0.05);
  insertBoth(map, ref, s, {});
  requireSameTree(map, ref);
  CHECK(map.leafCount() == 1);

  Sweep bad;
  bad.origin = {std::nan(""), 0.0, 0.0};
  CHECK_THROWS_AS(vantage::insertSweep(map, bad, {}), vantage::InputError);
  bad.origin = {0.0, 0.0, 0.0};
  bad.points.push_back({std::numeric_limits<float>::infinity(), 0.0f, 0.0f});
  CHECK_THROWS_AS(vantage::insertSweep(map, bad, {}), vantage::InputError);
  InsertOptions o;
  o.clear_void_rays = true;
  o.void_ray_range = -1.0;
  CHECK_THROWS_AS(vantage::insertSweep(map, s, o), vantage::InputError);
}

TEST_CASE("fast insertion equals OctoMap's on the two real scans, with and without an ROI", "[integration]") {
  const std::string files[] = {"lidar_octomap_scan/scan.dat.bz2", "lidar_hdl32/251370668.pcd"};
  for (const auto& f : files) {
    INFO(f);
    Sweep s;
    s.points = vantage::io::readPointCloud((vantage::test::dataDir() / f).string());
    for (const bool roi : {false, true}) {
      OccupancyMap fast(0.2), ref(0.2);
      if (roi) {
        const vantage::Aabb box{{-2.0, -6.0, -1.5}, {8.0, 4.0, 3.0}};
        fast.setRoi(box);
        ref.setRoi(box);
      }
      InsertOptions o;
      o.threads = 2;
      insertBoth(fast, ref, s, o);
      CHECK(leafCounts(fast).occupied > 1000);
      requireSameTree(fast, ref);
    }
  }
}

TEST_CASE("fast insertion equals OctoMap's on simulated, processed sweeps of the facade in its ROI",
          "[integration]") {
  // Two scan actions of the mission (SPEC §1 steps 1–3) on a coarser roll pattern: the raw sweep from
  // the LiDAR simulator, voxel-grid and outlier filtering, then insertion into the ROI map.
  const vantage::Scene facade = vantage::builtinScene("facade");
  vantage::LidarOptions lo;
  lo.firings_per_revolution = 600;
  lo.revolutions = 8;
  const vantage::LidarSimulator lidar(facade, lo, 2);
  OccupancyMap fast(0.05), ref(0.05);
  fast.setRoi(facade.roi());
  ref.setRoi(facade.roi());
  std::uint64_t scan = 0;
  for (const vantage::Pose2 pose :
       {vantage::Pose2{0.0, -5.0, 1.5707963267948966}, vantage::Pose2{-6.0, -3.2, 0.4}}) {
    const Sweep raw = lidar.simulate(pose, 3, scan++);
    vantage::SweepProcessingOptions po;
    po.threads = 2;
    Sweep processed{raw.origin, vantage::processSweep(raw.points, po), raw.void_directions};
    REQUIRE(processed.points.size() > 10000);
    InsertOptions o;
    o.threads = 2;
    insertBoth(fast, ref, processed, o);
  }
  CHECK(leafCounts(fast).occupied > 5000);
  requireSameTree(fast, ref);
}

TEST_CASE("the robot's own volume is observed free: a cylinder of misses inside the ROI", "[unit]") {
  OccupancyMap map(0.05);
  map.setRoi({{-1.0, -1.0, -0.5}, {0.2, 1.0, 1.0}});  // cuts the cylinder at x = 0.2
  const double res = 0.05, miss = std::log(0.4 / 0.6);
  map.tree().updateNode(octomap::point3d(0.025f, 0.025f, 0.325f), true);  // a voxel hit once before
  vantage::insertFreeCylinder(map, 0.0, 0.0, 0.1, 0.7, 0.45);
  std::size_t inside = 0;
  for (double z = -0.2 + res / 2; z < 1.0; z += res)
    for (double y = -0.6 + res / 2; y < 0.6; y += res)
      for (double x = -0.6 + res / 2; x < 0.6; x += res) {
        const bool in_cylinder = x * x + y * y <= 0.45 * 0.45 && z >= 0.1 && z <= 0.7 && x <= 0.2;
        const auto* node = map.tree().search(x, y, z);
        if (!in_cylinder) {
          CHECK(node == nullptr);
          continue;
        }
        ++inside;
        REQUIRE(node != nullptr);
        if (std::abs(x - 0.025) < 1e-9 && std::abs(y - 0.025) < 1e-9 && std::abs(z - 0.325) < 1e-9)
          CHECK(node->getLogOdds() == Approx(std::log(0.7 / 0.3) + miss).epsilon(1e-6));  // one hit, one miss
        else
          CHECK(node->getLogOdds() == Approx(miss).epsilon(1e-6));
      }
  CHECK(inside > 1000);
  CHECK_THROWS_AS(vantage::insertFreeCylinder(map, 0, 0, 1.0, 0.5, 0.4), vantage::InputError);
  CHECK_THROWS_AS(vantage::insertFreeCylinder(map, 0, std::nan(""), 0, 1, 0.4), vantage::InputError);
  CHECK_THROWS_AS(vantage::insertFreeCylinder(map, 0, 0, 0, 1, -0.4), vantage::InputError);
}
