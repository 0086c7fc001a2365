// The active-mapping loop of the paper (Sec. III, Fig. 2; SPEC §1): scan → process → map update →
// elevation and traversability → RRT candidates → information gain and costs → NBV → RRT* path.
// `Mission` is the embedder's API: feed it the sweep taken at a standing pose, get the next goal and
// the path to it. It knows nothing about where sweeps come from (a real LiDAR or the simulator).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/engine/map_builder.hpp"
#include "vantage/engine/mission_result.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scorer.hpp"
#include "vantage/engine/sweep_processing.hpp"
#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/voxel_walk.hpp"
#include "vantage/planners/costs.hpp"
#include "vantage/planners/elevation_map.hpp"
#include "vantage/planners/terrain_planner.hpp"
#include "vantage/planners/traversability.hpp"

namespace vantage {

/// How the next scan pose is chosen. Baselines share the loop, the map and the costs.
enum class PlannerKind {
  kNbv,     ///< argmax utility U_c (Eq. 1): the paper's planner
  kRandom,  ///< a uniformly random RRT candidate (seeded)
  kCircle,  ///< evenly spaced scans on a circle around the ROI: the candidate nearest the next waypoint
};
[[nodiscard]] PlannerKind parsePlannerKind(const std::string& name);
[[nodiscard]] std::string plannerKindName(PlannerKind kind);

/// Every knob of the loop except the sensor. Defaults are SPEC's; each carries its source.
struct MissionOptions {
  std::uint64_t seed = 1;  ///< `mission.seed`: every random stream derives from it (SPEC §5)
  int threads = 0;         ///< `mission.threads`: <= 0 all hardware threads; outputs do not depend on it
  int max_scans = 40;      ///< `mission.max_scans`: scan budget (issue default 40)
  PlannerKind planner = PlannerKind::kNbv;  ///< `mission.planner`
  double circle_radius = 0.0;               ///< `mission.circle.radius`, m; 0: ROI half-diagonal (xy) + 1 m
  int circle_scans = 8;                     ///< `mission.circle.scans`: waypoints on the circle
  double sensor_height = 0.70;              ///< `mission.sensor_height`, m above the ground (SPEC §1 step 1)
  double object_min_height = 0.30;  ///< `cost.position.object_min_height`, m: occupied voxels this far above
                                    ///< the robot's ground count as the object for d_object (the ground
                                    ///< inside the ROI is occupied too and must not repel every candidate)
  /// `elevation.stance_radius`, m: ground the robot knows it stands on, added to the elevation map at each
  /// scan pose at the feet's height. The LiDAR cannot see it: along the roll axis the nearest ground return
  /// is ~2.6 m ahead (0.70 m / tan 15°), sideways ~0.5 m. 0.8 m = the 0.45 m footprint plus the
  /// traversability filters' windows (planners::ElevationMap::addGroundDisc), so the standing pose is
  /// valid and joined to the seen ground.
  double stance_radius = 0.8;
  /// `map.clear_robot_volume`: after each scan, the robot's own volume (a cylinder of the footprint
  /// radius from `robot_volume_floor` above its ground to the sensor) is observed free (insertFreeCylinder):
  /// the LiDAR cannot see under itself, and the cone it leaves unknown would otherwise draw the
  /// transparent model's rays for the rest of the mission.
  bool clear_robot_volume = true;
  /// `map.robot_volume_floor`, m above the ground: the cylinder starts here, clear of the ground's
  /// occupied voxels (two voxels at 5 cm with 3 cm range noise).
  double robot_volume_floor = 0.10;
  /// `rrt.recovery_radius`, m: when the map calls the standing pose invalid, plan from the nearest valid
  /// pose this close (a sidestep), instead of ending the mission.
  double recovery_radius = 1.0;
  double map_resolution = 0.05;       ///< `map.resolution`, m (SPEC §1 step 3)
  SweepProcessingOptions processing;  ///< `processing.*` (SPEC §1 step 2)
  /// `map.*` (SPEC §1 step 3), with void rays clearing free space up to the candidates' ray length
  /// (SPEC §2b: the paper's "future version"; 20 m = `ig.max_range`): sky seen through the ROI is free,
  /// so the transparent model stops paying for the air above an object.
  /// Returns beyond the ROI clear the ROI cells their rays cross (`map.clear_through_roi`): OctoMap's
  /// bounding-box limit drops such a return whole, so the ground hits round the object, most of a
  /// sweep, never cleared the ROI's low margin and every later view paid for it again.
  InsertOptions insert = {-1.0, true, 20.0, true};
  ScoreOptions ig;  ///< `ig.*` (SPEC §2)
  /// `ig.ground_occludes` (SPEC §2b): candidate rays end where they pass below the terrain the robot
  /// knows (its elevation map's floor), so the ROI's slab under the ground adds nothing.
  bool ground_occludes = true;
  /// `ig.ground_margin`, m: how far below the known floor a ray must pass to be cut. 0, the default, is
  /// SPEC §2b's rule (a ray ends where it passes below the known terrain): with a margin, a ray aimed
  /// at a patch of ground no return has marked occupied crosses the margin's never-observed voxels
  /// (1.04 nats for two voxels) that no scan can resolve.
  double ground_margin = 0.0;
  /// `ig.ground_beyond_roi`: the terrain that ends rays also covers the elevation window beyond the
  /// ROI, as the heights seen there (terrainFromElevation's `beyond_roi`): walls the window has seen
  /// outside the ROI hide what lies behind them. false: only the ROI's floor. On by default: on the
  /// facade a candidate behind the building no longer sees through its back wall (docs/RESULTS.md),
  /// and on every other built-in scene the missions of seeds 1-5 are the same as without it.
  bool ground_beyond_roi = true;
  /// `ig.frontier_weight.fit_roi` / `.fit_margin`: the frontier weight's far range (`ig.frontier_weight.far`)
  /// is at most the radius of the ROI's bounding sphere plus `fit_margin` metres. The weight says a ray at
  /// range r stands for r²·Ω of surface, so a farther view of the same unknown space is worth more, up to
  /// the range where one sweep stops covering a surface densely (10 m). A view farther from the object than
  /// the object's own size sees no more of it, only more thinly and at more grazing angles, and never the
  /// undersides a nearer view looks up at: on a car-sized ROI the weight then drew the views 6–17 m away
  /// where a circle at 3 m covers more (docs/RESULTS.md). On by default: it lifts the car, the SUV and the
  /// helicopter and leaves every larger built-in scene as it was (their ROI's radius + 1 m exceeds 10 m).
  /// false: the far range alone.
  bool frontier_fit_roi = true;
  double frontier_fit_margin = 1.0;  ///< `ig.frontier_weight.fit_margin`, m, >= 0
  /// `ig.unresolved.*` (SPEC §2b, "unresolved voxels"): after each scan, the voxels of the unknown band
  /// that the scan's own pose, scored as a candidate on the rays the rolling sweep samples
  /// (kernels::rollScanCovers), reaches with visibility >= `min_visibility` and that the scan left
  /// unknown have their information multiplied by `factor`, and are opaque to later candidates'
  /// rays. A view that promised them and did not deliver (holes in a surface the map shows, the
  /// ground's unseen layer) and what lies behind them (an object's closed interior) then stop drawing
  /// the next views. factor 1 turns it off.
  struct Unresolved {
    double factor = 1.0;          ///< `ig.unresolved.factor`, in (0, 1]
    double min_visibility = 0.5;  ///< `ig.unresolved.min_visibility`, in (0, 1]
  } unresolved;
  /// `ig.surface_frontier.*` (SPEC §2b, "surface frontier"): the unknown voxels where a seen surface
  /// continues into the unseen (kernels::surfaceFrontierVoxels: next to an occupied voxel at least
  /// `min_height` above the known floor and to observed free space) weigh `weight` × their information
  /// at every decision. The object's unseen surface lies there; the unknown behind a seen surface and
  /// the open unknown away from it keep weight 1. weight 1 turns it off. Below 1 such voxels are
  /// also opaque (kernels::InformationWeights): 0 closes the rims and holes of every seen surface.
  struct SurfaceFrontier {
    double weight = 1.0;      ///< `ig.surface_frontier.weight`, >= 0
    double min_height = 0.15;  ///< `ig.surface_frontier.min_height`, m above the floor, >= 0
  } surface_frontier;
  planners::ElevationMapOptions elevation;         ///< `elevation.*` (SPEC §1 step 4)
  planners::TraversabilityOptions traversability;  ///< `traversability.*` (SPEC §1 step 5)
  /// `traversability.body_check`: inside the ROI, a cell is unsafe where the occupancy map holds an occupied
  /// or never-observed voxel between `body_floor_gap` and `body_height` above its floor
  /// (obstructedCells): the elevation map alone would send the robot under a car body whose underside it
  /// cannot see. Needs the robot's own volume cleared (clear_robot_volume), or its own pose is obstructed.
  bool body_check = true;
  double body_floor_gap = 0.15;  ///< `traversability.body_floor_gap`, m: above the ground's voxels and a kerb
  double body_height = 0.70;     ///< `traversability.body_height`, m: the robot up to its sensor (SPEC §1)
  planners::PlannerOptions planning;  ///< `rrt.*` (SPEC §1 steps 6, 9)
  planners::CostOptions cost;         ///< `cost.*` (SPEC §3)
  /// `goals.*`: view goals beyond the elevation window. The RRT's candidates lie in the robot-centred
  /// window (12 m), so an object side that is farther away (the far side of a helicopter seen from one
  /// side, most of a building larger than the window) has no candidate. Each decision also scores goals on
  /// rings around the ROI; when the best of them has a higher utility than every RRT candidate, the robot
  /// walks towards it: it takes an RRT candidate that brings it closer to that goal round the ROI (a
  /// transit scan) and decides again there. U_best, and so the termination rule, counts the goals too.
  struct Goals {
    bool enabled = true;       ///< `goals.enabled`
    double near_offset = 2.0;  ///< `goals.near_offset`, m beyond the ROI's xy rectangle: the inner ring
    double far_offset = 5.0;   ///< `goals.far_offset`, m: the outer ring (<= 0: one ring)
    double spacing = 2.0;      ///< `goals.spacing`, m between goals along a ring (at most `max` in all)
    int max = 48;              ///< `goals.max`: most goals per decision (spacing grows to fit)
    /// `goals.advantage`: a goal is walked to only when its utility exceeds this times the best RRT
    /// candidate's: a transit scan is a scan spent on the way.
    double advantage = 1.5;
    /// `goals.keep_advantage`: the goal of the last transit (with `commit`) is kept while its utility
    /// exceeds this times the best RRT candidate's: a hysteresis below `advantage`, so a transit is not
    /// dropped half-way round the object when a scan on the way lowers the goal's utility a little
    /// (with `behind_cost`, for instance, by turning the robot so that the goal lies behind it). `advantage`: none.
    double keep_advantage = 1.5;
    /// `goals.min_progress`, m: a transit must bring the robot at least this much closer to its goal.
    double min_progress = 1.0;
    /// `goals.transit_share`: the step of a transit is the RRT candidate of highest utility among those
    /// that make at least this share of the largest progress towards the goal (and min_progress), so
    /// that the scan on the way sees what it can. 1: the candidate nearest the goal.
    double transit_share = 1.0;
    /// `goals.around`: progress towards a goal is measured walking round the ROI (along the inner
    /// ring's rectangle, plus the distance off it), not in a straight line, which would lead the
    /// robot into the wall between it and a goal on the far side. false: straight-line distance.
    bool around = true;
    /// `goals.geodesic`: progress towards a goal counts the walk over a map of where the robot has
    /// seen it can walk (WalkMap: the traversability windows of every scan, kept beyond the window;
    /// ground never seen counts as walkable), and a goal that map shows no walk to is not scored.
    /// Overrides `around`: the walk round the ROI's ring runs through whatever stands on the ring (the
    /// building behind a facade), where this walk goes round what has been seen of it.
    bool geodesic = false;
    double walk_cell = 0.25;  ///< `goals.walk_cell`, m: the walk map's cell
    /// `goals.commit`: keep walking to the goal of the last transit while it still qualifies, rather
    /// than to whichever goal now scores best: goals of near-equal utility on the far side would
    /// otherwise alternate and the robot shuttle between their routes.
    bool commit = true;
    /// `goals.record_progress`: over an unbroken run of transits, a step towards a goal must bring
    /// the robot `min_progress` closer to it than the closest step of that run towards the same goal,
    /// not only closer than where the robot stands. Two goals whose routes lead opposite ways round
    /// the ROI (or one the robot cannot reach) otherwise take turns, and the robot walks to and fro
    /// between two poses for the rest of the mission. With it every transit step sets a record, so a
    /// run of transits ends. A view of the window's own (a decision that is not a transit) ends the run.
    bool record_progress = true;
    /// `goals.behind_cost`: charge a goal `cost.behind` when it lies behind the robot, as an RRT
    /// candidate is. false: a goal is several steps away and its walk ends facing its own way; the
    /// heading the last scan left the robot in says nothing about it, and charging it makes the goal
    /// of a transit flip with the heading each scan happened to end in.
    bool behind_cost = false;
    /// `goals.scan_transits`: scan at every transit step (the robot decides again only after a scan).
    /// false: a transit step is walked, not scanned; the robot decides again there on the same map
    /// (the window, candidates and goals round the step) and scans where a decision keeps a view of
    /// its own window, or at the step after `max_hops` such steps. A scan taken on the way mostly sees
    /// what the scans before it saw. false by default, with `reach` (docs/RESULTS.md, "Walks to far
    /// views, scanned at the goal").
    bool scan_transits = false;
    int max_hops = 6;  ///< `goals.max_hops`: transit steps walked without a scan, at most
    /// `goals.reach` (with `scan_transits` false): after the first step the robot does not decide
    /// again on the way; it steps to the candidate nearest the goal (round the ROI) until the goal
    /// stands on ground its window has seen, and scans at the candidate nearest the goal. Each step
    /// then costs a tree of candidates, not a scoring. Where no candidate brings it min_progress
    /// closer (the seen ground ends short of the goal), it scans where it stands. On by default: the
    /// scans on the way to a far view were the small objects' last loss, and on the facade the walks
    /// reach the views beyond its ends that the scanned steps never did.
    bool reach = true;
    /// `goals.stall_view` (with `reach`): what the robot does where a walk to a goal stalls (no
    /// candidate brings it min_progress closer). Stop: it scans where it stands. Always: it takes the
    /// best view of the window from there, by the utility of the candidates grown where it stands.
    /// Inside: the best view where the stop lies inside the inner ring's rectangle (the ROI's grown by
    /// `near_offset`), a scan where it stands elsewhere. Blocked: the best view only where, besides,
    /// the straight way from the stop to the ring's nearest side runs through what the map holds
    /// occupied at body height (ringSideBlocked()). Outside the ring a stall is where the seen ground
    /// ends, and a scan there shows the next stretch of the way round the object. Inside it the
    /// distance round the ROI projects the robot onto the ring's nearest side; where that side lies
    /// beyond the object (under a colonnade, the building's back) a walk into the object counts as
    /// progress, the stall is against the object and its scan a close look at what the robot already
    /// saw. Blocked by default: it changes only the facade's missions of the built-ins and scene
    /// files (+0.92 points after 40 scans, the paper's 11-scan budget met), where the other rules cost
    /// house1 and the SUV coverage (docs/RESULTS.md, "Where a walk stalls").
    enum class StallView { kStop, kBlocked, kInside, kAlways } stall_view = StallView::kBlocked;
  } goals;
  /// `termination.*` (Eq. 10). Relative form so one value serves objects of every size: stop when U_best
  /// falls below 20 % of the first decision's on `patience` consecutive decisions. Under the default
  /// model U_best of one decision is noisy (seed 1, helicopter: 0.18 at scan 10 with 77.8 % coverage,
  /// then 0.20–0.34 while coverage rose to 86 %), so a single low decision does not end the mission.
  planners::TerminationRule termination{0.0, 0.20};
  int termination_patience = 3;  ///< `termination.patience`: consecutive decisions below the threshold
  /// `termination.growth`: the growth rule holds on a decision when its scan added fewer surface cells
  /// (ScanRecord::new_surface_cells) than this share of those found so far; 0 disables.
  double termination_growth = 0.01;
  /// `termination.combine`: how the utility rule (Eq. 10) and the growth rule make a decision meet the
  /// termination rule. All (the default): every enabled rule must hold, so a mission ends where the
  /// model predicts little *and* the scans find little; a stall the model still values, or a
  /// prediction fallen low while scans still find surface, goes on. Any: either rule. With no rule
  /// enabled a mission never ends before its budget.
  enum class Combine { kAll, kAny } termination_combine = Combine::kAll;
  /// `termination.transits`: whether a decision that walks towards a view goal beyond the window can
  /// meet the termination rule. false (the default): it never does. A transit is the planner finding
  /// more to see elsewhere, and the scans on the way, by design, find little: with them counted the
  /// SUV's seed 5 ended after 9 scans at 62.8 %, half-way round to its unseen side.
  bool termination_transits = false;
  /// `termination.spread`: while the termination rule holds on a decision and its patience has not run
  /// out, the mission takes, instead of the best utility, the view whose bearing from the ROI's centre
  /// lies farthest from every scan's so far (among the RRT's candidates and the view goals, walked to
  /// by the transit rule on those bearings). The map then promises nothing more, and what is left of
  /// the object (edges, undersides, detail finer than a voxel) is what a new direction sees. On by
  /// default: over seeds 1–5 it puts the NBV above the circle of as many scans on the car and the SUV,
  /// narrows the helicopter's gap to 0.06 points and leaves the facade and the hall unchanged
  /// (docs/RESULTS.md).
  bool termination_spread = true;
  double termination_cell = 0.2;  ///< `termination.cell`: side of the surface cells, m
  double walk_speed = 0.5;       ///< `time.walk_speed`, m/s (SPEC §4)
  double scan_duration = 20.0;   ///< `time.scan_duration`, s per scan action (SPEC §4)
};

/// The scorer options a mission over `roi` scores with: `options.ig` with `options.threads`, and with
/// `ig.frontier_weight.fit_roi` the far range at most the radius of the ROI's bounding sphere (half its
/// diagonal) plus `fit_margin`, the near range at most the far one.
[[nodiscard]] ScoreOptions missionScoreOptions(const MissionOptions& options, const Aabb& roi);

/// The view goals of one decision (MissionOptions::Goals): the ROI's xy rectangle grown by each ring's
/// offset, sampled evenly along its perimeter (at least `spacing` apart, `max` goals in all) from its
/// lower-left corner anticlockwise, each goal facing the ROI's centre. The mission keeps those outside
/// the traversability window or on ground it has not seen.
[[nodiscard]] std::vector<Pose2> viewGoalRings(const Aabb& roi, const MissionOptions::Goals& goals);

/// Whether p lies strictly inside the ROI's xy rectangle grown by `offset` (the inner ring of view
/// goals for offset = goals.near_offset), where distanceAroundRoi() projects p onto the nearest side.
[[nodiscard]] bool insideRoiRing(const Aabb& roi, double offset, const Eigen::Vector2d& p) noexcept;

/// The point of the inner ring's rectangle (the ROI's xy rectangle grown by `offset`) that
/// distanceAroundRoi() places p at: the nearest point of its boundary; for p strictly inside, the foot
/// of the perpendicular on the nearest side (ties to the lower side in the order y = min, x = max,
/// y = max, x = min).
[[nodiscard]] Eigen::Vector2d ringPointOf(const Aabb& roi, double offset, const Eigen::Vector2d& p) noexcept;

/// Whether the straight way from p to ringPointOf(p) runs through a voxel `map` holds occupied, looked
/// up every half voxel along it at `floor_z` + 0.35, 0.65 and 0.95 m (the robot's body above its floor):
/// a stop inside the ring whose nearest side lies beyond the object. False for p on or outside the
/// ring's rectangle.
[[nodiscard]] bool ringSideBlocked(const OccupancyMap& map, const Aabb& roi, double offset,
                                   const Eigen::Vector2d& p, double floor_z);

/// The walk from a to b round the ROI (`goals.around`): along the boundary of the ROI's xy rectangle
/// inflated by `offset`, the shorter way, between the boundary points nearest a and b, plus the
/// difference of their distances from the boundary. Symmetric; 0 for a == b.
[[nodiscard]] double distanceAroundRoi(const Aabb& roi, double offset, const Eigen::Vector2d& a,
                                       const Eigen::Vector2d& b);

/// What a run of transits carries from one decision to the next.
struct TransitMemory {
  std::optional<Eigen::Vector2d> committed_goal;  ///< the last transit's goal (goals.commit)
  /// goals.record_progress: per goal of the current run of transits (x, y), the closest its steps came.
  std::vector<std::array<double, 3>> records;
};

/// What a decision acts on: the RRT candidate to walk to and, for a transit, the goal it walks towards.
struct TransitChoice {
  std::size_t step = 0;
  std::optional<std::size_t> goal;
};

/// The transit rule of MissionOptions::Goals. `poses` are the decision's `n_candidates` RRT candidates
/// followed by its goals, `u` their utilities and `best` the index of the largest. When `best` is a
/// candidate, the decision acts on it. When it is a goal, the goals are tried from the highest utility
/// (the committed goal first): one qualifies when its utility exceeds `advantage` (`keep_advantage`
/// for the committed one) times the best candidate's and a candidate stands `min_progress` closer to
/// it by `distance` than the robot (and, with `record_progress`, than the run's closest step towards
/// it); the step is then the best of the candidates making `transit_share` of the largest progress.
/// No goal qualifying, the decision acts on the best candidate. `memory` is updated: a decision that
/// is not a transit ends the run. Throws vantage::InputError when the sizes do not match.
[[nodiscard]] TransitChoice chooseTransit(const std::vector<Pose2>& poses, std::size_t n_candidates,
                                          const std::vector<double>& u, std::size_t best, const Pose2& robot,
                                          const MissionOptions::Goals& goals,
                                          const std::function<double(const Pose2&, const Eigen::Vector2d&)>& distance,
                                          TransitMemory& memory);

/// termination.spread's measure: for each pose, the angle (radians, in [0, π]) between its bearing from
/// `centre` and the nearest bearing of the `scans` (π when there are none). Bearings are atan2 of the
/// xy offset from the centre.
[[nodiscard]] std::vector<double> bearingSeparation(const std::vector<Pose2>& poses,
                                                    const std::vector<Pose2>& scans,
                                                    const Eigen::Vector2d& centre);

/// What the mission decided after a scan.
struct MissionStep {
  enum class Outcome {
    kGoal,          ///< walk `path` to `goal` and scan again
    kConverged,     ///< U_best < u_thres (Eq. 10)
    kScanBudget,    ///< max_scans reached
    kNoCandidates,  ///< the RRT found no valid candidate (robot boxed in or on unknown ground)
    kNoPath,        ///< RRT* found no path to the chosen candidate
  };
  Outcome outcome = Outcome::kNoCandidates;
  Pose2 goal;
  std::vector<Pose2> path;  ///< from the robot's pose to goal, both included
  ScanRecord record;        ///< this scan and its decision (coverage left NaN)
  std::vector<CandidateRecord> candidates;
  [[nodiscard]] bool done() const noexcept { return outcome != Outcome::kGoal; }
};
[[nodiscard]] std::string outcomeName(MissionStep::Outcome outcome);

/// What a Mission remembers beyond its scans: everything Mission::replayScan does not rebuild from
/// the sweeps (SPEC §5: the random streams derive from the seed and the scan number, so they need no
/// state). Mission::state() takes it; Mission::restoreState() sets it after the replay.
struct MissionState {
  std::optional<double> first_best_utility;      ///< the termination rule's reference (Eq. 10)
  int low_decisions = 0;                         ///< consecutive decisions that met the rule
  std::optional<Eigen::Vector2d> committed_goal;  ///< the last transit's goal (goals.commit)
  /// goals.record_progress: per goal of the current run of transits (x, y), the closest its steps came.
  std::vector<std::array<double, 3>> transit_records;
  int circle_next = 0;                           ///< circle baseline: waypoints taken
  /// ig.unresolved's information weights, in Morton order.
  std::vector<std::pair<kernels::VoxelIndex, double>> unresolved;
};

/// The loop, one scan at a time.
/// \note Threading guarantees: none for the object (one mission per thread); internally parallel
/// inside its own ThreadArena, with outputs identical for any thread count (SPEC §5).
class Mission {
 public:
  /// `roi` is the object's approximate box plus margin, known in advance (SPEC §1 step 3).
  /// Throws vantage::InputError for invalid options or ROI.
  Mission(const MissionOptions& options, const Aabb& roi);
  ~Mission();
  Mission(Mission&&) noexcept;
  Mission& operator=(Mission&&) noexcept;

