// LiDAR scan action: ray pattern and roll model, returns on a known plane, void rays, noise
// statistics, and bitwise determinism across thread counts and runs.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_util.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/kernels/error.hpp"

using vantage::LidarOptions;
using vantage::LidarSimulator;
using vantage::Scene;
using vantage::test::kDeg;

namespace {

/// Flat ground at z = 0 and a small object buried under it (only the ROI needs it).
Scene planeScene() {
  vantage::TriangleMesh box;
  box.vertices = {{-0.5f, -0.5f, -3.f}, {0.5f, -0.5f, -3.f}, {0.f, 0.5f, -3.f}};
  box.triangles = {{0, 1, 2}};
  return Scene("plane", box, {}, 0.0, std::nullopt, 1.0, {0.0, 0.0, 0.0});
}

LidarOptions smallOptions() {
  LidarOptions o;
  o.firings_per_revolution = 360;
  o.revolutions = 4;
  return o;
}

}  // namespace

TEST_CASE("LiDAR ray directions follow the VLP-16 pattern and the roll model", "[unit]") {
  const LidarOptions o;
  CHECK(o.raysPerSweep() == 16 * 1800 * 40);
  // First ray: beam 0 (-15°), azimuth 0, roll +40° about the forward axis.
  const Eigen::Vector3d d0 = vantage::lidarRayDirection(o, 0, 0.0);
  const Eigen::Vector3d e0(std::cos(-15 * kDeg), 0.0, std::sin(-15 * kDeg));
  const Eigen::Vector3d r0(e0.x(), -e0.z() * std::sin(40 * kDeg), e0.z() * std::cos(40 * kDeg));
  CHECK((d0 - r0).norm() < 1e-12);
  // Last firing: roll -40°; beam 15 (+15°), azimuth 359.8°.
  const std::int64_t last = o.raysPerSweep() - 1;
  const double a = 359.8 * kDeg, e = 15 * kDeg, phi = -40 * kDeg;
  const Eigen::Vector3d s(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  const Eigen::Vector3d r1(s.x(), s.y() * std::cos(phi) - s.z() * std::sin(phi),
                           s.y() * std::sin(phi) + s.z() * std::cos(phi));
  CHECK((vantage::lidarRayDirection(o, last, 0.0) - r1).norm() < 1e-12);
  // Yaw rotates about z.
  const Eigen::Vector3d y = vantage::lidarRayDirection(o, 5, 0.5 * 3.14159265358979323846);
  const Eigen::Vector3d n = vantage::lidarRayDirection(o, 5, 0.0);
  CHECK((y - Eigen::Vector3d(-n.y(), n.x(), n.z())).norm() < 1e-12);
  // The roll widens the vertical field of view to ±55° (paper Sec. III-A).
  double lo = 90, hi = -90;
  for (std::int64_t r = 0; r < o.raysPerSweep(); ++r) {
    const double el = std::asin(vantage::lidarRayDirection(o, r, 0.0).z()) / kDeg;
    lo = std::min(lo, el);
    hi = std::max(hi, el);
  }
  // Not exactly ±55°: the roll moves on while the head turns to the azimuth of the extreme.
  CHECK(hi > 53.0);
  CHECK(hi < 55.0 + 1e-9);
  CHECK(lo < -53.0);
  CHECK(lo > -55.0 - 1e-9);
  LidarOptions bad;
  bad.beams = 0;
  CHECK_THROWS_AS(bad.validate(), vantage::InputError);
}

TEST_CASE("LiDAR over flat ground: returns where the plane is, void rays elsewhere", "[unit]") {
  const Scene scene = planeScene();
  LidarOptions o = smallOptions();
  o.range_noise_sigma = 0.0;
  const LidarSimulator sim(scene, o, 2);
  const vantage::Pose2 pose{1.0, -2.0, 0.3};
  const auto sweep = sim.simulate(pose, 7);
  CHECK(sweep.origin == Eigen::Vector3d(1.0, -2.0, 0.70));
  CHECK(static_cast<std::int64_t>(sweep.points.size() + sweep.void_directions.size()) == o.raysPerSweep());
  // Prediction per ray: a hit at t = 0.7 / -d.z when the ray goes down and the hit is within 100 m.
  std::size_t expected_hits = 0, pi = 0, vi = 0;
  double worst = 0.0;
  for (std::int64_t r = 0; r < o.raysPerSweep(); ++r) {
    const Eigen::Vector3d d = vantage::lidarRayDirection(o, r, pose.yaw);
    const bool hit = d.z() < 0.0 && 0.70 / -d.z() <= 100.0;
    if (d.z() < 0.0 && std::abs(0.70 / -d.z() - 100.0) < 0.1)
      continue;  // too close to the range limit to call
    if (hit) {
      ++expected_hits;
      REQUIRE(pi < sweep.points.size());
      const Eigen::Vector3d want = sweep.origin + d * (0.70 / -d.z());
      worst = std::max(worst, (sweep.points[pi++].cast<double>() - want).norm());
    } else {
      REQUIRE(vi < sweep.void_directions.size());
      CHECK((sweep.void_directions[vi++].cast<double>() - d).norm() < 1e-6);
    }
  }
  CHECK(expected_hits > 0);
  CHECK(worst < 2e-4);  // float hit distance on a 0.7 m drop, up to 100 m range
  CHECK(pi == sweep.points.size());
  CHECK(vi == sweep.void_directions.size());
}

TEST_CASE("LiDAR range noise is Gaussian with sigma 3 cm and fixed by the seed", "[property]") {
  // The generator itself.
  double sum = 0.0, sq = 0.0, beyond3 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = vantage::lidarNoise(42, 3, static_cast<std::uint64_t>(i));
    sum += z;
    sq += z * z;
    beyond3 += std::abs(z) > 3.0 ? 1.0 : 0.0;
  }
  CHECK(std::abs(sum / n) < 4.0 / std::sqrt(n));
  CHECK(sq / n == Approx(1.0).epsilon(0.02));
  CHECK(beyond3 / n == Approx(0.0027).margin(0.0008));
  CHECK(vantage::lidarNoise(1, 0, 5) == vantage::lidarNoise(1, 0, 5));
  CHECK(vantage::lidarNoise(1, 0, 5) != vantage::lidarNoise(2, 0, 5));
  CHECK(vantage::lidarNoise(1, 0, 5) != vantage::lidarNoise(1, 1, 5));

  // In a sweep: range residuals on the plane.
  const Scene scene = planeScene();
  const LidarOptions o = smallOptions();
  const LidarSimulator sim(scene, o, 2);
  const auto sweep = sim.simulate({0.0, 0.0, 0.0}, 11);
  double rs = 0.0, rq = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < sweep.points.size(); ++i) {
    const Eigen::Vector3d v = sweep.points[i].cast<double>() - sweep.origin;
    const Eigen::Vector3d d = v.normalized();
    if (d.z() > -0.02) continue;  // grazing rays: tiny direction errors dominate
    const double residual = v.norm() - 0.70 / -d.z();
    rs += residual;
    rq += residual * residual;
    ++k;
  }
  REQUIRE(k > 5000);
  const double mean = rs / static_cast<double>(k), sd = std::sqrt(rq / static_cast<double>(k) - mean * mean);
  CHECK(std::abs(mean) < 4.0 * 0.03 / std::sqrt(static_cast<double>(k)) + 1e-4);
  CHECK(sd == Approx(0.03).epsilon(0.03));
  // A different seed gives different noise, the same seed the same.
  const auto again = sim.simulate({0.0, 0.0, 0.0}, 11), other = sim.simulate({0.0, 0.0, 0.0}, 12);
  CHECK(again.points == sweep.points);
  CHECK(other.points != sweep.points);
}

