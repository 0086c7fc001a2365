// Body clearance of walked states against the scene's meshes: exact distances to a box, the band's
// heights (a kerb below it, an overhang in it, a beam above it), states inside, a path's sampling.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_meshes.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/path_safety.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/simulation.hpp"
#include "vantage/kernels/error.hpp"

using vantage::BodyShape;
using vantage::PathSafetyChecker;
using vantage::Pose2;
using vantage::Scene;
using vantage::ScenePart;
using vantage::TriangleMesh;

namespace {

using vantage::test::boxMesh;

}  // namespace

TEST_CASE("path safety: exact clearance to a box, only inside the body's height band", "[unit]") {
  // Object: a 1 m cube at x in [2, 3]. Surroundings: a kerb (0.1 m, below the band) at y in [2, 2.2],
  // a beam above the band (0.8–1.0 m) at y in [-2.2, -2], a table top in the band (0.5–0.55 m) at x in
  // [-8, -7].
  std::vector<ScenePart> parts{{"kerb", boxMesh({-5.f, 2.f, 0.f}, {5.f, 2.2f, 0.1f}), true},
                               {"beam", boxMesh({-5.f, -2.2f, 0.8f}, {5.f, -2.f, 1.0f}), false},
                               {"table", boxMesh({-8.f, -1.f, 0.5f}, {-7.f, 1.f, 0.55f}), false}};
  const Scene scene("probe", boxMesh({2.f, -0.5f, 0.f}, {3.f, 0.5f, 1.f}), parts, 0.0, std::nullopt, 1.0,
                    {0.0, 0.0, 0.0});
  const BodyShape body{0.45, 0.15, 0.70};
  const PathSafetyChecker c(scene, body, 2.0);
  CHECK(c.clearance(0.0, 0.0) == Approx(2.0 - 0.45).margin(1e-6));   // 2 m from the cube's face
  CHECK(c.clearance(1.0, 0.0) == Approx(1.0 - 0.45).margin(1e-6));
  CHECK(c.clearance(1.0, 1.5) == Approx(std::hypot(1.0, 1.0) - 0.45).margin(1e-6));  // its edge
  CHECK(c.clearance(1.7, 0.0) < 0.0);                                // the disc reaches into it
  // Axis inside the cube: only its faces in the band count (0.5 m away); a path into it collides
  // where the disc crosses them (below).
  CHECK(c.clearance(2.5, 0.0) == Approx(0.05).margin(1e-6));
  CHECK(c.clearance(0.0, 2.1) == Approx(2.0).margin(1e-6));          // on the kerb: below the band
  CHECK(c.clearance(0.0, -2.1) == Approx(2.0).margin(1e-6));         // under the beam: above the band
  CHECK(c.clearance(-7.5, 0.0) == Approx(-0.45).margin(1e-6));       // under the table top: in the band
  CHECK(c.clearance(-6.2, 0.0) == Approx(0.8 - 0.45).margin(1e-6));  // beside it
  CHECK(c.clearance(40.0, 40.0) == 2.0);                             // nothing within reach

  // A path walked through the cube: the states whose disc overlaps its faces x = 2 and x = 3 collide.
  const std::vector<Pose2> path{{0.01, 0.0, 0.0}, {4.01, 0.0, 0.0}};
  const auto s = c.check(path, 0.05);
  CHECK(s.states == 81);
  std::size_t expect = 0;
  for (int i = 0; i <= 80; ++i) {
    const double x = 0.01 + 0.05 * i;
    if (std::abs(x - 2.0) < 0.45 || std::abs(x - 3.0) < 0.45) ++expect;
  }
  CHECK(expect == 36);
  CHECK(s.collisions == expect);
  CHECK(s.min_clearance_m == Approx(-0.44).margin(1e-6));  // the axis 1 cm from a face
  const auto free = c.check({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}}, 0.05);
  CHECK(free.collisions == 0);
  CHECK(free.min_clearance_m == Approx(2.0 - 0.45).margin(1e-6));

  CHECK_THROWS_AS(PathSafetyChecker(scene, {0.0, 0.15, 0.7}), vantage::InputError);
  CHECK_THROWS_AS(PathSafetyChecker(scene, {0.45, 0.7, 0.7}), vantage::InputError);
  CHECK_THROWS_AS((void)c.check(path, 0.0), vantage::InputError);
}

TEST_CASE("missions on every built-in scene, seeds 1-3: no walked state touches the scene",
          "[integration][slow]") {
  // The default configuration (the real LiDAR, 150 candidates, 1-degree rays, the view goals), a
  // budget of 12 scans: long enough to walk round every object and onto the helicopter's deck.
  for (const auto& name : vantage::builtinSceneNames()) {
    // Not the yard: on its site-sized ROI a default decision takes about half a minute and over 2 GB
    // (its first decisions, test_first_decision.cpp), so its three missions would add 36 of them, a
    // quarter of an hour at least, to a test that runs the other scenes' in a few minutes.
    if (name == "yard") continue;
    const Scene scene = vantage::builtinScene(name);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      vantage::MissionConfig c;
      c.mission.seed = seed;
      c.mission.max_scans = 12;
      vantage::SimulatedMission sim(scene, c.mission, c.lidar);
      const auto& r = sim.run();
      INFO(name << " seed " << seed << ": " << r.collisions << " of " << r.path_states
                << " states collide, min clearance " << r.min_clearance_m << " m");
      CHECK(r.path_states > r.path.size());
      CHECK(r.collisions == 0);
      CHECK(r.min_clearance_m > 0.0);
    }
  }
}
