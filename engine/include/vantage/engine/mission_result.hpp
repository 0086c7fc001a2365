// What a mission produced, scan by scan, and the files that show it: metrics.json, scans.csv,
// path.csv/path.ply, coverage.svg (paper Fig. 5), topdown.svg (paper Fig. 4) and report.html.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage {

/// One scan action and the decision that followed it.
struct ScanRecord {
  int index = 0;              ///< 1-based scan number
  Pose2 pose;                 ///< standing pose of the scan
  double coverage = 0.0;      ///< c_p after inserting this scan (0–1); NaN when not evaluated
  std::size_t returns = 0;    ///< returns of the raw sweep
  std::size_t processed = 0;  ///< points inserted after processing
  /// The object as the map shows it after this scan: occupied ROI voxels above the robot's ground
  /// (`cost.position.object_min_height`), and the coarse cells (`termination.cell`) any scan so far
  /// has shown such a voxel in, with those this scan added: the surface found, for the growth rule.
  std::size_t object_voxels = 0;
  std::size_t surface_cells = 0;
  std::size_t new_surface_cells = 0;
  // Decision after this scan (absent for the last one when the mission ended).
  bool decided = false;
  std::size_t candidates = 0;
  double u_best = 0.0;          ///< utility of the chosen NBV (Eq. 1)
  double gain = 0.0;            ///< G_c of the chosen NBV (Eq. 2)
  double position_cost = 0.0;   ///< P_c of the chosen NBV (Eq. 8)
  double traversal_cost = 0.0;  ///< T_c of the chosen NBV (Eq. 9)
  Pose2 next;                   ///< the chosen NBV
  double path_length = 0.0;     ///< length of the RRT* path walked to it, m
  /// Rays, gains, costs and choice (SPEC §4): the scene update, terrain, scoring and choice of this
  /// scan's decision and of any taken at the hops of its walk (goals.scan_transits off); the hops'
  /// window, traversability and RRT are the planning step's, in t_planning_s only.
  double t_nbv_s = 0.0;
  double t_planning_s = 0.0;    ///< the whole planning step: elevation, traversability, RRT, scoring, RRT*
  bool transit = false;         ///< the best utility was a goal beyond the window (MissionOptions::goals)
  Pose2 far_goal;               ///< that goal, when transit
  /// The termination rule held at this decision: one of the `termination.patience` consecutive
  /// decisions it must hold on (MissionOptions::termination).
  bool rule_held = false;
  /// The view was chosen by `termination.spread` (the bearing farthest from every scan's), not by
  /// its utility; u_best and the costs are still that view's.
  bool spread = false;
  /// The walk towards this decision's goal stalled short of it (no candidate brought the robot
  /// `goals.min_progress` closer): the next scan is where the walk stopped, or with
  /// `goals.stall_view` the best view of the window there.
  bool stalled = false;
  /// The walk stalled and `goals.stall_view` took the best view of the window from the stop: the
  /// next scan is that view, not the stop.
  bool stall_view = false;
};

/// A scan candidate of one decision, for the pictures.
struct CandidateRecord {
  Pose2 pose;
  double utility = 0.0;
  double gain = 0.0;
};

/// A 2.5-D grid layer for the top-down picture: heights (NaN = unknown) and traversability
/// (0 unknown, 1 safe, 2 unsafe), row-major with row 0 at y0.
struct TerrainLayer {
  double x0 = 0.0, y0 = 0.0, cell = 0.1;
  int nx = 0, ny = 0;
  std::vector<float> height;
  std::vector<std::uint8_t> state;
};

struct MissionResult {
  std::string scene;
  std::string gain;     ///< "oa", "rse", ...
  std::string planner;  ///< "nbv", "random", "circle"
  std::uint64_t seed = 0;
  int threads = 0;
  std::vector<ScanRecord> scans;
  std::vector<Pose2> path;    ///< every state walked, in order
  double distance_m = 0.0;    ///< d_t
  /// Walked path against the scene's meshes (PathSafetyChecker with the mission's body): states
  /// checked (every 5 cm), states whose body touches a mesh, and the smallest clearance, m (capped at 2).
  std::size_t path_states = 0;
  std::size_t collisions = 0;
  double min_clearance_m = 0.0;
  double coverage = 0.0;      ///< final c_p (0–1)
  /// The scene's ground-visible bound B (SPEC §4b, 0–1) when the caller computed it, else NaN; the
  /// report and metrics.json then give the normalised coverage c_p / B beside c_p.
  double ground_bound = std::numeric_limits<double>::quiet_NaN();
  std::string terminated_by;  ///< "utility_threshold", "scan_budget", "no_candidates", "no_path", "interrupted"
  double t_all_s = 0.0;       ///< walking + scan actions + measured computation (SPEC §4)
  double t_compute_s = 0.0;   ///< measured computation only
  double t_nbv_s = 0.0;       ///< mean per decision
  double t_planning_s = 0.0;  ///< mean per decision, whole planning step
  std::size_t rays_per_candidate = 0;
  double frontier_far_m = 0.0;  ///< the frontier weight's far range scored with (missionScoreOptions)
  std::size_t candidates = 0;                    ///< candidates per decision (configured N)
  std::vector<CandidateRecord> last_candidates;  ///< of the last decision
  TerrainLayer terrain;                          ///< final elevation/traversability
  Aabb roi;
  TriangleMesh object;  ///< ground truth object, for its outline
};

/// Writes metrics.json, scans.csv, path.csv, path.ply, coverage.svg, topdown.svg and report.html into
/// dir (created). Measured times are the only values that differ between runs of one seed; they
/// are the keys ending in "_s" of metrics.json and the t_* columns of scans.csv.
/// Throws vantage::FileError on failure.
void writeMissionReport(const MissionResult& result, const std::string& dir);

/// A duration as the paper's Table I writes t_all: "mm:ss" (minutes may exceed 59).
[[nodiscard]] std::string formatMinutesSeconds(double seconds);

/// The metrics.json document (SPEC §4 metrics and the run's identity).
[[nodiscard]] std::string missionMetricsJson(const MissionResult& result);

}  // namespace vantage
