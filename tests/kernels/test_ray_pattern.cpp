// The candidate ray pattern of SPEC §2.
#include <catch2/catch.hpp>

#include <array>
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

TEST_CASE("roll-scan field of view: the sides to ±55°, ahead and behind only near the horizon", "[unit]") {
  const double deg = std::acos(-1.0) / 180.0;
  const auto dir = [&](double az, double el) {
    return std::array<double, 3>{std::cos(el * deg) * std::cos(az * deg), std::cos(el * deg) * std::sin(az * deg),
                                 std::sin(el * deg)};
  };
  const auto covers = [&](double az, double el) {
    const auto d = dir(az, el);
    return vantage::kernels::rollScanCovers(d[0], d[1], d[2], -15.0, 15.0, -40.0, 40.0);
  };
  CHECK(covers(90.0, 54.9));
  CHECK(covers(270.0, -54.9));
  CHECK_FALSE(covers(90.0, 55.5));
  CHECK(covers(0.0, 14.9));
  CHECK(covers(180.0, -14.9));
  // Straight ahead the rolled beams reach asin(sin 15° / cos β)-ish: about 19.6° up.
  CHECK(covers(0.0, 19.0));
  CHECK_FALSE(covers(0.0, 20.5));
  CHECK_FALSE(covers(0.0, 45.0));
  CHECK(covers(45.0, 40.0));
  CHECK_FALSE(covers(20.0, 50.0));
  // Every direction a VLP-16 rolling from +40° to −40° fires (the simulator's model: the beam's
  // direction rolled about x) is covered.
  for (int b = 0; b < 16; ++b)
    for (int f = 0; f < 1800 * 40; f += 37) {
      const double e = (-15.0 + 2.0 * b) * deg, a = 2.0 * std::acos(-1.0) * (f % 1800) / 1800.0;
      const double roll = (40.0 - 80.0 * f / (1800.0 * 40 - 1)) * deg;
      const double x = std::cos(e) * std::cos(a), y = std::cos(e) * std::sin(a), z = std::sin(e);
      const double yr = y * std::cos(roll) - z * std::sin(roll), zr = y * std::sin(roll) + z * std::cos(roll);
      INFO("beam " << b << " firing " << f);
      REQUIRE(vantage::kernels::rollScanCovers(x, yr, zr, -15.0, 15.0 + 1e-9, -40.0 - 1e-9, 40.0 + 1e-9));
    }
  // The pattern keeps the covered directions only, in grid order: 80 % of the band.
  RayPatternOptions o;
  o.roll_scan = true;
  const RayPattern p(o);
  CHECK(p.size() == 31760);
  CHECK(p.elevationCount() == 110);
  for (std::size_t r = 0; r < p.size(); ++r)
    REQUIRE(vantage::kernels::rollScanCovers(p.dx()[r], p.dy()[r], p.dz()[r], -15.0, 15.0, -40.0, 40.0));
  o.roll_min_deg = 10.0;
  o.roll_max_deg = -10.0;
  CHECK_THROWS_AS(RayPattern(o), vantage::InputError);
}