TEST_CASE("LiDAR sweep of the facade is bitwise identical for 1 and 2 threads and run to run",
          "[determinism]") {
  const Scene scene = vantage::builtinScene("facade");
  const vantage::Pose2 pose = scene.startPose();
  const auto one = vantage::simulateSweep(scene, pose, {}, 2020, 1);
  const auto two = vantage::simulateSweep(scene, pose, {}, 2020, 2);
  const LidarSimulator sim(scene, {}, 2);
  const auto again = sim.simulate(pose, 2020);
  CHECK(static_cast<std::int64_t>(one.points.size() + one.void_directions.size()) == 1152000);
  CHECK(one.points.size() > 500000);  // the building and the ground fill most of the lower half
  CHECK(one.origin == two.origin);
  CHECK(one.points == two.points);
  CHECK(one.void_directions == two.void_directions);
  CHECK(again.points == one.points);
  CHECK(again.void_directions == one.void_directions);
}

TEST_CASE("LiDAR rejects poses with no ground", "[unit]") {
  const Scene facade = vantage::builtinScene("facade");
  const LidarSimulator sim(facade, smallOptions(), 1);
  CHECK_THROWS_AS(sim.simulate({500.0, 0.0, 0.0}, 1), vantage::InputError);
  CHECK_THROWS_AS(sim.simulate({std::nan(""), 0.0, 0.0}, 1), vantage::InputError);
  CHECK(sim.sensorOrigin({0.0, -8.0, 0.0}).z() == Approx(-0.15 + 0.70));
}
