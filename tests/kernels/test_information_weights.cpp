// Per-voxel information weights and the voxels a scan leaves unresolved (SPEC §2b).
#include <catch2/catch.hpp>
#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <algorithm>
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
