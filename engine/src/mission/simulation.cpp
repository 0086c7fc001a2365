// The simulated mission loop: scan → Mission::addScan → walk → scan, with coverage after each scan.
#include "vantage/engine/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "vantage/engine/coverage.hpp"
#include "vantage/engine/parallel.hpp"
#include "vantage/engine/path_safety.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage {

struct SimulatedMission::Impl {
  Impl(const Scene& s, const MissionOptions& o, const LidarOptions& l)
      : scene(s),
        lidar(scene, l, o.threads),
        mission(withSensor(o, l), s.roi()),
        coverage(s.object(), coverageOptions(o)) {}

  // The candidates' sensor stands where the simulated one does, and sees what it sees.
  static MissionOptions withSensor(MissionOptions o, const LidarOptions& l) {
    o.sensor_height = l.mount_height;
    o.ig.rays.beam_min_deg = l.min_elevation_deg;
    o.ig.rays.beam_max_deg = l.max_elevation_deg;
    o.ig.rays.roll_min_deg = std::min(l.roll_start_deg, l.roll_end_deg);
    o.ig.rays.roll_max_deg = std::max(l.roll_start_deg, l.roll_end_deg);
    return o;
  }

  static CoverageOptions coverageOptions(const MissionOptions& o) {
    CoverageOptions c;
    c.threads = o.threads;
    c.seed = o.seed;
    return c;
  }

  Scene scene;  // a copy: the caller's scene may go away
  LidarSimulator lidar;
  Mission mission;
  CoverageEvaluator coverage;
  MissionResult result;
  std::atomic<bool> stop{false};
};

SimulatedMission::SimulatedMission(const Scene& scene, const MissionOptions& options,
                                   const LidarOptions& lidar)
    : impl_(std::make_unique<Impl>(scene, options, lidar)) {
  if (!std::isfinite(scene.groundHeight(scene.startPose().x, scene.startPose().y)))
    throw InputError("scene '" + scene.name() + "': no ground under the start pose");
}

SimulatedMission::~SimulatedMission() = default;

const MissionResult& SimulatedMission::run(const ScanCallback& on_scan) {
  return run(on_scan, {}, nullptr);
}

const MissionResult& SimulatedMission::run(const ScanCallback& on_scan, const CheckpointCallback& on_checkpoint,
                                           const SimulationCheckpoint* resume) {
  Impl& s = *impl_;
  const MissionOptions& o = s.mission.options();
  MissionResult& r = s.result;
  r = {};
  r.scene = s.scene.name();
  r.gain = kernels::gainKindName(o.ig.gain);
  r.planner = plannerKindName(o.planner);
  r.seed = o.seed;
  r.threads = o.threads;
  r.roi = s.scene.roi();
  r.object = s.scene.object();
  r.rays_per_candidate = s.mission.raysPerCandidate();
  r.frontier_far_m = s.mission.scoreOptions().weight_far;
  r.candidates = o.planning.candidates;

  Pose2 pose = s.scene.startPose();
  r.path.push_back(pose);
  double compute = 0.0, nbv_sum = 0.0, planning_sum = 0.0;
  int decisions = 0;
  int first_scan = 0;
  if (resume) {
    // The scans the checkpoint took, replayed: their sweeps are functions of pose, seed and number.
    const auto& c = *resume;
    if (c.scans.empty() || static_cast<int>(c.scans.size()) >= o.max_scans)
      throw InputError("checkpoint: " + std::to_string(c.scans.size()) + " scans for a budget of " +
                       std::to_string(o.max_scans));
    for (std::size_t k = 0; k < c.scans.size(); ++k) {
      if (!c.scans[k].decided || c.scans[k].index != static_cast<int>(k) + 1)
        throw InputError("checkpoint: scan " + std::to_string(k + 1) + " is not a decided scan of this mission");
      const Sweep sweep = s.lidar.simulate(c.scans[k].pose, o.seed, static_cast<std::uint64_t>(k));
      s.mission.replayScan(sweep, c.scans[k].pose);
      s.coverage.addPoints(s.mission.lastProcessed());
    }
    s.mission.restoreState(c.mission);
    r.scans = c.scans;
    r.path = c.path;
    r.distance_m = c.distance_m;
    r.last_candidates = c.last_candidates;
    compute = c.compute_s;
    nbv_sum = c.nbv_sum_s;
    planning_sum = c.planning_sum_s;
    decisions = c.decisions;
    pose = c.next;
    first_scan = static_cast<int>(c.scans.size());
  }
  for (int scan = first_scan;; ++scan) {
    const Sweep sweep = s.lidar.simulate(pose, o.seed, static_cast<std::uint64_t>(scan));
    const auto t0 = std::chrono::steady_clock::now();
    MissionStep step = s.mission.addScan(sweep, pose);
    compute += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.coverage.addPoints(s.mission.lastProcessed());
    step.record.coverage = s.coverage.coverage();
    r.scans.push_back(step.record);
    if (step.record.decided) {
      ++decisions;
      nbv_sum += step.record.t_nbv_s;
      planning_sum += step.record.t_planning_s;
      r.last_candidates = step.candidates;
    }
    if (on_scan) on_scan(r.scans.back(), step);
    if (step.done()) {
      r.terminated_by = outcomeName(step.outcome);
      break;
    }
    if (on_checkpoint) {
      SimulationCheckpoint c;
      c.scans = r.scans;
      c.path = r.path;
      for (std::size_t k = 1; k < step.path.size(); ++k) c.path.push_back(step.path[k]);
      c.distance_m = r.distance_m + step.record.path_length;
      c.next = step.goal;
      c.compute_s = compute;
      c.nbv_sum_s = nbv_sum;
      c.planning_sum_s = planning_sum;
      c.decisions = decisions;
      c.last_candidates = r.last_candidates;
      c.mission = s.mission.state();
      on_checkpoint(c);
    }
    if (s.stop.load()) {
      r.terminated_by = "interrupted";
      break;
    }
    for (std::size_t k = 1; k < step.path.size(); ++k) r.path.push_back(step.path[k]);
    r.distance_m += step.record.path_length;
    pose = step.goal;
  }
  r.coverage = r.scans.back().coverage;
  r.t_compute_s = compute;
  r.t_nbv_s = decisions ? nbv_sum / decisions : 0.0;
  r.t_planning_s = decisions ? planning_sum / decisions : 0.0;
  r.t_all_s = r.distance_m / o.walk_speed + static_cast<double>(r.scans.size()) * o.scan_duration + compute;
  r.terrain = s.mission.terrainLayer();
  const BodyShape body{o.traversability.footprint_radius, o.body_floor_gap, o.body_height};
  ThreadArena arena(o.threads);
  arena.execute([&] {
    const PathSafety safety = PathSafetyChecker(s.scene, body).check(r.path);
    r.path_states = safety.states;
    r.collisions = safety.collisions;
    r.min_clearance_m = safety.min_clearance_m;
  });
  return r;
}

void SimulatedMission::requestStop() noexcept {
  impl_->stop.store(true);
}

const MissionResult& SimulatedMission::result() const noexcept {
  return impl_->result;
}
const Mission& SimulatedMission::mission() const noexcept {
  return impl_->mission;
}

}  // namespace vantage
