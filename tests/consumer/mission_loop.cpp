// docs/EMBEDDING.md, second program: run the mission one scan at a time on sensor data of our own.
// The "sensor" here casts a rolling 16-beam LiDAR's rays at a flat ground and a 3 x 2 x 1.5 m box;
// on a robot, the sweep would come from the LiDAR driver, in the map frame.
#include <vantage/vantage.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace {

const vantage::Aabb kBox{{-1.5, -1.0, 0.0}, {1.5, 1.0, 1.5}};  // the object, map frame (m)

// Distance along the unit direction d from o to the ground (z = 0) or the box; infinity for none.
double castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = d.z() < 0 ? -o.z() / d.z() : std::numeric_limits<double>::infinity();
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();  // slab test against the box
  for (int a = 0; a < 3; ++a) {
    const double u = (kBox.min[a] - o[a]) / d[a], v = (kBox.max[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return t0 <= t1 && t0 > 0 ? std::min(t, t0) : t;
}

// One scan action: beams at -15..+15 degrees, 720 firings a turn, the base rolled over +-40 degrees.
vantage::Sweep scan(const vantage::Pose2& pose, double sensor_height) {
  vantage::Sweep sweep;
  sweep.origin = Eigen::Vector3d(pose.x, pose.y, sensor_height);  // flat ground: the ground is at z = 0
  for (int roll = -40; roll <= 40; roll += 10)
    for (int beam = 0; beam < 16; ++beam)
      for (int firing = 0; firing < 720; ++firing) {
        const double r = roll * M_PI / 180, e = (-15 + 2 * beam) * M_PI / 180, a = firing * M_PI / 360;
        const Eigen::Vector3d s(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        const Eigen::Vector3d body(s.x(), std::cos(r) * s.y() - std::sin(r) * s.z(),
                                   std::sin(r) * s.y() + std::cos(r) * s.z());  // roll about the heading
        const Eigen::Vector3d d = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()) * body;
        const double t = castRay(sweep.origin, d);
        if (t <= 100.0)
          sweep.points.push_back((sweep.origin + t * d).cast<float>());
        else
          sweep.void_directions.push_back(d.cast<float>());  // no return: clears free space
      }
  return sweep;
}

}  // namespace

int main() {
  try {
    vantage::MissionOptions options;  // SPEC's defaults, as `vantage simulate --print-config` lists them
    options.max_scans = 3;
    vantage::Mission mission(options, kBox.inflated(1.0));  // the ROI: the object's box plus a margin

    vantage::Pose2 pose{-6.0, -2.0, 0.3};  // where the robot stands, facing roughly the object
    for (;;) {
      const vantage::MissionStep step = mission.addScan(scan(pose, options.sensor_height), pose);
      std::printf("scan %d at (%.2f, %.2f): %zu returns, %zu candidates, %s\n", step.record.index, pose.x,
                  pose.y, step.record.returns, step.record.candidates,
                  vantage::outcomeName(step.outcome).c_str());
      if (step.done()) break;
      pose = step.goal;  // the robot walks step.path, then scans again
    }
    std::printf("map: %zu leaves, %zu occupied\n", mission.map().leafCount(),
                mission.map().occupiedLeafCount());
    return 0;
  } catch (const vantage::InputError& e) {  // invalid options, ROI or pose
    std::fprintf(stderr, "mission_loop: %s\n", e.what());
    return 1;
  }
}
