// The ground-visible bound B (SPEC §4b; docs/ground_bound.md): the share of the object's coverage
// samples that at least one standing pose of a ground robot can see at all. No planner can cover
// more (up to sampling noise), so c_p / B says how much of what could be seen a mission saw.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/engine/coverage.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/scene.hpp"

namespace vantage {

/// Parameters of the bound. Defaults: SPEC §4b, the sensor of LidarOptions and the robot of
/// planners::TraversabilityOptions / ElevationMapOptions.
struct GroundBoundOptions {
  /// Pose grid spacing, m (SPEC §4b: ≤ 1 m). Halving it changes B by < 0.5 points on the corpus
  /// (docs/ground_bound.md).
  double grid = 1.0;
  /// How far beyond the ROI's footprint poses stand, m; <= 0: max(min_reach, reach_per_height ·
  /// object height). A taller object is seen whole only from farther out (its top at the sensor's
  /// highest elevation, 55°, from 0.7 × its height), and occluders nearer the ground hide more from
  /// near poses.
  double reach = 0.0;
  double min_reach = 8.0;         ///< m: the reach of a low object (a car), where doubling it changes nothing
  double reach_per_height = 1.5;  ///< reach per metre of object height (docs/ground_bound.md)
  /// The sensor: mount height, beam elevations and roll range (any yaw), range.
  double mount_height = LidarOptions{}.mount_height;
  double min_elevation_deg = LidarOptions{}.min_elevation_deg;
  double max_elevation_deg = LidarOptions{}.max_elevation_deg;
  double roll_deg = 40.0;  ///< the base rolls ±this (LidarOptions' roll_start_deg / roll_end_deg)
  double max_range = LidarOptions{}.max_range;
  /// The robot's footprint: a disc of this radius (TraversabilityOptions::footprint_radius) that must
  /// hold no surface between step_height and clearance above the ground (the critical step and the
  /// elevation map's overhang clearance).
  double footprint_radius = 0.45;
  double step_height = 0.12;
  double clearance = 0.90;
  /// The coverage samples (SPEC §4: 2 cm, 4.3 cm, the missions' sampling seed).
  CoverageOptions coverage{};
  /// How far beyond the 4.3 cm the first hit may lie short of a sample, m: three standard deviations
  /// of the range noise (LidarOptions::range_noise_sigma). c_p's cloud is noisy, and a return whose
  /// noise carries it past the surface it hit observes samples up to 4.3 cm + its noise behind that
  /// surface: with the 4.3 cm alone the built-in car's bound lies 8 points under a measured c_p,
  /// and noise-free missions stay under it (docs/ground_bound.md). 0 gives SPEC §4b's figure.
  double noise_margin = 3.0 * LidarOptions{}.range_noise_sigma;
  /// At most this many samples are tried: every k-th of the c_p sampling (k = ceil(N / this)),
  /// which are themselves uniform random points, so B is estimated from a uniform subset with a
  /// standard error of sqrt(B (1 − B) / n) (< 0.08 points at 400 000); 0: every sample. The large
  /// corpus buildings have 2–7 M samples, and an unseen sample costs a ray per pose.
  std::size_t max_samples = 400000;
  int threads = 0;  ///< <= 0: all hardware threads; the result does not depend on it

  /// Throws vantage::InputError for a non-positive grid, spacing or range, or non-finite values.
  void validate() const;
  /// The reach used for `scene` (the explicit one, or the rule above).
  [[nodiscard]] double reachFor(const Scene& scene) const;
};

/// The bound and how it was reached.
struct GroundBound {
  double bound = 0.0;            ///< B = seen / samples, in [0, 1]
  std::size_t samples = 0;       ///< samples tried (every stride-th of the c_p sampling)
  std::size_t seen = 0;          ///< samples some pose sees
  std::size_t ground_truth = 0;  ///< N_GT, the c_p sampling (CoverageEvaluator's) they are taken from
  std::size_t stride = 1;        ///< every stride-th sample is tried
  double standard_error = 0.0;   ///< sqrt(B (1 − B) / samples) when stride > 1, else 0
  double reach = 0.0;            ///< m, as used
  std::size_t grid_nodes = 0;    ///< nodes of the pose grid over the ROI footprint + reach
  std::size_t walkable = 0;      ///< nodes with ground under them and a free footprint
  std::size_t poses = 0;         ///< walkable nodes reachable from the start: the standing poses
  std::uint64_t rays = 0;        ///< visibility rays cast (the cost)
  std::vector<Eigen::Vector3d> sensors;  ///< the poses' sensor origins, grid order
  std::vector<bool> visible;     ///< per sample tried: sample i · stride of groundTruth()
  std::array<FacingCoverage, kFacings> by_facing{};  ///< samples and seen ones by facing
};

/// Computes B for a scene (SPEC §4b): the pose grid is aligned on the start pose; a node is a pose
/// when it has ground under it (Scene::groundHeight), its footprint is free, it is not enclosed
/// (everything above and around it at sensor height is wall), and it joins the start's node through
/// neighbouring nodes (8-connected) with free straight walks between them. A sample is seen from a
/// pose when its direction lies within the sweep's elevations (±(max beam elevation + roll)), within
/// range, and the ray towards it meets no surface of the scene before 4.3 cm + noise_margin short of it.
/// Deterministic: the same result for any thread count (each sample's answer is exact and
/// independent of the order in which poses are tried). Throws vantage::InputError for bad options
/// or a start pose whose own footprint is not free.
/// \note Threading guarantees: reentrant; runs in its own arena of options.threads threads.
[[nodiscard]] GroundBound groundVisibleBound(const Scene& scene, const GroundBoundOptions& options = {});

/// A 64-bit key of everything B depends on: the scene's triangles (object and environment), start
/// pose and ground, and the options (threads excepted). The bound's cache files are named by it.
[[nodiscard]] std::uint64_t groundBoundKey(const Scene& scene, const GroundBoundOptions& options);

}  // namespace vantage
