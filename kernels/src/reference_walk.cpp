// Reference per-voxel walk over the OcTree (SPEC §2).
#include "vantage/kernels/reference_walk.hpp"

#include <octomap/OcTree.h>

#include <cmath>

#include "vantage/kernels/voxel_walk.hpp"

namespace vantage::kernels {
namespace {

// OctoMap's key of voxel index i (key = floor(p / res) + 2^15 for the default depth 16).
bool toKey(const VoxelIndex& c, octomap::OcTreeKey& key) {
  constexpr std::int64_t kOffset = 32768;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t k = c[a] + kOffset;
    if (k < 0 || k > 65535) return false;
    key[a] = static_cast<octomap::key_type>(k);
  }
  return true;
}

}  // namespace

WalkResult referenceRayGain(const octomap::OcTree& tree, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double max_range, const Aabb& roi,
                            const GainParams& params, const TerrainHeightfield* terrain,
                            const InformationWeights* weights) {
  WalkResult out;
  double t0 = 0.0, t1 = 0.0;
  if (!clipSegment(origin, direction, max_range, roi, t0, t1)) return out;
  const double res = tree.getResolution();
  if (terrain) {
    const double ground = terrain->clip(origin, direction, 0.0, t1);
    if (!groundLeavesSegment(t0, t1, ground, res)) return out;
    t1 = ground;
  }
  VoxelIndex first, last;
  segmentEndVoxels(origin, direction, t0, t1, res, first, last);
  RayGainAccumulator acc(params);
  const auto visited =
      walkVoxelsFrom(origin, direction, res, t0, first, last, [&](const VoxelIndex& c, double t_entry) {
        octomap::OcTreeKey key;
        const octomap::OcTreeNode* node = toKey(c, key) ? tree.search(key) : nullptr;
        const double p = node ? node->getOccupancy() : 0.5;  // no node: never observed, P_o = 0.5
        const double w = weights ? weights->at(c) : 1.0;
        // An unresolved voxel still in the unknown band is opaque: it ends the ray as an occupied
        // endpoint does, adding w·I(v) (SPEC §2b).
        const bool opaque = w < 1.0 && p >= params.unknown_low && p <= params.unknown_high;
        const double step_p = opaque ? std::nextafter(params.occupied_threshold, 2.0) : p;
        const double h = w * voxelInformation(params, p);
        if (acc.needsIncidence())
          return acc.add(step_p, h, 1, 0.0, t_entry, entryCosine(origin, direction, res, c));
        return acc.add(step_p, h, 1, 0.0, t_entry);
      });
  out.gain = acc.gain();
  out.voxels = static_cast<std::size_t>(visited);
  return out;
}

WalkResult referenceCandidateGain(const octomap::OcTree& tree, const RayPattern& pattern,
                                  const Eigen::Vector3d& origin, double yaw, const Aabb& roi,
                                  const GainParams& params, const TerrainHeightfield* terrain,
                                  const InformationWeights* weights) {
  WalkResult out;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double range = pattern.options().max_range;
  for (std::size_t r = 0; r < pattern.size(); ++r) {
    const WalkResult w =
        referenceRayGain(tree, origin, worldDirection(pattern, r, c, s), range, roi, params, terrain, weights);
    out.gain += w.gain;
    out.voxels += w.voxels;
  }
  return out;
}

}  // namespace vantage::kernels
