// The terrain the robot knows, as the height field that ends candidate rays (SPEC §2b, "The ground
// occludes"): the elevation map's floor under each cell of the ROI, or the nearest known floor where
// that cell was never seen. The scene's own ground model is never read.
#pragma once

#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/terrain.hpp"
#include "vantage/planners/elevation_map.hpp"

namespace vantage {

/// Height field over the ROI's xy extent on the elevation map's cell lattice. Each cell holds the floor
/// height (planners::ElevationMap::floorHeight) at its centre minus `margin`; a cell with no floor takes
/// that of the nearest known cell (4-connected breadth-first fill from every known cell at once, in
/// row-major order, so ties are resolved the same way on every run). `margin` (m, >= 0) lets a ray reach
/// the occupied ground voxels it ends on normally: only rays passing more than `margin` below the known
/// floor are cut. Empty when no cell of the ROI is known.
[[nodiscard]] kernels::TerrainHeightfield terrainFromElevation(const planners::ElevationMap& elevation,
                                                               const Aabb& roi, double margin);

}  // namespace vantage
