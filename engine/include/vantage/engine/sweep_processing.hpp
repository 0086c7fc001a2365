// Sweep processing (SPEC §1 step 2): voxel-grid downsampling, then radius outlier removal, as a
// LiDAR pipeline does before a sweep is inserted into the map.
#pragma once

#include "vantage/kernels/geometry.hpp"

namespace vantage {

/// Defaults are SPEC §1 step 2's.
struct SweepProcessingOptions {
  double voxel_leaf = 0.02;      ///< voxel-grid leaf, m (SPEC default 0.02 m); <= 0 disables downsampling
  double outlier_radius = 0.10;  ///< radius outlier removal radius, m (SPEC default 0.10 m); <= 0 disables
  int outlier_min_neighbours =
      2;            ///< points with fewer neighbours within the radius are dropped (SPEC default 2)
  int threads = 0;  ///< <= 0: all hardware threads; results do not depend on it
};

/// Downsamples then removes outliers.
/// - Voxel grid (PCL's VoxelGrid rule): voxel = floor(p / leaf) per axis; each occupied voxel gives
///   the centroid of its points (summed in double in input order, stored as float).
/// - Radius outlier removal (PCL's RadiusOutlierRemoval rule): a point is kept when at least
///   outlier_min_neighbours *other* points lie within outlier_radius (distance <= radius).
/// Output order: voxels sorted by (z, y, x) cell index (input order when downsampling is off);
/// outlier removal keeps that order. Deterministic: order and values depend only on the input, never
/// on the thread count. Throws vantage::InputError for non-finite points or options.
/// \note Threading guarantees: reentrant; uses its own TBB arena.
[[nodiscard]] PointCloud processSweep(const PointCloud& points, const SweepProcessingOptions& options = {});

}  // namespace vantage
