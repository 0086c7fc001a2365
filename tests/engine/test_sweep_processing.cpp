// Sweep processing against brute-force references: voxel centroids and radius outlier counts.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "vantage/engine/sweep_processing.hpp"
#include "vantage/kernels/error.hpp"

using vantage::PointCloud;
using vantage::processSweep;
using vantage::SweepProcessingOptions;

namespace {

PointCloud randomCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) c.push_back({u(rng), u(rng), 0.3f * u(rng)});
  return c;
}

PointCloud bruteVoxel(const PointCloud& pts, double leaf) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> voxels;  // key (z, y, x)
  for (const auto& p : pts) {
    auto& v =
        voxels[{static_cast<long>(std::floor(p.z() / leaf)), static_cast<long>(std::floor(p.y() / leaf)),
                static_cast<long>(std::floor(p.x() / leaf))}];
    if (v.second == 0) v.first.setZero();
    v.first += p.cast<double>();
    ++v.second;
  }
  PointCloud out;
  for (const auto& [k, v] : voxels) out.push_back((v.first / v.second).cast<float>());
  return out;
}

PointCloud bruteOutliers(const PointCloud& pts, double r, int k) {
  PointCloud out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int n = 0;
    for (std::size_t j = 0; j < pts.size(); ++j)
      if (j != i && (pts[j] - pts[i]).squaredNorm() <= static_cast<float>(r * r)) ++n;
    if (n >= k) out.push_back(pts[i]);
  }
  return out;
}

}  // namespace

TEST_CASE("voxel-grid downsampling gives PCL's centroid per voxel in (z, y, x) voxel order", "[property]") {
  const PointCloud c = randomCloud(20000, 3);
  SweepProcessingOptions o;
  o.voxel_leaf = 0.05;
  o.outlier_radius = 0;
  const PointCloud fast = processSweep(c, o);
  const PointCloud ref = bruteVoxel(c, 0.05);
  REQUIRE(fast.size() == ref.size());
  CHECK(fast.size() < c.size());
  std::size_t worse = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) worse += (fast[i] - ref[i]).norm() > 1e-6f;
  CHECK(worse == 0);
}

TEST_CASE("radius outlier removal keeps points with at least k other points within r", "[property]") {
  PointCloud c = randomCloud(3000, 5);
  c.push_back({5.0f, 5.0f, 5.0f});   // isolated
  c.push_back({5.05f, 5.0f, 5.0f});  // a pair: one neighbour each
  c.push_back({-5.0f, 0.0f, 0.0f});  // a triple at exactly 0.1 m spacing: inclusive radius
  c.push_back({-5.1f, 0.0f, 0.0f});
  c.push_back({-5.0f, 0.1f, 0.0f});
  SweepProcessingOptions o;
  o.voxel_leaf = 0;
  for (const int k : {1, 2, 5}) {
    o.outlier_min_neighbours = k;
    const PointCloud fast = processSweep(c, o);
    CHECK(fast == bruteOutliers(c, 0.10, k));
    CHECK(fast.size() < c.size());
  }
}

TEST_CASE("sweep processing is identical for 1 and 2 threads and run to run", "[determinism]") {
  const PointCloud c = randomCloud(60000, 9);
  SweepProcessingOptions o;  // SPEC defaults
  o.threads = 1;
  const PointCloud a = processSweep(c, o);
  o.threads = 2;
  const PointCloud b = processSweep(c, o);
  const PointCloud b2 = processSweep(c, o);
  REQUIRE(!a.empty());
  CHECK(a == b);
  CHECK(b == b2);
}

TEST_CASE("sweep processing degenerate input", "[unit]") {
  CHECK(processSweep({}, {}).empty());
  CHECK(processSweep({{1, 2, 3}}, {}).empty());  // a lone point is an outlier
  CHECK_THROWS_AS(processSweep({{std::nanf(""), 0, 0}}, {}), vantage::InputError);
  SweepProcessingOptions o;
  o.voxel_leaf = std::nan("");
  CHECK_THROWS_AS(processSweep({{1, 2, 3}}, o), vantage::InputError);
}
