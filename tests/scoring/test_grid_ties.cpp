// The grid kernel's walk on rays whose face crossings tie exactly: a resolution that is a power of two,
// origins on the voxel lattice and directions with equal components make a ray cross two or three
// faces at the same t, bit for bit, at every voxel edge and corner it passes, so that SPEC §2's tie
// rule (the lowest axis first) decides its voxels. The candidate pattern never produces such rays; the
// walk is driven directly here, over free bricks, mixed bricks it passes clear of and mixed bricks it
// crosses, and compared with the reference walk ray by ray.
#include <catch2/catch.hpp>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../../engine/src/scoring/brick_grid.hpp"  // the walk itself (not installed)
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scorer.hpp"
#include "vantage/kernels/gain.hpp"
#include "vantage/kernels/reference_walk.hpp"
#include "vantage/kernels/voxel_walk.hpp"

namespace kernels = vantage::kernels;

namespace {

// 64³ voxels of 1/16 m: observed free space except for a few solid blobs of unknown and occupied
// voxels, so that most bricks are free, some mixed and a few solid.
vantage::OccupancyMap tieMap(std::uint32_t seed) {
  const double res = 0.0625;
  vantage::OccupancyMap map(res);
  octomap::OcTree& tree = map.tree();
  auto set = [&](int x, int y, int z, float value) {
    tree.setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(32768 + x),
                                         static_cast<octomap::key_type>(32768 + y),
                                         static_cast<octomap::key_type>(32768 + z)),
                      value);
  };
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(0, 63), size(1, 5), kind(0, 2);
  std::vector<std::vector<std::vector<int>>> cls(64,
                                                 std::vector<std::vector<int>>(64, std::vector<int>(64, 0)));
  for (int blob = 0; blob < 120; ++blob) {
    const int x0 = coord(rng), y0 = coord(rng), z0 = coord(rng), s = size(rng), k = kind(rng) == 0 ? 2 : 1;
    for (int z = z0; z < std::min(64, z0 + s); ++z)
      for (int y = y0; y < std::min(64, y0 + s); ++y)
        for (int x = x0; x < std::min(64, x0 + s); ++x) cls[z][y][x] = k;  // 1: unknown, 2: occupied
  }
  for (int z = 0; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        if (cls[z][y][x] == 1) continue;  // never observed
        set(x, y, z, cls[z][y][x] == 2 ? 2.0f : -2.0f);
      }
  return map;
}

}  // namespace

TEST_CASE("grid walk: rays whose face crossings tie exactly take the reference walk's voxels", "[property]") {
  const double res = 0.0625;
  const vantage::Aabb roi{{0.0, 0.0, 0.0}, {64 * res, 64 * res, 64 * res}};
  vantage::ScoreOptions opt;
  opt.model = kernels::GainModel::Transparent;
  opt.min_visibility = 0.0;
  opt.weight_near = 0.2;
  opt.weight_far = 3.0;
  const kernels::GainParams params = vantage::gainParams(opt);
  // Directions whose components are equal in magnitude on two or three axes (bit for bit, after the
  // normalisation), in every octant, and a few with one component twice another.
  std::vector<Eigen::Vector3d> dirs;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) {
        dirs.push_back(Eigen::Vector3d(sx, sy, sz).normalized());
        dirs.push_back(Eigen::Vector3d(sx, sy, 0.0).normalized());
        dirs.push_back(Eigen::Vector3d(sx, 0.0, sz).normalized());
        dirs.push_back(Eigen::Vector3d(0.0, sy, sz).normalized());
        dirs.push_back(Eigen::Vector3d(sx, sy, 2.0 * sz).normalized());
        dirs.push_back(Eigen::Vector3d(2.0 * sx, sy, sz).normalized());
      }
  std::size_t rays = 0, live = 0, ties = 0;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const vantage::OccupancyMap map = tieMap(seed);
    vantage::scoring::BrickGrid grid;
    grid.build(map.tree(), kernels::voxelOf(roi.min, res), kernels::voxelOf(roi.max, res), params, nullptr);
    REQUIRE(grid.mixedBricks() > 0);
    std::mt19937 rng(seed * 7);
    std::uniform_int_distribution<int> lattice(0, 64);
    for (int i = 0; i < 60; ++i) {
      // On the lattice, at random voxel corners: a brick's boundary on one axis then meets a voxel
      // face on another as often as two boundaries meet.
      const Eigen::Vector3d o(lattice(rng) * res, lattice(rng) * res, lattice(rng) * res);
      for (const Eigen::Vector3d& d : dirs) {
        double t0 = 0.0, t1 = 0.0;
        if (!kernels::clipSegment(o, d, opt.rays.max_range, roi, t0, t1)) continue;
        kernels::VoxelIndex first, last;
        kernels::segmentEndVoxels(o, d, t0, t1, res, first, last);
        kernels::RayGainAccumulator acc(params);
        const std::int64_t visited = grid.walk(o, d, res, t0, first, last, acc);
        const kernels::WalkResult ref =
            kernels::referenceRayGain(map.tree(), o, d, opt.rays.max_range, roi, params);
        INFO("seed " << seed << " origin " << o.transpose() << " direction " << d.transpose());
        REQUIRE(acc.gain() == ref.gain);
        REQUIRE(static_cast<std::size_t>(visited) == ref.voxels);
        ++rays;
        live += ref.gain > 0.0;
        ties += (d.x() != 0.0 && std::abs(d.x()) == std::abs(d.y())) ||
                (d.z() != 0.0 && std::abs(d.z()) == std::abs(d.x()));
      }
    }
  }
  CHECK(rays > 5000);
  CHECK(live > 1000);  // rays that meet unknown space: the ties decide which voxels add
  CHECK(ties > 2000);
}
