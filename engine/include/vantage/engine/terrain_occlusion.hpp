// The terrain the robot knows, as the height field that ends candidate rays (SPEC §2b, "The ground
// occludes"): the elevation map's floor under each cell of the ROI, or the nearest known floor where
// that cell was never seen. The scene's own ground model is never read.
#pragma once

#include <cstdint>
#include <vector>

#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/terrain.hpp"
#include "vantage/planners/elevation_map.hpp"

namespace vantage {

/// Height field over the ROI's xy extent on the elevation map's cell lattice. Each cell holds the floor
/// height (planners::ElevationMap::floorHeight) at its centre minus `margin`; a cell with no floor takes
/// that of the nearest known cell (4-connected breadth-first fill from every known cell at once, in
/// row-major order, so ties are resolved the same way on every run). `margin` (m, >= 0) lets a ray reach
/// the occupied ground voxels it ends on normally: only rays passing more than `margin` below the known
/// floor are cut. Empty when no cell of the ROI is known (nor, with `beyond_roi`, of the window).
///
/// `beyond_roi` (`ig.ground_beyond_roi`): the field also covers the elevation window where it reaches
/// beyond the ROI, with the height of each column seen there (ElevationMap::height: the top of a wall,
/// not its foot) and no terrain (kNoTerrain) where nothing was seen; the ROI's cells are filled only
/// from the ROI's, so over the ROI the field is the one without it. The occupancy map holds only the
/// ROI, so without it a wall outside the ROI (the back of the building a facade belongs to) hides
/// nothing from a candidate standing behind it, and its rays cross the wall into the ROI.
[[nodiscard]] kernels::TerrainHeightfield terrainFromElevation(const planners::ElevationMap& elevation,
                                                               const Aabb& roi, double margin,
                                                               bool beyond_roi = false);
/// The height of a cell with no terrain: below anything a ray passes.
inline constexpr float kNoTerrain = -1e30f;

/// The body check of the terrain (planners::TraversabilityMap's `obstructed` mask) over the elevation
/// map's current window: a window cell is obstructed when its column inside the ROI, from `floor_gap`
/// above its floor (ElevationMap::floorHeight) to `body_height` above it, holds a voxel of `map` that is
/// occupied or was never observed. The 2.5-D heights only know what the sweeps hit: the ground seen
/// under a car body through the gap beneath it looks like open ground, but the robot (0.70 m to its
/// sensor) cannot pass there. Cells outside the ROI, or without a floor, are left to the elevation map.
[[nodiscard]] std::vector<std::uint8_t> obstructedCells(const planners::ElevationMap& elevation,
                                                        const OccupancyMap& map, const Aabb& roi,
                                                        double floor_gap, double body_height);

}  // namespace vantage
