// Per-voxel information factors and the walk that finds what a scan left unresolved (SPEC §2b).
#include "vantage/kernels/information_weights.hpp"

#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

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
        const double ground = terrain->clip(origin, d, 0.0, t1);
        if (!groundLeavesSegment(t0, t1, ground, res)) continue;
        t1 = ground;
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
  Keys all = par::parallel_reduce(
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

std::vector<VoxelIndex> surfaceFrontierVoxels(const octomap::OcTree& tree, const Aabb& roi, double unknown_low,
                                              double unknown_high, const TerrainHeightfield* terrain,
                                              double min_height) {
  std::vector<VoxelIndex> out;
  if (!roi.valid()) return out;
  const double res = tree.getResolution();
  const VoxelIndex lo = voxelOf(roi.min, res), hi = voxelOf(roi.max, res);
  const std::int64_t nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  if (nx <= 0 || ny <= 0 || nz <= 0) return out;
  if (nx * ny * nz > (std::int64_t{1} << 31))
    throw InputError("surface frontier: the ROI holds more than 2^31 voxels of the map's resolution");
  // One byte per ROI voxel: 0 unknown (never observed or in the band), 1 free, 2 occupied, 3 occupied
  // and high enough above the terrain to be part of an object.
  enum : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2, kObject = 3 };
  std::vector<std::uint8_t> cell(static_cast<std::size_t>(nx * ny * nz), kUnknown);
  const auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> std::uint8_t& {
    return cell[static_cast<std::size_t>((k * ny + j) * nx + i)];
  };
  octomap::OcTreeKey kmin, kmax;
  {
    VoxelIndex a = lo, b = hi;
    for (int i = 0; i < 3; ++i) {
      a[i] = std::clamp<std::int64_t>(a[i], -kOffset, kOffset - 1);
      b[i] = std::clamp<std::int64_t>(b[i], -kOffset, kOffset - 1);
    }
    toKey(a, kmin);
    toKey(b, kmax);
  }
  // Keys, not coordinates: the voxel range exactly as voxelOf() cuts it.
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const double p = it->getOccupancy();
    std::uint8_t state = kUnknown;
    if (p < unknown_low) state = kFree;
    else if (p > unknown_high) state = kOccupied;
    if (state == kUnknown) continue;
    // The leaf's voxels: a leaf at depth d is a cube of 2^(16 - d) voxels, aligned on its key.
    const std::int64_t side = std::int64_t{1} << (tree.getTreeDepth() - it.getDepth());
    const octomap::OcTreeKey key = it.getIndexKey();
    VoxelIndex v0;
    for (int a = 0; a < 3; ++a) v0[a] = static_cast<std::int64_t>(key[a]) - kOffset;
    std::int64_t b0[3], b1[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      b0[a] = std::max(v0[a], lo[a]) - lo[a];
      b1[a] = std::min(v0[a] + side, hi[a] + 1) - lo[a];
      empty = empty || b0[a] >= b1[a];
    }
    if (empty) continue;
    for (std::int64_t k = b0[2]; k < b1[2]; ++k)
      for (std::int64_t j = b0[1]; j < b1[1]; ++j)
        for (std::int64_t i = b0[0]; i < b1[0]; ++i) {
          std::uint8_t s = state;
          if (s == kOccupied) {
            s = kObject;
            if (terrain && !terrain->empty()) {
              const double x = (static_cast<double>(i + lo[0]) + 0.5) * res;
              const double y = (static_cast<double>(j + lo[1]) + 0.5) * res;
              const double z = (static_cast<double>(k + lo[2]) + 0.5) * res;
              const auto ti = static_cast<std::int64_t>(std::floor((x - terrain->x0()) / terrain->cell()));
              const auto tj = static_cast<std::int64_t>(std::floor((y - terrain->y0()) / terrain->cell()));
              if (ti >= 0 && tj >= 0 && ti < terrain->nx() && tj < terrain->ny() &&
                  z < terrain->height(static_cast<int>(ti), static_cast<int>(tj)) + min_height)
                s = kOccupied;
            }
          }
          at(i, j, k) = s;
        }
  }
  // An unknown voxel with an object voxel and a free voxel among its 26 neighbours.
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i) {
        if (at(i, j, k) != kUnknown) continue;
        bool free = false, object = false;
        for (std::int64_t c = std::max<std::int64_t>(k - 1, 0); c <= std::min(k + 1, nz - 1); ++c)
          for (std::int64_t b = std::max<std::int64_t>(j - 1, 0); b <= std::min(j + 1, ny - 1); ++b)
            for (std::int64_t a = std::max<std::int64_t>(i - 1, 0); a <= std::min(i + 1, nx - 1); ++a) {
              const std::uint8_t s = at(a, b, c);
              free = free || s == kFree;
              object = object || s == kObject;
            }
        if (free && object) out.push_back({i + lo[0], j + lo[1], k + lo[2]});
      }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vantage::kernels
