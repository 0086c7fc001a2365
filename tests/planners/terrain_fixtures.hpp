// Synthetic terrains with known answers for the elevation and traversability tests: point clouds
// sampled from a height function (jittered, with range-like noise), plus thin vertical structures.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "test_util.hpp"
#include "vantage/kernels/geometry.hpp"
#include "vantage/planners/elevation_map.hpp"
#include "vantage/planners/traversability.hpp"

namespace vantage::test {

/// Height of the terrain at (x, y); NaN where there is no surface (a hole, beyond an open edge).
using HeightField = std::function<double(double, double)>;

/// `per_cell` jittered samples per 5 cm cell over [-half, half]², z noise uniform in ±noise (SPEC §1's
/// ±3 cm range noise, applied vertically). Fixed seed: the fixture is the same every run.
inline PointCloud sampleTerrain(const HeightField& h, double half = 6.5, int per_cell = 4,
                                double noise = 0.03, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), n(-noise, noise);
  const double c = 0.05;
  PointCloud out;
  const int cells = static_cast<int>(std::round(2 * half / c));
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i)
      for (int k = 0; k < per_cell; ++k) {
        const double x = -half + (i + u(rng)) * c, y = -half + (j + u(rng)) * c;
        const double z = h(x, y);
        if (std::isnan(z)) continue;
        out.emplace_back(static_cast<float>(x), static_cast<float>(y),
                         static_cast<float>(z + (noise > 0 ? n(rng) : 0.0)));
      }
  return out;
}

/// A vertical square post of side `side` centred on (x, y) from z0 to z1, sampled every 1 cm.
inline void addPost(PointCloud& cloud, double x, double y, double side, double z0, double z1) {
  for (double z = z0; z <= z1; z += 0.01)
    for (double a = -0.5; a <= 0.5; a += 0.25)
      for (double b = -0.5; b <= 0.5; b += 0.25)
        cloud.emplace_back(static_cast<float>(x + a * side), static_cast<float>(y + b * side),
                           static_cast<float>(z));
}

/// A horizontal slab of points (an overhang's underside) over [x0, x1] × [y0, y1] at height z.
inline void addSlab(PointCloud& cloud, double x0, double x1, double y0, double y1, double z) {
  for (double y = y0; y <= y1; y += 0.02)
    for (double x = x0; x <= x1; x += 0.02)
      cloud.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}

inline planners::ElevationMap buildMap(const PointCloud& cloud, double cx = 0.0, double cy = 0.0) {
  planners::ElevationMap map;
  map.insert(cloud);
  map.recenter(cx, cy);
  return map;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace vantage::test
