// Safety of a walked path against the simulated world: the robot's body (a vertical cylinder of the
// footprint radius, from a gap above the ground up to its height) must not touch the object or the
// surroundings at any state it passes through. The planner never sees the meshes; this is the check
// from outside that what it judged traversable on its elevation map really was.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "vantage/engine/scene.hpp"
#include "vantage/kernels/geometry.hpp"

namespace vantage {

/// The robot's body for the check (`traversability.footprint_radius`, `.body_floor_gap`, `.body_height`).
struct BodyShape {
  double radius = 0.45;     ///< footprint disc, m
  double floor_gap = 0.15;  ///< the body starts this far above the ground under it, m (kerbs and steps below)
  double height = 0.70;     ///< and ends this far above it, m
};

/// What check() found along a path.
struct PathSafety {
  std::size_t states = 0;      ///< states checked (the path's states and points every `step` between them)
  std::size_t collisions = 0;  ///< states whose body touches a mesh
  /// Smallest horizontal gap between the body and a mesh part inside its height band over all states,
  /// m: negative where the footprint disc overlaps one (by that much); the checker's reach when nothing
  /// is nearer. Only faces count, not the solid behind them: a path into a closed object collides
  /// where the disc crosses its faces.
  double min_clearance_m = 0.0;
};

/// Exact clearance of the body against the triangles of the object and every surroundings part
/// (walkable parts too: their faces below the body's band do not count, their sides do). Each
/// triangle is clipped to the band's heights and its projection's distance to the body's axis taken,
/// so the result is exact up to floating point; triangles are found through a 2-D grid.
/// \note Threading guarantees: immutable after construction; const members may be called concurrently.
class PathSafetyChecker {
 public:
  /// Throws vantage::InputError for a non-positive or non-finite radius or reach, or a band with
  /// height <= floor_gap.
  PathSafetyChecker(const Scene& scene, BodyShape body, double reach = 2.0);
  ~PathSafetyChecker();
  PathSafetyChecker(PathSafetyChecker&&) noexcept;
  PathSafetyChecker& operator=(PathSafetyChecker&&) noexcept;

  /// Horizontal gap between the body standing at (x, y) (on scene.groundHeight there) and the nearest
  /// mesh part inside its band: distance from the axis minus the radius, capped at the reach. Where
  /// there is no ground under (x, y), the reach.
  [[nodiscard]] double clearance(double x, double y) const;

  /// Checks the states of path and points at most `step` apart on the straight segments between them.
  /// Throws vantage::InputError for a non-positive or non-finite step.
  [[nodiscard]] PathSafety check(const std::vector<Pose2>& path, double step = 0.05) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
