// Height field of the known floor over the ROI (SPEC §2b).
#include "vantage/engine/terrain_occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include <octomap/OcTree.h>

#include "vantage/kernels/error.hpp"

namespace vantage {

kernels::TerrainHeightfield terrainFromElevation(const planners::ElevationMap& elevation, const Aabb& roi,
                                                 double margin, bool beyond_roi) {
  if (!roi.valid()) throw InputError("terrain: the ROI must be a finite box");
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw InputError("terrain: the margin must be >= 0");
  const double cell = elevation.cell();
  // The lattice cells that cover the ROI's xy extent (ri0..rj1) and, beyond_roi, the window's too.
  const auto ri0 = static_cast<std::int64_t>(std::floor(roi.min.x() / cell));
  const auto rj0 = static_cast<std::int64_t>(std::floor(roi.min.y() / cell));
  const auto ri1 = static_cast<std::int64_t>(std::floor(roi.max.x() / cell));
  const auto rj1 = static_cast<std::int64_t>(std::floor(roi.max.y() / cell));
  auto i0 = ri0, j0 = rj0, i1 = ri1, j1 = rj1;
  if (beyond_roi && elevation.size() > 0) {
    const Eigen::Vector2d lo = elevation.cellCentre(0, 0),
                          hi = elevation.cellCentre(elevation.size() - 1, elevation.size() - 1);
    i0 = std::min(i0, static_cast<std::int64_t>(std::floor(lo.x() / cell)));
    j0 = std::min(j0, static_cast<std::int64_t>(std::floor(lo.y() / cell)));
    i1 = std::max(i1, static_cast<std::int64_t>(std::floor(hi.x() / cell)));
    j1 = std::max(j1, static_cast<std::int64_t>(std::floor(hi.y() / cell)));
  }
  const auto in_roi = [&](int i, int j) {
    const std::int64_t a = i0 + i, b = j0 + j;
    return a >= ri0 && a <= ri1 && b >= rj0 && b <= rj1;
  };
  const std::int64_t nx64 = i1 - i0 + 1, ny64 = j1 - j0 + 1;
  if (nx64 * ny64 > (std::int64_t{1} << 28)) throw InputError("terrain: the ROI is too large for its cell");
  const int nx = static_cast<int>(nx64), ny = static_cast<int>(ny64);
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<float> h(n, std::numeric_limits<float>::quiet_NaN());
  std::deque<std::size_t> queue;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (static_cast<double>(i0 + i) + 0.5) * cell,
                   y = (static_cast<double>(j0 + j) + 0.5) * cell;
      const std::size_t k =
          static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
      if (!in_roi(i, j)) {
        // Beyond the ROI the occupancy map holds nothing, so the field stands for what the window saw
        // there: the top of the column (a wall, a parked car), not its floor. No fill from or into it.
        if (const auto top = elevation.height(x, y)) h[k] = static_cast<float>(*top - margin);
        continue;
      }
      if (const auto f = elevation.floorHeight(x, y)) {
        h[k] = static_cast<float>(*f - margin);
        queue.push_back(k);
      }
    }
  if (queue.empty() && std::all_of(h.begin(), h.end(), [](float v) { return std::isnan(v); })) return {};
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    const int i = static_cast<int>(k % static_cast<std::size_t>(nx)),
              j = static_cast<int>(k / static_cast<std::size_t>(nx));
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int e = 0; e < 4; ++e) {
      const int a = i + di[e], b = j + dj[e];
      if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
      const std::size_t m =
          static_cast<std::size_t>(b) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(a);
      if (!std::isnan(h[m]) || !in_roi(a, b)) continue;
      h[m] = h[k];
      queue.push_back(m);
    }
  }
  for (auto& v : h)  // beyond the ROI, ground the window has not seen: no terrain
    if (std::isnan(v)) v = kNoTerrain;
  return kernels::TerrainHeightfield(static_cast<double>(i0) * cell, static_cast<double>(j0) * cell, cell, nx,
                                     ny, std::move(h));
}

std::vector<std::uint8_t> obstructedCells(const planners::ElevationMap& elevation, const OccupancyMap& map,
                                          const Aabb& roi, double floor_gap, double body_height) {
  if (!(floor_gap >= 0.0) || !(body_height > floor_gap) || !std::isfinite(body_height))
    throw InputError("body check: needs 0 <= floor gap < body height");
  const int s = elevation.size();
  std::vector<std::uint8_t> out(static_cast<std::size_t>(s) * static_cast<std::size_t>(s), 0);
  const octomap::OcTree& tree = map.tree();
  const double res = tree.getResolution();
  const double occ = tree.getOccupancyThres();
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) {
      const Eigen::Vector2d c = elevation.cellCentre(i, j);
      if (c.x() < roi.min.x() || c.x() > roi.max.x() || c.y() < roi.min.y() || c.y() > roi.max.y()) continue;
      const auto floor = elevation.floorHeight(c.x(), c.y());
      if (!floor) continue;
      const double z0 = std::max(*floor + floor_gap, roi.min.z()),
                   z1 = std::min(*floor + body_height, roi.max.z());
      for (auto k = static_cast<std::int64_t>(std::floor(z0 / res));
           (static_cast<double>(k) + 0.5) * res <= z1; ++k) {
        const double z = (static_cast<double>(k) + 0.5) * res;
        if (z < z0) continue;
        const octomap::OcTreeNode* node = tree.search(c.x(), c.y(), z);
        if (!node || node->getOccupancy() > occ) {
          out[static_cast<std::size_t>(j) * static_cast<std::size_t>(s) + static_cast<std::size_t>(i)] = 1;
          break;
        }
      }
    }
  return out;
}

}  // namespace vantage
