// The ground-visible bound (SPEC §4b): a scene whose bound is worked out by hand (a box with one face
// flush against a wall and a roof no ground pose sees), the built-in vehicles and house between the
// best coverage any planner has reached there and 100 %, and the same result for any thread count.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "test_meshes.hpp"
#include "vantage/engine/ground_bound.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/kernels/error.hpp"

using vantage::GroundBound;
using vantage::GroundBoundOptions;
using vantage::Scene;
using vantage::TriangleMesh;

namespace {

using vantage::test::boxMesh;

/// A 2 m cube on flat ground with its −x face flush against a 0.5 m thick wall, 12 m long and 3 m
/// high, the robot starting east of the cube.
Scene wallScene() {
  std::vector<vantage::ScenePart> parts;
  parts.push_back({"wall", boxMesh({-0.5f, -5.0f, 0.0f}, {0.0f, 7.0f, 3.0f}), false});
  return Scene("cube_at_wall", boxMesh({0.f, 0.f, 0.f}, {2.f, 2.f, 2.f}), std::move(parts), 0.0, std::nullopt, 1.0,
               {5.0, 1.0, 3.14159});
}

}  // namespace

TEST_CASE("ground bound: a cube against a wall, worked out by hand", "[integration]") {
  const Scene scene = wallScene();
  GroundBoundOptions o;
  o.threads = 2;
  const GroundBound b = vantage::groundVisibleBound(scene, o);
  // 24 m² of surface. Seen whole: the +x, +y and −y faces (12 m²). Not seen: the roof (no pose is
  // above it), the bottom (on the ground) and the −x face (behind the wall). Seen of those three: a
  // band along each edge they share with a seen face, of the width within which the first hit on
  // the seen face lies within 4.3 cm + the 9 cm noise margin of the sample: 13.3 cm / sqrt(1 + tan²)
  // of the grazing ray, 13.17–13.26 cm for the poses out to the reach (9 m past the faces): the
  // roof's and the bottom's three free edges and the −x face's two vertical ones, 8 edges of 2 m,
  // less the squares where the roof's and the bottom's bands meet at their two corners each.
  const double band = 0.1321;
  const double expected = (12.0 + 8 * 2.0 * band - 4 * band * band) / 24.0;
  INFO("bound " << b.bound << " expected " << expected << " samples " << b.samples << " poses " << b.poses);
  CHECK(b.samples > 55000);  // 24 m² at one sample per 4 cm²
  CHECK(b.bound == Approx(expected).margin(0.002));
  CHECK(b.bound > 0.5 + 0.8 * 8 * 2.0 * 0.133 / 24.0);  // the bands count: without them B would be 0.5
  const auto& f = b.by_facing;
  const auto share = [&](vantage::Facing which) {
    const auto& c = f[static_cast<std::size_t>(which)];
    return static_cast<double>(c.observed) / static_cast<double>(c.ground_truth);
  };
  CHECK(share(vantage::Facing::kPosX) == Approx(1.0).margin(1e-9));
  CHECK(share(vantage::Facing::kPosY) == Approx(1.0).margin(1e-9));
  CHECK(share(vantage::Facing::kNegY) == Approx(1.0).margin(1e-9));
  CHECK(share(vantage::Facing::kPosZ) == Approx((3 * 2.0 * band - 2 * band * band) / 4.0).margin(0.005));
  CHECK(share(vantage::Facing::kNegZ) == Approx((3 * 2.0 * band - 2 * band * band) / 4.0).margin(0.005));
  CHECK(share(vantage::Facing::kNegX) == Approx(2 * 2.0 * band / 4.0).margin(0.005));
  // SPEC §4b's strict figure: the bands 4.3 cm wide.
  o.noise_margin = 0.0;
  const GroundBound strict = vantage::groundVisibleBound(scene, o);
  CHECK(strict.bound == Approx((12.0 + 8 * 2.0 * 0.0428) / 24.0).margin(0.002));
  // The grid reached round the wall's ends (poses west of it), and none stands inside the cube.
  bool west = false;
  for (const auto& s : b.sensors) {
    west |= s.x() < -0.5;
    CHECK_FALSE((s.x() > -0.45 && s.x() < 2.45 && s.y() > -0.45 && s.y() < 2.45));
    CHECK(s.z() == Approx(0.70));
  }
  CHECK(west);
}

TEST_CASE("ground bound: the same result for 1, 2 and 3 threads, and a key that names its parameters", "[determinism]") {
  const Scene scene = wallScene();
  GroundBoundOptions o;
  o.threads = 1;
  const GroundBound one = vantage::groundVisibleBound(scene, o);
  for (int threads : {2, 3}) {
    o.threads = threads;
    const GroundBound b = vantage::groundVisibleBound(scene, o);
    CHECK(b.seen == one.seen);
    CHECK(b.rays == one.rays);
    CHECK(b.visible == one.visible);
    CHECK(b.sensors == one.sensors);
  }
  CHECK(vantage::groundBoundKey(scene, o) == vantage::groundBoundKey(scene, GroundBoundOptions{}));
  o.grid = 0.5;
  CHECK(vantage::groundBoundKey(scene, o) != vantage::groundBoundKey(scene, GroundBoundOptions{}));
}

TEST_CASE("ground bound: the built-in car, SUV and house lie between their best coverage and 100 %",
          "[integration]") {
  // The best c_p any planner has reached on each (docs/RESULTS.md: 40-scan runs of the default, seeds 1-5).
  const std::vector<std::pair<std::string, double>> best = {{"car", 0.6152}, {"suv", 0.8191}, {"house", 0.9681}};
  for (const auto& [name, c] : best) {
    const Scene scene = vantage::builtinScene(name);
    GroundBoundOptions o;
    o.threads = 2;
    const GroundBound b = vantage::groundVisibleBound(scene, o);
    INFO(name << ": bound " << b.bound << " poses " << b.poses << " reach " << b.reach);
    CHECK(b.bound >= c);
    CHECK(b.bound < 1.0);
    CHECK(b.poses > 100);
  }
}

TEST_CASE("ground bound: bad options and a start with no free footprint are one-line errors", "[unit]") {
  const Scene scene = wallScene();
  GroundBoundOptions o;
  o.grid = 0.0;
  CHECK_THROWS_AS(vantage::groundVisibleBound(scene, o), vantage::InputError);
  o = {};
  o.clearance = 0.1;
  CHECK_THROWS_AS(vantage::groundVisibleBound(scene, o), vantage::InputError);
  const Scene blocked("blocked", boxMesh({0.f, 0.f, 0.f}, {2.f, 2.f, 2.f}), {}, 0.0, std::nullopt, 1.0, {2.2, 1.0, 0.0});
  try {
    (void)vantage::groundVisibleBound(blocked, {});
    FAIL("no error");
  } catch (const vantage::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("no free footprint"));
  }
}
