// Mission configuration: one table of keys bound to option fields, used both to apply a YAML file
// and to print the documented defaults.
#include "vantage/engine/mission_config.hpp"

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <vector>

#include "vantage/io/candidates_csv.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage {
namespace {

struct Entry {
  std::string key;
  std::string doc;
  std::function<std::string()> get;
  std::function<void(const io::ConfigTree&)> set;
};

class Table {
 public:
  void real(const std::string& key, double& field, const std::string& doc) {
    entries_.push_back({key, doc, [&field] { return io::formatShortest(field); },
                        [&field, key](const io::ConfigTree& t) { field = t.getDouble(key); }});
  }
  template <class Int>
  void integer(const std::string& key, Int& field, const std::string& doc, long min = 0) {
    entries_.push_back({key, doc, [&field] { return std::to_string(field); },
                        [&field, key, min](const io::ConfigTree& t) {
                          const long v = t.getInt(key);
                          if (v < min)
                            throw InputError(t.origin() + ": '" + key + "' must be at least " +
                                             std::to_string(min));
                          field = static_cast<Int>(v);
                        }});
  }
  void boolean(const std::string& key, bool& field, const std::string& doc) {
    entries_.push_back({key, doc, [&field] { return std::string(field ? "true" : "false"); },
                        [&field, key](const io::ConfigTree& t) { field = t.getBool(key); }});
  }
  template <class Enum>
  void choice(const std::string& key, Enum& field, const std::string& doc,
              std::function<Enum(const std::string&)> parse, std::function<std::string(Enum)> name) {
    entries_.push_back({key, doc, [&field, name] { return name(field); },
                        [&field, key, parse](const io::ConfigTree& t) {
                          try {
                            field = parse(t.getString(key));
                          } catch (const InputError& e) {
                            throw InputError(t.origin() + ": '" + key + "': " + e.what());
                          }
                        }});
  }
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

Table makeTable(MissionConfig& c) {
  Table t;
  MissionOptions& m = c.mission;
  t.integer("mission.seed", m.seed, "every random stream of the mission derives from it (SPEC §5)");
  t.integer("mission.threads", m.threads,
            "worker threads; 0 = all hardware threads; outputs do not depend on it", 0);
  t.integer("mission.max_scans", m.max_scans, "scan budget", 1);
  t.choice<PlannerKind>("mission.planner", m.planner, "nbv (the paper's), random or circle (baselines)",
                        parsePlannerKind, plannerKindName);
  t.real("mission.circle.radius", m.circle_radius, "circle baseline radius, m; 0 = ROI half-diagonal + 1 m");
  t.integer("mission.circle.scans", m.circle_scans, "circle baseline: waypoints on the circle", 1);
  t.real("time.walk_speed", m.walk_speed, "walking speed for t_all, m/s (SPEC §4)");
  t.real("time.scan_duration", m.scan_duration, "one scan action for t_all, s (SPEC §4)");

  t.real("processing.voxel_leaf", m.processing.voxel_leaf,
         "voxel-grid leaf, m (SPEC §1 step 2); <= 0 disables");
  t.real("processing.outlier_radius", m.processing.outlier_radius,
         "radius outlier removal radius, m (SPEC §1 step 2)");
  t.integer("processing.outlier_min_neighbours", m.processing.outlier_min_neighbours,
            "neighbours a point needs within the radius (SPEC §1 step 2)", 0);

  t.real("map.resolution", m.map_resolution, "OctoMap resolution, m (SPEC §1 step 3)");
  t.real("map.max_range", m.insert.max_range, "insertion max range, m; < 0 unlimited (OctoMap default)");
  t.boolean("map.clear_void_rays", m.insert.clear_void_rays,
            "clear free space along rays with no return (SPEC §1 step 3)");
  t.real("map.void_ray_range", m.insert.void_ray_range, "how far void rays clear, m");
  t.boolean("map.clear_through_roi", m.insert.clear_through_roi,
            "returns beyond the ROI clear the ROI cells their rays cross (OctoMap's bounding-box limit "
            "ignores such rays)");
  t.boolean("map.clear_robot_volume", m.clear_robot_volume,
            "observe the robot's own volume (footprint cylinder up to the sensor) as free after each scan");
  t.real("map.robot_volume_floor", m.robot_volume_floor,
         "the robot volume starts this far above its ground, m");

  t.choice<kernels::GainKind>(
      "ig.gain", m.ig.gain,
      "information gain: oa (Eq. 4), rse (Eq. 7), uv (Unobserved Voxel) or rsv (Rear Side Voxel)",
      kernels::parseGainKind, [](kernels::GainKind k) { return std::string(kernels::gainKindName(k)); });
  t.choice<kernels::GainModel>(
      "ig.model", m.ig.model,
      "gain model: paper (SPEC §2 exactly) or transparent (observed free space is transparent, SPEC §2b)",
      kernels::parseGainModel, [](kernels::GainModel k) { return std::string(kernels::gainModelName(k)); });
  t.real("ig.frontier_weight.near", m.ig.weight_near,
         "frontier weight: ray gain x (clamp(r_f, near, far) / far)^2, m (SPEC §2b)");
  t.real("ig.frontier_weight.far", m.ig.weight_far, "frontier weight's far range, m; <= 0 disables it");
  t.real("ig.frontier_weight.dense", m.ig.weight_dense,
         "the weight grows as r^2 up to this range and as r beyond, m; <= 0: r^2 up to far");
  t.boolean("ig.frontier_weight.incidence", m.ig.weight_incidence,
            "the weight follows the angle a ray meets its frontier at: min(w / c, r / far), c the cosine to "
            "the normal of the voxel face it enters through (SPEC §2b): a ray stands for more of a surface "
            "met at a grazing angle, covered densely only from near");
  t.boolean("ig.frontier_weight.fit_roi", m.frontier_fit_roi,
            "the far range is at most the ROI's bounding-sphere radius + fit_margin: a view farther from the "
            "object than its size sees no more of it, only more thinly");
  t.real("ig.frontier_weight.fit_margin", m.frontier_fit_margin,
         "frontier_weight.fit_roi: metres added to the ROI's bounding-sphere radius");
  t.boolean("ig.endpoint_information", m.ig.endpoint_information,
            "the occupied endpoint of a ray adds its information (SPEC §2); false: only the unknown space "
            "before the surface counts");
  t.choice<ScoreKernel>(
      "ig.kernel", m.ig.kernel,
      "scoring kernel: auto (the grid where it applies, else the boxes), boxes (Embree over merged leaves) or "
      "grid (8^3 voxel bricks; transparent model, oa or uv); the same gains within SPEC §2's exactness",
      parseScoreKernel, [](ScoreKernel k) { return std::string(scoreKernelName(k)); });
  t.real("ig.unknown_transmittance", m.ig.unknown_transmittance,
         "transparent model: the visibility an unknown voxel lets through, in (0, 1); 0: 1 - P_o (SPEC §2b)");
  t.boolean("ig.ground_occludes", m.ground_occludes, "candidate rays end below the known terrain (SPEC §2b)");
  t.real("ig.ground_margin", m.ground_margin, "how far below the known floor a ray is cut, m");
  t.boolean("ig.ground_beyond_roi", m.ground_beyond_roi,
            "the occluding terrain also covers the elevation window beyond the ROI, as the heights seen "
            "there: walls outside the ROI hide what is behind them");
  t.real("ig.unresolved.factor", m.unresolved.factor,
         "after each scan, unknown voxels its pose reached and left unknown weigh this x (SPEC §2b); 1: off");
  t.real("ig.unresolved.min_visibility", m.unresolved.min_visibility,
         "a voxel counts as reached from this visibility up");
  t.real("ig.surface_frontier.weight", m.surface_frontier.weight,
         "unknown voxels next to a seen surface and to seen free space weigh this x (SPEC §2b; below 1 "
         "they are also opaque); 1: off");
  t.real("ig.surface_frontier.min_height", m.surface_frontier.min_height,
         "the surface's voxels lie this far above the known floor, m");
  t.real("ig.angular_step_deg", m.ig.rays.angular_step_deg,
         "candidate ray grid step, degrees (SPEC §2: 1.0)");
  t.real("ig.max_range", m.ig.rays.max_range, "candidate ray length, m (SPEC §2: 20)");
  t.boolean("ig.roll_scan_fov", m.ig.rays.roll_scan,
            "candidate rays only where the rolling sweep samples (lidar beams and roll); false: the whole band");
  t.real("ig.min_visibility", m.ig.min_visibility, "visibility cutoff (SPEC §2: 1e-4); 0 disables");
  t.real("ig.unknown_low", m.ig.unknown_low, "unknown band lower bound (SPEC §2: 0.2)");
  t.real("ig.unknown_high", m.ig.unknown_high, "unknown band upper bound (SPEC §2: 0.8)");

  t.real("elevation.length", m.elevation.length,
         "side of the robot-centred elevation map, m (SPEC §1 step 4: 12)");
  t.real("elevation.cell", m.elevation.cell, "elevation cell, m (SPEC §1 step 4: 0.05–0.10)");
  t.real("elevation.stance_radius", m.stance_radius,
         "known ground around each scan pose, m (unseen by the LiDAR)");
  t.real("elevation.clearance", m.elevation.clearance,
         "overhangs higher than this above the floor are ignored, m");

  auto& tr = m.traversability;
  t.real("traversability.slope_critical", tr.slope_critical, "rad (traversability_estimation: 1.0)");
  t.real("traversability.slope_limit", tr.slope_limit, "hard slope limit, rad (30 degrees)");
  t.real("traversability.step_critical", tr.step_critical, "m (traversability_estimation: 0.12)");
  t.real("traversability.roughness_critical", tr.roughness_critical, "m (traversability_estimation: 0.05)");
  t.real("traversability.safe_threshold", tr.safe_threshold, "mean traversability a safe cell needs");
  t.real("traversability.footprint_radius", tr.footprint_radius,
         "robot footprint radius, m (SPEC §1 step 5: 0.45)");

  t.boolean("traversability.body_check", m.body_check,
            "inside the ROI, cells under occupied or unseen voxels at body height are unsafe");
  t.real("traversability.body_floor_gap", m.body_floor_gap, "body check starts this far above the floor, m");
  t.real("traversability.body_height", m.body_height, "body check ends this far above the floor, m");

  auto& p = m.planning;
  t.integer("rrt.candidates", p.candidates, "RRT nodes = scan candidates (SPEC §1 step 6: 150)", 1);
  t.integer("rrt.max_iterations", p.candidate_max_iterations, "RRT iteration cap", 1);
  t.real("rrt.range", p.range, "longest tree edge, m; 0 = OMPL's default");
  t.real("rrt.recovery_radius", m.recovery_radius,
         "plan from the nearest valid pose this close when the standing pose is invalid, m");
  t.integer("rrt.path_iterations", p.path_iterations, "RRT* iterations (SPEC §5: never wall time)", 1);

  t.real("cost.position.visited_threshold", m.cost.visited_threshold,
         "d_thres to visited poses, m (SPEC §3: 2.0)");
  t.real("cost.position.object_threshold", m.cost.object_threshold,
         "d_thres to the object, m (SPEC §3: 1.0)");
  t.real("cost.position.object_min_height", m.object_min_height,
         "occupied voxels this far above the robot's ground are the object, m");
  t.real("cost.behind", m.cost.behind, "traversal cost of a candidate behind the robot (SPEC §3: 0.3)");
  t.boolean("goals.enabled", m.goals.enabled,
            "also score view goals on rings around the ROI and walk towards one beyond the window");
  t.real("goals.near_offset", m.goals.near_offset, "inner ring, m beyond the ROI's xy rectangle");
  t.real("goals.far_offset", m.goals.far_offset, "outer ring, m beyond the ROI; <= 0: one ring");
  t.real("goals.spacing", m.goals.spacing, "goals along a ring, m apart (at least)");
  t.integer("goals.max", m.goals.max, "most goals per decision", 1);
  t.real("goals.advantage", m.goals.advantage,
         "walk to a goal only when its utility is this x the best candidate's");
  t.real("goals.keep_advantage", m.goals.keep_advantage,
         "keep the last transit's goal while its utility is this x the best candidate's (<= advantage)");
  t.real("goals.transit_share", m.goals.transit_share,
         "a transit steps to the best candidate making this share of the largest progress; 1: the nearest");
  t.real("goals.min_progress", m.goals.min_progress,
         "a transit brings the robot this much closer to its goal, m");
  t.boolean("goals.around", m.goals.around,
            "progress to a goal counts the walk round the ROI; false: the straight-line distance");
  t.boolean("goals.geodesic", m.goals.geodesic,
            "progress to a goal counts the walk over the ground seen so far (unseen ground walkable); goals "
            "it walls in are not scored; overrides goals.around");
  t.real("goals.walk_cell", m.goals.walk_cell, "goals.geodesic: the walk map's cell, m");
  t.boolean("goals.commit", m.goals.commit, "keep the last transit's goal while it still qualifies");
  t.boolean("goals.record_progress", m.goals.record_progress,
            "a transit step must beat the closest step of the current run of transits towards its goal by min_progress");
  t.boolean("goals.behind_cost", m.goals.behind_cost,
            "charge a goal cost.behind when it lies behind the robot; false: goals are not charged for the heading");
  t.boolean("goals.scan_transits", m.goals.scan_transits,
            "scan at each transit step; false: walk on and decide again there, scanning where a view of the window wins");
  t.integer("goals.max_hops", m.goals.max_hops, "transit steps walked without a scan before one is scanned", 0);
  t.boolean("goals.reach", m.goals.reach,
            "with scan_transits false: walk on to the goal without deciding again, scan at the candidate nearest it");
  t.choice<MissionOptions::Goals::StallView>(
      "goals.stall_view", m.goals.stall_view,
      "with reach, where the walk to a goal stalls short of it: stop (scan there), "
      "always (take the best view of the window from there), "
      "inside (the best view where the stop lies inside the inner ring, else stop) "
      "or blocked (as inside, where the map shows the object between the stop and the ring's nearest side)",
      [](const std::string& s) {
        using S = MissionOptions::Goals::StallView;
        if (s == "stop") return S::kStop;
        if (s == "blocked") return S::kBlocked;
        if (s == "inside") return S::kInside;
        if (s == "always") return S::kAlways;
        throw InputError("goals.stall_view must be stop, blocked, inside or always, got '" + s + "'");
      },
      [](MissionOptions::Goals::StallView k) {
        using S = MissionOptions::Goals::StallView;
        return std::string(k == S::kStop      ? "stop"
                           : k == S::kBlocked ? "blocked"
                           : k == S::kInside  ? "inside"
                                              : "always");
      });
  t.real("termination.absolute", m.termination.absolute, "stop when U_best < this (Eq. 10); 0 disables");
  t.real("termination.relative", m.termination.relative,
         "stop when U_best < this x the first U_best; 0 disables");
  t.integer("termination.patience", m.termination_patience,
            "the rule must hold on this many consecutive decisions", 1);
  t.real("termination.growth", m.termination_growth,
         "the growth rule: a decision's scan added fewer surface cells than this share of those found; 0 disables");
  t.choice<MissionOptions::Combine>(
      "termination.combine", m.termination_combine,
      "all: every enabled rule (utility, growth) must hold on a decision; any: either one",
      [](const std::string& s) {
        if (s == "all") return MissionOptions::Combine::kAll;
        if (s == "any") return MissionOptions::Combine::kAny;
        throw InputError("termination.combine must be all or any, got '" + s + "'");
      },
      [](MissionOptions::Combine k) { return std::string(k == MissionOptions::Combine::kAll ? "all" : "any"); });
  t.boolean("termination.transits", m.termination_transits,
            "a decision walking towards a view goal beyond the window can meet the rule; false: it never does");
  t.boolean("termination.spread", m.termination_spread,
            "while the rule holds and its patience runs, take the view whose bearing from the ROI's centre "
            "is farthest from every scan's");
  t.real("termination.cell", m.termination_cell, "side of the surface cells the growth rule counts, m");

  LidarOptions& l = c.lidar;
  t.integer("lidar.beams", l.beams, "VLP-16: 16 lasers", 1);
  t.real("lidar.min_elevation_deg", l.min_elevation_deg, "lowest beam, degrees (VLP-16: -15)");
  t.real("lidar.max_elevation_deg", l.max_elevation_deg, "highest beam, degrees (VLP-16: +15)");
  t.integer("lidar.firings_per_revolution", l.firings_per_revolution,
            "0.2 degree azimuth resolution at 10 Hz", 1);
  t.real("lidar.rotation_hz", l.rotation_hz, "spin rate, Hz (VLP-16 default 10)");
  t.integer("lidar.revolutions", l.revolutions, "revolutions collected over the roll (SPEC §1: 40)", 1);
  t.real("lidar.roll_start_deg", l.roll_start_deg, "base roll at the first firing, degrees (paper: +40)");
  t.real("lidar.roll_end_deg", l.roll_end_deg, "base roll at the last firing, degrees (paper: -40)");
  t.real("lidar.mount_height", l.mount_height, "sensor above the ground, m (SPEC §1: 0.70)");
  t.real("lidar.max_range", l.max_range, "farther returns are void rays, m (VLP-16: 100)");
  t.real("lidar.range_noise_sigma", l.range_noise_sigma, "Gaussian range noise, m (VLP-16: 0.03)");
  return t;
}

}  // namespace

void applyMissionConfig(const io::ConfigTree& tree, MissionConfig& config) {
  const Table table = makeTable(config);
  for (const auto& e : table.entries())
    if (tree.has(e.key)) e.set(tree);
  const auto unknown = tree.unknownKeys();
  if (!unknown.empty())
    throw InputError(tree.origin() + ": unknown configuration key '" + unknown.front() + "'");
}

std::string describeMissionConfig(const MissionConfig& config) {
  MissionConfig copy = config;
  const Table table = makeTable(copy);
  std::ostringstream out;
  out << "# Vantage mission configuration: every key with its default. Pass a file with some of these\n"
         "# keys to `vantage simulate --config FILE`; keys not given keep these values.\n";
  std::vector<std::string> open;  // current section path
  for (const auto& e : table.entries()) {
    std::vector<std::string> parts;
    std::stringstream ss(e.key);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t d = common; d + 1 < parts.size(); ++d) {
      if (d == 0) out << '\n';
      out << std::string(2 * d, ' ') << parts[d] << ":\n";
      open.push_back(parts[d]);
    }
    out << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << e.get() << "  # " << e.doc
        << '\n';
  }
  return out.str();
}

}  // namespace vantage
