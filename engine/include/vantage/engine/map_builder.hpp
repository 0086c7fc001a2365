// Map building (SPEC §1 step 3): inserting a processed sweep into the occupancy map with exactly
// the semantics of OctoMap's OcTree::insertPointCloud (free cells along each ray, the end cell
// occupied, a cell that is both in one update counts as occupied, ROI as the bounding-box limit),
// but with the free and occupied key sets computed in parallel and applied to the tree once.
#pragma once

#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/geometry.hpp"

namespace vantage {

struct InsertOptions {
  double max_range = -1.0;  ///< OctoMap's maxrange: < 0 means unlimited (OctoMap default)
  bool clear_void_rays =
      false;  ///< `map.clear_void_rays` (SPEC default false: void rays do not update the map)
  double void_ray_range = 10.0;  ///< `map.void_ray_range`, m: free space cleared along void rays when enabled
  bool clear_through_roi =
      false;  ///< `map.clear_through_roi`: returns beyond the ROI clear the ROI cells their rays cross
  bool lazy_eval = false;  ///< OctoMap's lazy_eval: skip inner-node updates (then call updateInnerOccupancy)
  int threads = 0;         ///< <= 0: all hardware threads; the resulting tree does not depend on it
};

/// Inserts sweep.points from sweep.origin into map; bit-identical (keys, log-odds bits, structure,
/// node count, .ot bytes) to map.tree().insertPointCloud(cloud, origin, max_range, lazy_eval,
/// discretize=false) for the returns, the ROI acting as OctoMap's bounding-box limit. With
/// clear_void_rays, each void direction d also frees the cells OctoMap's computeRayKeys gives from the
/// origin to origin + void_ray_range * d (only those inside the ROI when one is set); occupied wins.
/// With clear_through_roi and an ROI, a return beyond the ROI (which OctoMap's bounding-box limit
/// ignores whole) frees the keys of its ray inside the ROI, as a void ray does, within max_range;
/// its end cell is outside and stays untouched.
/// Precondition for bit-identity: no node of the tree passed in is collapsible, as holds for any tree
/// built by non-lazy insertions (an empty map, or earlier calls of this or of OctoMap's).
/// With change detection enabled on the tree, keys are applied through OcTree::updateNode one by one.
/// Throws vantage::InputError for a non-finite origin, point or void direction, a NaN max_range or a
/// non-positive void_ray_range when clearing.
/// With `changes`, the bricks of every key updated are appended to it (MapChanges).
/// \note Threading guarantees: modifies map; no other access to map may overlap the call.
void insertSweep(OccupancyMap& map, const Sweep& sweep, const InsertOptions& options = {},
                 MapChanges* changes = nullptr);

/// Observes the robot's own volume as free space: one OctoMap miss (updateNode(key, false)) for every
/// voxel whose centre lies in the vertical cylinder of `radius` about (x, y) between z0 and z1 and inside
/// the map's ROI (when one is set), in key order. A LiDAR on the robot's back cannot see below itself
/// (SPEC §1: nothing under −55°), so without this a cone of never-observed space stays under every scan
/// pose, and other candidates' rays see it as unknown frontier that no scan will ever resolve; the robot
/// standing there is the observation that it is empty. Throws vantage::InputError for non-finite input,
/// a negative radius or z1 < z0. With `changes`, the bricks of the keys updated are appended to it.
/// \note Threading guarantees: modifies map; no other access to map may overlap the call.
void insertFreeCylinder(OccupancyMap& map, double x, double y, double z0, double z1, double radius,
                        MapChanges* changes = nullptr);

}  // namespace vantage
