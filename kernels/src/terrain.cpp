// Ray segments shortened at the terrain (SPEC §2b): a two-level 2-D walk over the height field.
#include "vantage/kernels/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vantage/kernels/error.hpp"

namespace vantage::kernels {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Visits the cells of the grid (origin g, cell s, n × m cells) that the xy projection of o + t·d
// crosses for t in [ta, tb], in order, with the sub-interval of t spent in each; stops when visit
// returns true and then returns true. inv = 1 / d per axis (infinite for a zero component): a step
// costs an addition, not a division (this walk runs for every candidate ray).
template <class Visit>
bool walkCells(double ox, double oy, double dx, double dy, double invx, double invy, double gx, double gy,
               double s, int n, int m, double ta, double tb, Visit&& visit) {
  double lo = ta, hi = tb;
  const double o[2] = {ox, oy}, d[2] = {dx, dy}, inv[2] = {invx, invy}, g[2] = {gx, gy};
  const int cells[2] = {n, m};
  for (int a = 0; a < 2; ++a) {
    const double g1 = g[a] + static_cast<double>(cells[a]) * s;
    if (d[a] == 0.0) {
      if (o[a] < g[a] || o[a] >= g1) return false;
      continue;
    }
    double t_in = (g[a] - o[a]) * inv[a], t_out = (g1 - o[a]) * inv[a];
    if (t_in > t_out) std::swap(t_in, t_out);
    lo = std::max(lo, t_in);
    hi = std::min(hi, t_out);
  }
  if (!(lo < hi)) return false;
  int c[2];
  int step[2];
  double tn[2], dt[2];
  for (int a = 0; a < 2; ++a) {
    // The cell of the interval's midpoint-nudged start: a start on a cell face belongs to the cell the
    // ray heads into.
    const double p = o[a] + (lo + 1e-9 * (hi - lo)) * d[a];
    c[a] = std::clamp(static_cast<int>(std::floor((p - g[a]) / s)), 0, cells[a] - 1);
    step[a] = d[a] > 0.0 ? 1 : -1;
    if (d[a] == 0.0) {
      tn[a] = dt[a] = kInf;
    } else {
      const double face = g[a] + static_cast<double>(c[a] + (d[a] > 0.0 ? 1 : 0)) * s;
      tn[a] = (face - o[a]) * inv[a];
      dt[a] = s * std::abs(inv[a]);
    }
  }
  double t = lo;
  while (true) {
    const int axis = tn[0] <= tn[1] ? 0 : 1;
    const double t_next = std::min(std::max(t, tn[axis]), hi);
    if (visit(c[0], c[1], t, t_next)) return true;
    if (t_next >= hi) return false;
    c[axis] += step[axis];
    if (c[axis] < 0 || c[axis] >= cells[axis]) return false;
    tn[axis] += dt[axis];
    t = t_next;
  }
}

}  // namespace

TerrainHeightfield::TerrainHeightfield(double x0, double y0, double cell, int nx, int ny,
                                       std::vector<float> heights)
    : x0_(x0), y0_(y0), cell_(cell), nx_(nx), ny_(ny), heights_(std::move(heights)) {
  if (!std::isfinite(x0) || !std::isfinite(y0)) throw InputError("terrain origin must be finite");
  if (!(cell > 0.0) || !std::isfinite(cell)) throw InputError("terrain cell must be positive and finite");
  if (nx < 0 || ny < 0) throw InputError("terrain size must not be negative");
  if (heights_.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny))
    throw InputError("terrain needs " + std::to_string(static_cast<long long>(nx) * ny) + " heights, got " +
                     std::to_string(heights_.size()));
  for (float h : heights_)
    if (!std::isfinite(h)) throw InputError("terrain heights must be finite");
  bx_ = (nx + kBlock - 1) / kBlock;
  by_ = (ny + kBlock - 1) / kBlock;
  block_max_.assign(static_cast<std::size_t>(bx_) * static_cast<std::size_t>(by_),
                    -std::numeric_limits<float>::infinity());
  max_height_ = -std::numeric_limits<float>::infinity();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const float h = height(i, j);
      float& b = block_max_[static_cast<std::size_t>(j / kBlock) * static_cast<std::size_t>(bx_) +
                            static_cast<std::size_t>(i / kBlock)];
      b = std::max(b, h);
      max_height_ = std::max(max_height_, h);
    }
}

double TerrainHeightfield::clip(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0,
                                double t1) const noexcept {
  if (empty() || !(t0 < t1)) return t1;
  const double z0 = o.z() + t0 * d.z(), z1 = o.z() + t1 * d.z();
  if (std::min(z0, z1) >= static_cast<double>(max_height_)) return t1;  // clears every cell
  // z(t) is linear, so over an interval its lowest value is at one end.
  auto below = [&](double h, double ua, double ub, double& hit) {
    const double za = o.z() + ua * d.z();
    if (za < h) {
      hit = ua;
      return true;
    }
    const double zb = o.z() + ub * d.z();
    if (zb < h && d.z() < 0.0) {
      hit = std::clamp((h - o.z()) / d.z(), ua, ub);
      return true;
    }
    return false;
  };
  double hit = t1;
  const double block = cell_ * kBlock;
  const double invx = d.x() != 0.0 ? 1.0 / d.x() : kInf, invy = d.y() != 0.0 ? 1.0 / d.y() : kInf;
  walkCells(o.x(), o.y(), d.x(), d.y(), invx, invy, x0_, y0_, block, bx_, by_, t0, t1,
            [&](int bi, int bj, double ua, double ub) {
              const double bmax = static_cast<double>(
                  block_max_[static_cast<std::size_t>(bj) * static_cast<std::size_t>(bx_) +
                             static_cast<std::size_t>(bi)]);
              if (std::min(o.z() + ua * d.z(), o.z() + ub * d.z()) >= bmax) return false;
              return walkCells(o.x(), o.y(), d.x(), d.y(), invx, invy, x0_, y0_, cell_, nx_, ny_, ua, ub,
                               [&](int i, int j, double va, double vb) {
                                 return below(static_cast<double>(height(i, j)), va, vb, hit);
                               });
            });
  return hit;
}

}  // namespace vantage::kernels
