// The simulated mission (paper Sec. IV-A, in place of Gazebo): a Scene provides the LiDAR sweeps and
// the ground-truth surface for coverage; the Mission decides; the robot walks the planned path.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vantage/engine/lidar.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/engine/mission_result.hpp"
#include "vantage/engine/scene.hpp"

namespace vantage {

/// Called after every scan with its record (coverage filled in) and the step's outcome.
using ScanCallback = std::function<void(const ScanRecord&, const MissionStep&)>;

/// Where a simulated mission stands between two scans, enough to continue it (SimulatedMission::run
/// with `resume`): the scans taken with their decisions, the path walked to the next scan's pose,
/// and the Mission's own state. The map, the clouds and the terrain are rebuilt by replaying the
/// scans' sweeps (the simulator's are functions of the pose, the seed and the scan number), so a
/// checkpoint stays a few kilobytes whatever the map's size.
struct SimulationCheckpoint {
  /// What the caller needs to build the same SimulatedMission again (for `vantage simulate`: the
  /// scene argument and the configuration as YAML); run() neither sets nor reads them.
  std::string scene;
  std::string configuration;
  std::vector<ScanRecord> scans;  ///< every scan so far, with its coverage and decision
  std::vector<Pose2> path;        ///< walked so far, up to and including `next`
  double distance_m = 0.0;
  Pose2 next;  ///< where the next scan stands
  double compute_s = 0.0, nbv_sum_s = 0.0, planning_sum_s = 0.0;  ///< measured so far
  int decisions = 0;
  std::vector<CandidateRecord> last_candidates;
  MissionState mission;
};

/// Called after every scan the mission continues from (its decision made, before the walk), with
/// what continues it.
using CheckpointCallback = std::function<void(const SimulationCheckpoint&)>;

/// The checkpoint as one JSON document (every number written so that it reads back bit for bit),
/// and back. `source` names the document in errors; parseCheckpoint throws vantage::InputError for
/// anything that is not a checkpoint of this format.
[[nodiscard]] std::string checkpointJson(const SimulationCheckpoint& checkpoint);
[[nodiscard]] SimulationCheckpoint parseCheckpoint(const std::string& json, const std::string& source);

/// Runs a whole mission on a scene.
/// \note Threading guarantees: none for the object; run() is internally parallel and its outputs
/// (everything but measured times) are identical for any thread count (SPEC §5).
class SimulatedMission {
 public:
  /// Throws vantage::InputError for invalid options, or when the scene's start pose has no ground.
  SimulatedMission(const Scene& scene, const MissionOptions& options, const LidarOptions& lidar = {});
  ~SimulatedMission();

  /// Runs until the mission ends; returns the result (also kept, see result()).
  const MissionResult& run(const ScanCallback& on_scan = {});
  /// Continues the mission a checkpoint of the same scene and options describes (nullptr: from the
  /// start): replays its scans, then runs on. The result is the one the uninterrupted mission gives,
  /// apart from measured times. `on_checkpoint` is called after every scan the mission continues from.
  /// Throws vantage::InputError when the checkpoint cannot belong to this mission (more scans than
  /// its budget, a scan that did not decide).
  const MissionResult& run(const ScanCallback& on_scan, const CheckpointCallback& on_checkpoint,
                           const SimulationCheckpoint* resume = nullptr);

  /// Asks run() to end after the scan in progress (its decision included) instead of walking on:
  /// the result is complete up to that scan and `terminated_by` is "interrupted". May be called
  /// from another thread or from the scan callback; not from a signal handler (set a flag there and
  /// call this from the callback).
  void requestStop() noexcept;

  [[nodiscard]] const MissionResult& result() const noexcept;
  [[nodiscard]] const Mission& mission() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
