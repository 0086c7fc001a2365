// Synthetic LiDAR sweeps for tests and benchmarks: rays of a VLP-16-like pattern cast analytically
// against simple primitives (the inside of a box room, a ground plane, spheres), with seeded noise.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage::test {

struct SphereObstacle {
  Eigen::Vector3d centre;
  double radius;
};

struct SyntheticWorld {
  bool has_room = true;  ///< the inside of room (walls, floor, ceiling)
  Aabb room{{-6.0, -4.0, 0.0}, {9.0, 7.0, 3.0}};
  bool has_ground = false;  ///< the plane z = 0
  std::vector<SphereObstacle> spheres;
  double max_range = 100.0;
};

/// Distance along unit d from o to the nearest surface; +inf when nothing is hit.
inline double castRay(const SyntheticWorld& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  if (w.has_room) {
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) t = std::min(t, (w.room.max[a] - o[a]) / d[a]);
      if (d[a] < 0) t = std::min(t, (w.room.min[a] - o[a]) / d[a]);
    }
  }
  if (w.has_ground && d.z() < 0) t = std::min(t, -o.z() / d.z());
  for (const auto& s : w.spheres) {
    const Eigen::Vector3d oc = o - s.centre;
    const double b = oc.dot(d), c = oc.squaredNorm() - s.radius * s.radius, disc = b * b - c;
    if (disc < 0) continue;
    const double t0 = -b - std::sqrt(disc);
    if (t0 > 0) t = std::min(t, t0);
  }
  return t;
}

/// One revolution set of a 16-beam sensor at `origin`: beams at -15..+15 deg every 2 deg, `azimuths`
/// firings per revolution, repeated over `rolls` roll angles spread across +-roll_deg (about x).
inline Sweep syntheticSweep(const SyntheticWorld& w, const Eigen::Vector3d& origin, int azimuths,
                            int rolls = 1, double roll_deg = 0.0, double noise_sigma = 0.0,
                            unsigned seed = 1) {
  Sweep s;
  s.origin = origin;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma > 0 ? noise_sigma : 1.0);
  const double pi = 3.14159265358979323846;
  for (int r = 0; r < rolls; ++r) {
    const double roll = rolls > 1 ? (roll_deg - 2.0 * roll_deg * r / (rolls - 1)) * pi / 180.0 : 0.0;
    const double cr = std::cos(roll), sr = std::sin(roll);
    for (int b = 0; b < 16; ++b) {
      const double el = (-15.0 + 2.0 * b) * pi / 180.0;
      for (int a = 0; a < azimuths; ++a) {
        const double az = 2.0 * pi * (a + 0.37) / azimuths;
        const Eigen::Vector3d d0(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        const Eigen::Vector3d d(d0.x(), cr * d0.y() - sr * d0.z(), sr * d0.y() + cr * d0.z());
        double t = castRay(w, origin, d);
        if (noise_sigma > 0) t += noise(rng);
        if (!(t <= w.max_range) || t <= 0) {
          s.void_directions.push_back(d.cast<float>());
          continue;
        }
        s.points.push_back((origin + t * d).cast<float>());
      }
    }
  }
  return s;
}

}  // namespace vantage::test
