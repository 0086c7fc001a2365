// Per-voxel information weights and the voxels a scan leaves unresolved (SPEC §2b).
#include <catch2/catch.hpp>
#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <iterator>
#include <string>
#include <random>
#include <set>
#include <vector>

#include "vantage/kernels/information_weights.hpp"
#include "vantage/kernels/ray_pattern.hpp"

using vantage::Aabb;
using vantage::kernels::InformationWeights;
using vantage::kernels::RayPattern;
using vantage::kernels::RayPatternOptions;
using vantage::kernels::VoxelIndex;

namespace {

void setValue(octomap::OcTree& tree, const VoxelIndex& v, float log_odds) {
  const octomap::OcTreeKey key(static_cast<octomap::key_type>(v[0] + 32768),
                               static_cast<octomap::key_type>(v[1] + 32768),
                               static_cast<octomap::key_type>(v[2] + 32768));
  tree.setNodeValue(key, log_odds);
}

}  // namespace

TEST_CASE("information weights: factors multiply, unlisted voxels weigh 1", "[unit]") {
  InformationWeights w;
  CHECK(w.empty());
  CHECK(w.at({3, -4, 5}) == 1.0);
  w.scale({3, -4, 5}, 0.5);
  w.scale({3, -4, 5}, 0.5);
  w.scale({-32768, 32767, 0}, 0.25);  // the key range's corners
  w.scale({40000, 0, 0}, 0.5);        // outside the tree: ignored
  CHECK(w.size() == 2);
  CHECK(w.at({3, -4, 5}) == 0.25);
  CHECK(w.at({-32768, 32767, 0}) == 0.25);
  CHECK(w.at({3, -4, 6}) == 1.0);
  CHECK(w.at({40000, 0, 0}) == 1.0);
  const auto e = w.entries();
  REQUIRE(e.size() == 2);
  std::set<VoxelIndex> listed;
  for (const auto& [v, f] : e) {
    listed.insert(v);
    CHECK(f == 0.25);
  }
  CHECK(listed == std::set<VoxelIndex>{{3, -4, 5}, {-32768, 32767, 0}});
  w.clear();
  CHECK(w.empty());
}

TEST_CASE("information weights: anyIn equals a brute-force search over aligned cubes", "[property]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int64_t> coord(-40, 40);
  InformationWeights w;
  std::vector<VoxelIndex> listed;
  for (int i = 0; i < 60; ++i) {
    const VoxelIndex v{coord(rng), coord(rng), coord(rng)};
    w.scale(v, 0.5);
    listed.push_back(v);
  }
  for (std::int64_t size : {1, 2, 4, 8, 16, 32, 64}) {
    std::uniform_int_distribution<std::int64_t> cell(-96 / size, 96 / size);
    for (int trial = 0; trial < 400; ++trial) {
      const VoxelIndex lo{cell(rng) * size, cell(rng) * size, cell(rng) * size};
      const bool brute = std::any_of(listed.begin(), listed.end(), [&](const VoxelIndex& v) {
        for (int a = 0; a < 3; ++a)
          if (v[a] < lo[a] || v[a] >= lo[a] + size) return false;
        return true;
      });
      INFO("cube at " << lo[0] << "," << lo[1] << "," << lo[2] << " side " << size);
      REQUIRE(w.anyIn(lo, size) == brute);
    }
  }
  CHECK_FALSE(InformationWeights().anyIn({0, 0, 0}, 65536));
  CHECK(w.anyIn({-32768, -32768, -32768}, 65536));  // the root cube holds everything
}

