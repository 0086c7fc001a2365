// The simulated mission (paper Sec. IV-A, in place of Gazebo): a Scene provides the LiDAR sweeps and
// the ground-truth surface for coverage; the Mission decides; the robot walks the planned path.
#pragma once

#include <functional>
#include <memory>

#include "vantage/engine/lidar.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/engine/mission_result.hpp"
#include "vantage/engine/scene.hpp"

namespace vantage {

/// Called after every scan with its record (coverage filled in) and the step's outcome.
using ScanCallback = std::function<void(const ScanRecord&, const MissionStep&)>;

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
