// Sweep processing (SPEC §1 step 2): voxel-grid downsampling to one centroid per occupied voxel
// (PCL's VoxelGrid rule), then radius outlier removal (PCL's RadiusOutlierRemoval rule: a point is
// kept when at least `outlier_min_neighbours` other points lie within the radius, inclusive).
#include "vantage/engine/sweep_processing.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {
namespace {

constexpr std::int64_t kAxisBias = std::int64_t{1} << 20;  // 21 bits per axis: +-2^20 cells
constexpr std::size_t kGrain = 4096;                       // fixed chunking: results never depend on it

/// Packs cell indices (x fastest varying last, so the order is lexicographic in z, y, x).
std::uint64_t packCell(std::int64_t x, std::int64_t y, std::int64_t z) {
  return static_cast<std::uint64_t>(z + kAxisBias) << 42 | static_cast<std::uint64_t>(y + kAxisBias) << 21 |
         static_cast<std::uint64_t>(x + kAxisBias);
}

std::array<std::int64_t, 3> cellOf(const Eigen::Vector3f& p, double inv) {
  return {static_cast<std::int64_t>(std::floor(p.x() * inv)),
          static_cast<std::int64_t>(std::floor(p.y() * inv)),
          static_cast<std::int64_t>(std::floor(p.z() * inv))};
}

void checkRange(const std::array<std::int64_t, 3>& c, double cell) {
  for (const auto v : c)
    if (v < -kAxisBias || v >= kAxisBias)
      throw InputError("point lies too far from the origin for a " + std::to_string(cell) + " m grid");
}

/// (cell key, point index) for every point, sorted: ties broken by index, so the order is total.
std::vector<std::pair<std::uint64_t, std::uint32_t>> sortedCells(const PointCloud& pts, double cell) {
  const double inv = 1.0 / cell;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(pts.size());
  par::parallel_for(tbb::blocked_range<std::size_t>(0, pts.size(), kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                        const auto c = cellOf(pts[i], inv);
                        checkRange(c, cell);
                        keys[i] = {packCell(c[0], c[1], c[2]), static_cast<std::uint32_t>(i)};
                      }
                    });
  par::parallel_sort(keys.begin(), keys.end());
  return keys;
}

PointCloud voxelDownsample(const PointCloud& pts, double leaf) {
  const auto keys = sortedCells(pts, leaf);
  std::vector<std::size_t> starts;  // first entry of each voxel
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (i == 0 || keys[i].first != keys[i - 1].first) starts.push_back(i);
  starts.push_back(keys.size());
  PointCloud out(starts.size() - 1);
  par::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t v = r.begin(); v < r.end(); ++v) {
                        Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // summed in index order, in double
                        for (std::size_t i = starts[v]; i < starts[v + 1]; ++i)
                          sum += pts[keys[i].second].cast<double>();
                        out[v] = (sum / static_cast<double>(starts[v + 1] - starts[v])).cast<float>();
                      }
                    });
  return out;
}

PointCloud removeOutliers(const PointCloud& pts, double radius, int min_neighbours) {
  // a hashed grid of radius-sized cells: every neighbour lies in the 27 cells around a point
  const auto keys = sortedCells(pts, radius);
  const double inv = 1.0 / radius;
  const float r2 = static_cast<float>(radius * radius);
  std::vector<char> keep(pts.size(), 0);
  par::parallel_for(
      tbb::blocked_range<std::size_t>(0, pts.size(), kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          const auto c = cellOf(pts[i], inv);
          int found = 0;
          for (std::int64_t dz = -1; dz <= 1 && found < min_neighbours; ++dz)
            for (std::int64_t dy = -1; dy <= 1 && found < min_neighbours; ++dy) {
              // x is the fastest-varying part of the key: the three cells dx = -1..1 are one key range
              const std::uint64_t lo = packCell(c[0] - 1, c[1] + dy, c[2] + dz);
              const std::uint64_t hi = packCell(c[0] + 1, c[1] + dy, c[2] + dz);
              auto it = std::lower_bound(keys.begin(), keys.end(), std::make_pair(lo, std::uint32_t{0}));
              for (; it != keys.end() && it->first <= hi && found < min_neighbours; ++it)
                if (it->second != i && (pts[it->second] - pts[i]).squaredNorm() <= r2) ++found;
            }
          keep[i] = found >= min_neighbours;
        }
      });
  PointCloud out;
  out.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (keep[i]) out.push_back(pts[i]);
  return out;
}

}  // namespace

PointCloud processSweep(const PointCloud& points, const SweepProcessingOptions& options) {
  if (std::isnan(options.voxel_leaf) || std::isnan(options.outlier_radius) ||
      std::isinf(options.voxel_leaf) || std::isinf(options.outlier_radius))
    throw InputError("sweep processing: voxel leaf and outlier radius must be finite");
  if (options.outlier_min_neighbours < 0)
    throw InputError("sweep processing: outlier_min_neighbours must be >= 0");
  if (points.size() >= 0xffffffffu) throw InputError("sweep processing: more than 2^32 points");
  for (const auto& p : points)
    if (!p.allFinite()) throw InputError("sweep processing: the cloud contains a non-finite point");
  PointCloud out = points;
  ThreadArena arena(options.threads);
  arena.execute([&] {
    if (options.voxel_leaf > 0) out = voxelDownsample(out, options.voxel_leaf);
    if (options.outlier_radius > 0 && options.outlier_min_neighbours > 0)
      out = removeOutliers(out, options.outlier_radius, options.outlier_min_neighbours);
  });
  return out;
}

}  // namespace vantage