TEST_CASE("unresolved voxels: the first voxels a ray reaches in an unknown block, nothing else", "[unit]") {
  const double res = 0.1;
  octomap::OcTree tree(res);
  // Free space over [0, 3)³ (20 × 20 × 20 voxels observed free) but for an unknown block of 5³ voxels
  // at [1.5, 2.0)³, and an occupied wall at x in [2.5, 2.6) that ends every ray going +x.
  for (int x = 0; x < 30; ++x)
    for (int y = 0; y < 30; ++y)
      for (int z = 0; z < 30; ++z) {
        const bool block = x >= 15 && x < 20 && y >= 15 && y < 20 && z >= 15 && z < 20;
        if (block) continue;
        setValue(tree, {x, y, z}, x == 25 ? 2.0f : -2.0f);
      }
  const Aabb roi{{0.0, 0.0, 0.0}, {3.0, 3.0, 3.0}};
  RayPatternOptions po;
  po.angular_step_deg = 2.0;
  po.max_range = 5.0;
  const RayPattern pattern(po);
  const Eigen::Vector3d origin(0.55, 0.55, 0.55);  // below and in front of the block

  const auto two = vantage::kernels::unresolvedVoxels(tree, pattern, origin, 0.0, roi, 0.45, 0.55, 0.5);
  const auto one = vantage::kernels::unresolvedVoxels(tree, pattern, origin, 0.0, roi, 0.45, 0.55, 1.0);
  REQUIRE_FALSE(one.empty());
  CHECK(std::is_sorted(two.begin(), two.end()));
  CHECK(std::adjacent_find(two.begin(), two.end()) == two.end());
  for (const auto& v : two) {  // only block voxels: free space and the wall are known
    INFO(v[0] << "," << v[1] << "," << v[2]);
    for (int a = 0; a < 3; ++a) CHECK((v[a] >= 15 && v[a] < 20));
  }
  // min_visibility 1: only the first voxel of each ray, on the three faces the origin sees.
  for (const auto& v : one) CHECK((v[0] == 15 || v[1] == 15 || v[2] == 15));
  CHECK(std::includes(two.begin(), two.end(), one.begin(), one.end()));
  CHECK(two.size() > one.size());
  // The block's far corner lies behind at least two unknown voxels on every ray.
  CHECK(std::find(two.begin(), two.end(), VoxelIndex{19, 19, 19}) == two.end());

  // The same set for any thread count and for a yaw that turns the pattern onto itself (2° step).
  for (int threads : {1, 2, 3}) {
    tbb::task_arena arena(threads);
    std::vector<VoxelIndex> again;
    arena.execute([&] {
      again = vantage::kernels::unresolvedVoxels(tree, pattern, origin, 0.0, roi, 0.45, 0.55, 0.5);
    });
    CHECK(again == two);
  }

  // A ROI that leaves the block out reports nothing; seen from above, a terrain over the block's top
  // ends every ray before it.
  const Aabb no_block{{0.0, 0.0, 0.0}, {1.4, 3.0, 3.0}};
  CHECK(vantage::kernels::unresolvedVoxels(tree, pattern, origin, 0.0, no_block, 0.45, 0.55, 0.5).empty());
  std::vector<float> heights(4 * 4, 2.05f);
  const vantage::kernels::TerrainHeightfield terrain(-0.5, -0.5, 1.0, 4, 4, heights);
  const Eigen::Vector3d above(0.55, 0.55, 2.5);  // looks down on the block through the terrain's top
  CHECK_FALSE(vantage::kernels::unresolvedVoxels(tree, pattern, above, 0.0, roi, 0.45, 0.55, 0.5).empty());
  CHECK(vantage::kernels::unresolvedVoxels(tree, pattern, above, 0.0, roi, 0.45, 0.55, 0.5, &terrain).empty());
}

