// Per-voxel information factors and the walk that finds what a scan left unresolved (SPEC §2b).
#include "vantage/kernels/information_weights.hpp"

#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace vantage::kernels {
namespace {

constexpr std::int64_t kOffset = 32768;  // OctoMap key = index + 2^15 (tree depth 16)

bool inRange(const VoxelIndex& v) noexcept {
  for (int a = 0; a < 3; ++a)
    if (v[a] + kOffset < 0 || v[a] + kOffset > 65535) return false;
  return true;
}

// Spreads the 16 low bits of x to every third bit (bit i to bit 3i).
std::uint64_t spread(std::uint64_t x) noexcept {
  std::uint64_t out = 0;
  for (int i = 0; i < 16; ++i) out |= ((x >> i) & 1u) << (3 * i);
  return out;
}

// The inverse of spread().
std::uint64_t compact(std::uint64_t x) noexcept {
  std::uint64_t out = 0;
  for (int i = 0; i < 16; ++i) out |= ((x >> (3 * i)) & 1u) << i;
  return out;
}

// Morton code of the key: x in the lowest bit of each level, as OctoMap's child index (bit 0 = x).
std::uint64_t morton(const VoxelIndex& v) noexcept {
  return spread(static_cast<std::uint64_t>(v[0] + kOffset)) |
         (spread(static_cast<std::uint64_t>(v[1] + kOffset)) << 1) |
         (spread(static_cast<std::uint64_t>(v[2] + kOffset)) << 2);
}

VoxelIndex fromMorton(std::uint64_t m) noexcept {
  return {static_cast<std::int64_t>(compact(m)) - kOffset, static_cast<std::int64_t>(compact(m >> 1)) - kOffset,
          static_cast<std::int64_t>(compact(m >> 2)) - kOffset};
}

bool toKey(const VoxelIndex& c, octomap::OcTreeKey& key) noexcept {
  if (!inRange(c)) return false;
  for (int a = 0; a < 3; ++a) key[a] = static_cast<octomap::key_type>(c[a] + kOffset);
  return true;
}

}  // namespace

double InformationWeights::at(const VoxelIndex& v) const {
  if (w_.empty() || !inRange(v)) return 1.0;
  const auto it = w_.find(morton(v));
  return it == w_.end() ? 1.0 : it->second;
}

void InformationWeights::scale(const VoxelIndex& v, double factor) {
  if (!inRange(v)) return;
  auto [it, inserted] = w_.try_emplace(morton(v), 1.0);
  it->second *= factor;
}

bool InformationWeights::anyIn(const VoxelIndex& lo, std::int64_t size) const {
  if (w_.empty() || size <= 0) return false;
  VoxelIndex c = lo;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp<std::int64_t>(c[a], -kOffset, kOffset - 1);
  if (c != lo) return true;  // a cube reaching outside the key range (the root): conservative
  const std::uint64_t m0 = morton(lo);
  const auto it = w_.lower_bound(m0);
  if (it == w_.end()) return false;
  // An aligned cube of side 2^k holds the Morton codes [m0, m0 + 8^k).
  const auto span = static_cast<std::uint64_t>(size) * static_cast<std::uint64_t>(size) *
                    static_cast<std::uint64_t>(size);
  return it->first - m0 < span;
}

std::vector<std::pair<VoxelIndex, double>> InformationWeights::entries() const {
  std::vector<std::pair<VoxelIndex, double>> out;
  out.reserve(w_.size());
  for (const auto& [m, w] : w_) out.emplace_back(fromMorton(m), w);
  return out;
}

std::vector<VoxelIndex> unresolvedVoxels(const octomap::OcTree& tree, const RayPattern& pattern,
                                         const Eigen::Vector3d& origin, double yaw, const Aabb& roi,
                                         double unknown_low, double unknown_high, double min_visibility,
                                         const TerrainHeightfield* terrain) {
  constexpr double kOccupied = 0.5;  // OctoMap's occupancy threshold, as GainParams::occupied_threshold
  const double res = tree.getResolution();
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double range = pattern.options().max_range;
  using Keys = std::vector<VoxelIndex>;
  auto walk = [&](std::size_t r0, std::size_t r1, Keys& out) {
    for (std::size_t r = r0; r < r1; ++r) {
      const Eigen::Vector3d d = worldDirection(pattern, r, c, s);
      double t0 = 0.0, t1 = 0.0;
      if (!clipSegment(origin, d, range, roi, t0, t1)) continue;
      if (terrain) {
        t1 = terrain->clip(origin, d, t0, t1);
        if (!(t0 < t1)) continue;
      }
      VoxelIndex first, last;
      segmentEndVoxels(origin, d, t0, t1, res, first, last);
      double visibility = 1.0;
      walkVoxels(origin, d, res, first, last, [&](const VoxelIndex& v) {
        octomap::OcTreeKey key;
        const octomap::OcTreeNode* node = toKey(v, key) ? tree.search(key) : nullptr;
        const double p = node ? node->getOccupancy() : 0.5;
        if (p < unknown_low) return true;  // observed free space: transparent
        if (p <= unknown_high) out.push_back(v);
        if (p > kOccupied) return false;  // the endpoint
        visibility *= 1.0 - p;
        return visibility >= min_visibility;
      });
    }
  };
  // Fixed blocks, each sorted; the final merge sorts the concatenation: no order depends on threads.
  Keys all = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, pattern.size(), 512), Keys{},
      [&](const tbb::blocked_range<std::size_t>& b, Keys acc) {
        walk(b.begin(), b.end(), acc);
        return acc;
      },
      [](Keys a, const Keys& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
      });
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

}  // namespace vantage::kernels
