// The reference information-gain walk (SPEC §2): one OctoMap `search` per voxel on the 3-D DDA of
// voxel_walk.hpp, fed voxel by voxel to the shared RayGainAccumulator. Written for clarity, not
// speed: it is the truth the fast kernels are tested against and the "OctoMap per voxel" baseline
// of the benchmarks.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "vantage/kernels/gain.hpp"
#include "vantage/kernels/information_weights.hpp"
#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/ray_pattern.hpp"
#include "vantage/kernels/terrain.hpp"

namespace octomap {
class OcTree;
}

namespace vantage::kernels {

/// Result of walking one or more rays.
struct WalkResult {
  double gain = 0.0;       ///< Σ over the rays of Σ_v I(v)  (Eq. 2)
  std::size_t voxels = 0;  ///< voxels visited (work measure for voxels/s)
};

/// Gain of the single ray o + t·d (d unit), t ∈ [0, max_range], clipped to roi and, when `terrain` is
/// given, ended where it first passes below it (SPEC §2b). With `weights`, each voxel's information
/// is w(v)·I(v), and a voxel with w < 1 still in the unknown band is opaque (ends the ray).
[[nodiscard]] WalkResult referenceRayGain(const octomap::OcTree& tree, const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& direction, double max_range, const Aabb& roi,
                                          const GainParams& params,
                                          const TerrainHeightfield* terrain = nullptr,
                                          const InformationWeights* weights = nullptr);

/// G_c of one candidate: every ray of the pattern rotated by yaw about z, from origin.
/// \note Threading guarantees: reads the tree only; concurrent calls on one tree are safe.
[[nodiscard]] WalkResult referenceCandidateGain(const octomap::OcTree& tree, const RayPattern& pattern,
                                                const Eigen::Vector3d& origin, double yaw, const Aabb& roi,
                                                const GainParams& params,
                                                const TerrainHeightfield* terrain = nullptr,
                                                const InformationWeights* weights = nullptr);

}  // namespace vantage::kernels