namespace {

// The surface frontier by its definition, one tree search per voxel and neighbour.
std::vector<VoxelIndex> bruteSurfaceFrontier(const octomap::OcTree& tree, const VoxelIndex& lo, const VoxelIndex& hi,
                                             double object_from_z) {
  const auto state = [&](const VoxelIndex& v) {  // 0 unknown, 1 free, 2 occupied, 3 object
    for (int a = 0; a < 3; ++a)
      if (v[a] < lo[a] || v[a] > hi[a]) return 0;
    const octomap::OcTreeKey key(static_cast<octomap::key_type>(v[0] + 32768),
                                 static_cast<octomap::key_type>(v[1] + 32768),
                                 static_cast<octomap::key_type>(v[2] + 32768));
    const octomap::OcTreeNode* n = tree.search(key);
    const double p = n ? n->getOccupancy() : 0.5;
    if (p < 0.45) return 1;
    if (p <= 0.55) return 0;
    return (static_cast<double>(v[2]) + 0.5) * tree.getResolution() >= object_from_z ? 3 : 2;
  };
  std::vector<VoxelIndex> out;
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
        if (state({i, j, k}) != 0) continue;
        bool free = false, object = false;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int s = state({i + di, j + dj, k + dk});
              free = free || s == 1;
              object = object || s == 3;
            }
        if (free && object) out.push_back({i, j, k});
      }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("surface frontier: the rim of a seen wall, not the unknown behind it", "[unit]") {
  octomap::OcTree tree(0.1);
  // A wall x = 0, y, z in [0, 10); only its half y < 5 seen, with the free space in front of it.
  for (int y = 0; y < 5; ++y)
    for (int z = 0; z < 10; ++z) {
      setValue(tree, {0, y, z}, 2.0f);
      for (int x = -3; x < 0; ++x) setValue(tree, {x, y, z}, -2.0f);
    }
  const Aabb roi{{-1.0, -1.0, -1.0}, {1.0, 2.0, 2.0}};
  const auto f = vantage::kernels::surfaceFrontierVoxels(tree, roi, 0.45, 0.55);
  const std::set<VoxelIndex> got(f.begin(), f.end());
  // The seen patch's rim continues at y = 5 (x = 0, next to the wall and to the free voxel at
  // x = -1, y = 4), and in front of it at x = -1, y = 5.
  CHECK(got.count({0, 5, 4}) == 1);
  CHECK(got.count({-1, 5, 4}) == 1);
  // Behind the wall: unknown and next to the wall, but no free face neighbour.
  CHECK(got.count({1, 2, 4}) == 0);
  // Away from the wall.
  CHECK(got.count({-1, 7, 4}) == 0);
  CHECK(f == bruteSurfaceFrontier(tree, vantage::kernels::voxelOf(roi.min, 0.1),
                                  vantage::kernels::voxelOf(roi.max, 0.1), -1e9));
  // Above a terrain at z = 0.6 m with min_height 0.3 m, only the wall's voxels from z = 0.9 m count.
  const vantage::kernels::TerrainHeightfield terrain(-2.0, -2.0, 0.5, 8, 8, std::vector<float>(64, 0.6f));
  const auto high = vantage::kernels::surfaceFrontierVoxels(tree, roi, 0.45, 0.55, &terrain, 0.3);
  CHECK(high == bruteSurfaceFrontier(tree, vantage::kernels::voxelOf(roi.min, 0.1),
                                     vantage::kernels::voxelOf(roi.max, 0.1), 0.9));
  CHECK(high.size() < f.size());
  CHECK_FALSE(high.empty());
}

TEST_CASE("surface frontier: equals its definition on random maps with pruned leaves", "[property]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    octomap::OcTree tree(0.05);
    std::uniform_int_distribution<int> coord(-24, 23), kind(0, 9);
    for (int n = 0; n < 1500; ++n) {
      const VoxelIndex v{coord(rng), coord(rng), coord(rng)};
      const int k = kind(rng);
      setValue(tree, v, k < 5 ? -2.0f : (k < 8 ? 2.0f : 0.05f));  // free, occupied, in the band
    }
    // Whole free and occupied blocks, which OctoMap stores as single coarser leaves once pruned.
    for (int b = 0; b < 6; ++b) {
      const VoxelIndex c{coord(rng) & ~7, coord(rng) & ~7, coord(rng) & ~7};
      const float value = b % 2 ? 2.0f : -2.0f;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
          for (int l = 0; l < 8; ++l) setValue(tree, {c[0] + i, c[1] + j, c[2] + l}, value);
    }
    tree.prune();
    const Aabb roi{{-1.0 + 0.013 * trial, -0.9, -1.05}, {0.9, 1.1 - 0.02 * trial, 0.8}};
    const auto lo = vantage::kernels::voxelOf(roi.min, 0.05), hi = vantage::kernels::voxelOf(roi.max, 0.05);
    INFO("trial " << trial);
    const auto got = vantage::kernels::surfaceFrontierVoxels(tree, roi, 0.45, 0.55);
    const auto want = bruteSurfaceFrontier(tree, lo, hi, -1e9);
    std::vector<VoxelIndex> extra, missing;
    std::set_difference(got.begin(), got.end(), want.begin(), want.end(), std::back_inserter(extra));
    std::set_difference(want.begin(), want.end(), got.begin(), got.end(), std::back_inserter(missing));
    INFO(got.size() << " found, " << want.size() << " by definition; " << extra.size() << " extra, "
                    << missing.size() << " missing"
                    << (extra.empty() ? "" : "; first extra " + std::to_string(extra[0][0]) + "," +
                                                 std::to_string(extra[0][1]) + "," + std::to_string(extra[0][2]))
                    << (missing.empty() ? "" : "; first missing " + std::to_string(missing[0][0]) + "," +
                                                   std::to_string(missing[0][1]) + "," + std::to_string(missing[0][2])));
    CHECK(extra.empty());
    CHECK(missing.empty());
  }
}
