// The candidate ray pattern of SPEC §2.
#include <catch2/catch.hpp>

#include <cmath>

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/ray_pattern.hpp"

using vantage::kernels::RayPattern;
using vantage::kernels::RayPatternOptions;

TEST_CASE("default pattern is 110 x 360 unit rays at cell centres", "[unit]") {
  const RayPattern p;
  REQUIRE(p.elevationCount() == 110);
  REQUIRE(p.azimuthCount() == 360);
  REQUIRE(p.size() == 39600);
  const double deg = std::acos(-1.0) / 180.0;
  for (std::size_t r = 0; r < p.size(); ++r) {
    const double n = std::sqrt(p.dx()[r] * p.dx()[r] + p.dy()[r] * p.dy()[r] + p.dz()[r] * p.dz()[r]);
    REQUIRE(n == Approx(1.0).epsilon(1e-14));
    // No ray of the pattern is parallel to a voxel face.
    REQUIRE(std::abs(p.dx()[r]) > 1e-6);
    REQUIRE(std::abs(p.dy()[r]) > 1e-6);
    REQUIRE(std::abs(p.dz()[r]) > 1e-6);
  }
  // First ray: elevation -55 + 0.5, azimuth 0.5 degrees.
  CHECK(std::asin(p.dz()[0]) == Approx((-54.5) * deg).epsilon(1e-12));
  CHECK(std::atan2(p.dy()[0], p.dx()[0]) == Approx(0.5 * deg).epsilon(1e-12));
  // Last ray: elevation +54.5, azimuth 359.5 degrees.
  const std::size_t last = p.size() - 1;
  CHECK(std::asin(p.dz()[last]) == Approx(54.5 * deg).epsilon(1e-12));
  CHECK(std::atan2(p.dy()[last], p.dx()[last]) == Approx(-0.5 * deg).epsilon(1e-9));
}

TEST_CASE("pattern size follows the angular step", "[unit]") {
  RayPatternOptions o;
  o.angular_step_deg = 2.0;
  CHECK(RayPattern(o).size() == 55 * 180);
  o.angular_step_deg = 0.5;
  CHECK(RayPattern(o).size() == 220 * 720);
  o.angular_step_deg = 0.1;  // 110 / 0.1 must not round down to 1099
  CHECK(RayPattern(o).elevationCount() == 1100);
}

TEST_CASE("bad ray pattern options are rejected", "[unit]") {
  RayPatternOptions o;
  o.angular_step_deg = 0.0;
  CHECK_THROWS_AS(RayPattern(o), vantage::InputError);
  o.angular_step_deg = -1.0;
  CHECK_THROWS_AS(RayPattern(o), vantage::InputError);
  o.angular_step_deg = std::nan("");
  CHECK_THROWS_AS(RayPattern(o), vantage::InputError);
  o.angular_step_deg = 500.0;
  CHECK_THROWS_AS(RayPattern(o), vantage::InputError);
  o = {};
  o.max_range = 0.0;
  CHECK_THROWS_AS(RayPattern(o), vantage::InputError);
}
