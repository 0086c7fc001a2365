// Per-voxel factors on a voxel's information I(v) (SPEC §2b, "unresolved voxels"): the gain of a voxel
// becomes w(v)·I(v), with w = 1 for every voxel not listed, and a voxel with w < 1 that is still in the
// unknown band is opaque: it ends the ray as an occupied endpoint does. The mission lowers w of the
// voxels a real scan was expected to resolve and did not (unresolvedVoxels): a hole in a surface the
// map shows, the unseen layer of the ground, a sampling gap. Views that keep promising what the sensor
// cannot deliver, or what lies behind it (an object's closed interior), then stop winning.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/ray_pattern.hpp"
#include "vantage/kernels/terrain.hpp"
#include "vantage/kernels/voxel_walk.hpp"

namespace octomap {
class OcTree;
}

namespace vantage::kernels {

/// Sparse per-voxel information factors over the voxel indices of a depth-16 OctoMap tree
/// (index i per axis in [-2^15, 2^15)). Stored in Morton order of the OctoMap keys, so the voxels
/// inside any aligned octree cube are one contiguous range (anyIn()).
class InformationWeights {
 public:
  /// w(v): 1 for a voxel not listed.
  [[nodiscard]] double at(const VoxelIndex& v) const;
  /// Multiplies w(v) by `factor` (> 0). Indices outside the tree's range are ignored.
  void scale(const VoxelIndex& v, double factor);
  /// Whether any voxel of the cube [lo, lo + size)³ has w != 1.
  [[nodiscard]] bool anyIn(const VoxelIndex& lo, std::int64_t size) const;
  [[nodiscard]] std::size_t size() const noexcept { return w_.size(); }
  [[nodiscard]] bool empty() const noexcept { return w_.empty(); }
  void clear() noexcept { w_.clear(); }
  /// Every listed voxel with its factor, in Morton order.
  [[nodiscard]] std::vector<std::pair<VoxelIndex, double>> entries() const;

 private:
  std::map<std::uint64_t, double> w_;
};

/// What a scan was expected to resolve (SPEC §2b): walks every ray of `pattern` from `origin`
/// (rotated by yaw), clipped to `roi` and ended below `terrain` as a candidate's rays are, through the
/// map after the scan's insertion, under the transparent model (observed free space passes, occupied
/// voxels end the ray, every other voxel attenuates the visibility by 1 − P_o). Returns each voxel in
/// the unknown band [unknown_low, unknown_high] that a ray reached with visibility >= `min_visibility`:
/// the scan should have observed it and did not. Sorted and unique; independent of the thread count.
[[nodiscard]] std::vector<VoxelIndex> unresolvedVoxels(const octomap::OcTree& tree, const RayPattern& pattern,
                                                       const Eigen::Vector3d& origin, double yaw,
                                                       const Aabb& roi, double unknown_low,
                                                       double unknown_high, double min_visibility,
                                                       const TerrainHeightfield* terrain = nullptr);

/// The surface frontier (SPEC §2b, "surface frontier"): every voxel of `roi` in the unknown band
/// [unknown_low, unknown_high] (or never observed) that touches (by a face, an edge or a corner) both
/// an occupied voxel (P_o > unknown_high) whose centre lies at least `min_height` above `terrain` and
/// an observed free voxel (P_o < unknown_low). Those are where a seen surface continues into the
/// unseen, as opposed to the unknown behind a seen surface (the surface lies between it and the free
/// space) or the open unknown away from every surface. Without `terrain` (or outside it) every occupied voxel counts; voxels
/// outside the ROI count as unknown. Sorted and unique; one byte of working memory per voxel of the ROI.
[[nodiscard]] std::vector<VoxelIndex> surfaceFrontierVoxels(const octomap::OcTree& tree, const Aabb& roi,
                                                            double unknown_low, double unknown_high,
                                                            const TerrainHeightfield* terrain = nullptr,
                                                            double min_height = 0.0);

}  // namespace vantage::kernels