  /// Integrates the raw sweep taken standing at `pose` (map frame) and plans the next view.
  /// Throws vantage::InputError for a non-finite pose or sweep origin.
  [[nodiscard]] MissionStep addScan(const Sweep& sweep, const Pose2& pose);

  /// Integrates a sweep as addScan() does (map, cloud, elevation map and traversability) without
  /// planning: a mission resumed from a checkpoint replays its scans so, then restoreState(). After
  /// replaying the sweeps of scans 1..n at their poses and restoring the state() taken after scan n's
  /// decision, the next addScan() gives what it gives in the mission that was never interrupted.
  void replayScan(const Sweep& sweep, const Pose2& pose);
  [[nodiscard]] MissionState state() const;
  /// Throws vantage::InputError for a state this mission cannot hold (negative counters).
  void restoreState(const MissionState& state);

  [[nodiscard]] const OccupancyMap& map() const noexcept;
  /// Accumulated processed cloud (what went into the map), map frame.
  [[nodiscard]] const PointCloud& cloud() const noexcept;
  /// Processed points of the last scan.
  [[nodiscard]] const PointCloud& lastProcessed() const noexcept;
  [[nodiscard]] const std::vector<Pose2>& visited() const noexcept;
  /// The current elevation/traversability window as a picture layer.
  [[nodiscard]] TerrainLayer terrainLayer() const;
  [[nodiscard]] const MissionOptions& options() const noexcept;
  [[nodiscard]] std::size_t raysPerCandidate() const noexcept;
  /// The options the mission's scorer scores with (missionScoreOptions of its options and ROI).
  [[nodiscard]] const ScoreOptions& scoreOptions() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
