// Ray segments shortened at the terrain (SPEC §2b): a two-level 2-D walk over the height field, and
// the horizon from one origin that spares it the rays it cannot shorten.
#include "vantage/kernels/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vantage/kernels/error.hpp"

namespace vantage::kernels {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHorizonLift = 1e-6;  // m: how far above every cell a ray the horizon vouches for passes

// Visits the cells of the grid (origin g, cell s, n × m cells) that the xy projection of o + t·d
// crosses for t in [ta, tb], in order, with the sub-interval of t spent in each; stops when visit
// returns true and then returns true. inv = 1 / d per axis (infinite for a zero component).
//
// Two ways to find the next face: Fresh computes each face's t from its index, (g + k·s − o)·inv, so
// that a cell's interval does not depend on where the walk began, and the walk may begin at `from`
// (>= ta) and still give every later cell the interval the walk from ta gives it; otherwise a step
// adds the cell's t extent to the last face (one addition; the walk must begin at ta).
template <bool Fresh, class Visit>
bool walkCells(double ox, double oy, double dx, double dy, double invx, double invy, double gx, double gy,
               double s, int n, int m, double ta, double tb, double from, Visit&& visit) {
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
  const double start = Fresh ? std::max(lo, from) : lo;
  if (!(start < hi)) return false;
  int c[2];
  int step[2], plus[2];
  double tn[2], dt[2];
  auto face = [&](int a, int k) { return (g[a] + static_cast<double>(k) * s - o[a]) * inv[a]; };
  double t = start;
  for (int a = 0; a < 2; ++a) {
    // The cell of the nudged start: a start on a cell face belongs to the cell the ray heads into
    // (or, rounded the other way, to the one before it, which the walk then leaves at once).
    const double p = o[a] + (start + 1e-9 * (hi - start)) * d[a];
    c[a] = std::clamp(static_cast<int>(std::floor((p - g[a]) / s)), 0, cells[a] - 1);
    step[a] = d[a] > 0.0 ? 1 : -1;
    plus[a] = d[a] > 0.0 ? 1 : 0;
    if (d[a] == 0.0) {
      tn[a] = dt[a] = kInf;
    } else {
      tn[a] = face(a, c[a] + plus[a]);
      if constexpr (!Fresh) dt[a] = s * std::abs(inv[a]);
    }
  }
  if (Fresh && start > lo) {
    // A walk begun later must be in the cell the walk from lo is in at `start`, entering it where that
    // walk does. The nudge may have carried the start over a face: step back while the cell's entry
    // face comes after the start. The walk then enters at the later of the entry faces, or at lo
    // (faces increase along an axis, so that is the last face the walk from lo crossed).
    double entry = lo;
    for (int a = 0; a < 2; ++a) {
      if (d[a] == 0.0) continue;
      while (face(a, c[a] + 1 - plus[a]) > start && c[a] - step[a] >= 0 && c[a] - step[a] < cells[a])
        c[a] -= step[a];
      tn[a] = face(a, c[a] + plus[a]);
      entry = std::max(entry, face(a, c[a] + 1 - plus[a]));
    }
    t = std::min(entry, start);
  }
  // The steps, with each axis's state in scalars (never indexed by the run-time axis, so that they
  // stay in registers); the same operations as face() and the addition, in the same order. The two
  // axes are written out: one step shared by both through references measured 1.05-1.08x slower
  // (BM_FacadeGroundClip/horizon:1).
  int cx = c[0], cy = c[1];
  double tnx = tn[0], tny = tn[1];
  const int sx = step[0], sy = step[1], px = plus[0], py = plus[1];
  const double dtx = Fresh ? 0.0 : dt[0], dty = Fresh ? 0.0 : dt[1];
  while (true) {
    if (tnx <= tny) {
      const double t_next = std::min(std::max(t, tnx), hi);
      if (visit(cx, cy, t, t_next)) return true;
      if (t_next >= hi) return false;
      cx += sx;
      if (cx < 0 || cx >= n) return false;
      if constexpr (Fresh) {
        tnx = (gx + static_cast<double>(cx + px) * s - ox) * invx;
      } else {
        tnx += dtx;
      }
      t = t_next;
    } else {
      const double t_next = std::min(std::max(t, tny), hi);
      if (visit(cx, cy, t, t_next)) return true;
      if (t_next >= hi) return false;
      cy += sy;
      if (cy < 0 || cy >= m) return false;
      if constexpr (Fresh) {
        tny = (gy + static_cast<double>(cy + py) * s - oy) * invy;
      } else {
        tny += dty;
      }
      t = t_next;
    }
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
  return clip(o, d, t0, t1, 0.0);
}

double TerrainHeightfield::clip(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1,
                                double above_until) const noexcept {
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
  // The blocks are walked with faces computed from their indices, so a walk begun at above_until
  // gives each later block the interval the walk from t0 gives it; inside a block the cells are
  // stepped by addition from the block's entry, as in any walk of the block.
  walkCells<true>(o.x(), o.y(), d.x(), d.y(), invx, invy, x0_, y0_, block, bx_, by_, t0, t1, above_until,
                  [&](int bi, int bj, double ua, double ub) {
                    const double bmax = static_cast<double>(
                        block_max_[static_cast<std::size_t>(bj) * static_cast<std::size_t>(bx_) +
                                   static_cast<std::size_t>(bi)]);
                    if (std::min(o.z() + ua * d.z(), o.z() + ub * d.z()) >= bmax) return false;
                    return walkCells<false>(o.x(), o.y(), d.x(), d.y(), invx, invy, x0_, y0_, cell_, nx_, ny_,
                                            ua, ub, ua, [&](int i, int j, double va, double vb) {
                                              return below(static_cast<double>(height(i, j)), va, vb, hit);
                                            });
                  });
  return hit;
}

double TerrainHorizon::aboveUntil(const Eigen::Vector3d& d) const noexcept {
  if (sectors_.empty()) return 0.0;
  const double h2 = d.x() * d.x() + d.y() * d.y();
  if (!(h2 > 0.0)) return 0.0;
  const Sector& s = sectors_[static_cast<std::size_t>(sector(d.x(), d.y()))];
  const double h = std::sqrt(h2);
  if (d.z() >= s.slope * h) return kInf;  // clears(d)
  // Before the ray is over the nearest tall block it crosses only lower ones; falling, it stays above
  // them until its height comes down to the highest of them (both with 1 µm to spare, and the
  // distance shortened by a part in 10^9 for its rounding).
  double t = s.tall / h * (1.0 - 1e-9);
  if (d.z() < 0.0) t = std::min(t, (oz_ - s.low - kHorizonLift) / -d.z());
  return t > 0.0 ? t : 0.0;
}

TerrainHorizon TerrainHeightfield::horizon(const Eigen::Vector3d& origin, double range) const {
  constexpr int n = TerrainHorizon::kSectors;
  TerrainHorizon out;
  out.oz_ = origin.z();
  // No block in a sector: every ray clears it, and it is above everything all the way.
  std::vector<TerrainHorizon::Sector> sec(static_cast<std::size_t>(n), {-kInf, kInf, -kInf});
  if (empty()) {
    out.sectors_ = std::move(sec);
    return out;
  }
  const double ox = origin.x(), oy = origin.y(), oz = origin.z();
  const double block = cell_ * kBlock;
  auto raise = [&](int s0, int s1, double slope, double tall, double low) {  // sectors s0..s1, no wrap
    auto one = [&](int s) {
      TerrainHorizon::Sector& x = sec[static_cast<std::size_t>(s)];
      x.slope = std::max(x.slope, slope);
      x.tall = std::min(x.tall, tall);
      x.low = std::max(x.low, low);
    };
    for (int s = std::max(0, s0 - 1); s <= std::min(n - 1, s1 + 1); ++s) one(s);  // widened by one
    if (s0 == 0) one(n - 1);
    if (s1 == n - 1) one(0);
  };
  for (int bj = 0; bj < by_; ++bj) {
    const double y0 = y0_ + bj * block, y1 = y0_ + std::min((bj + 1) * kBlock, ny_) * cell_;
    for (int bi = 0; bi < bx_; ++bi) {
      const double x0 = x0_ + bi * block, x1 = x0_ + std::min((bi + 1) * kBlock, nx_) * cell_;
      const double h =
          static_cast<double>(block_max_[static_cast<std::size_t>(bj) * static_cast<std::size_t>(bx_) +
                                         static_cast<std::size_t>(bi)]);
      // Horizontal distances from the origin to the nearest and the farthest point of the block.
      const double ex = std::max({x0 - ox, 0.0, ox - x1}), ey = std::max({y0 - oy, 0.0, oy - y1});
      const double s_min = std::hypot(ex, ey);
      if (s_min > range) continue;  // out of reach
      const double fx = std::max(std::abs(x0 - ox), std::abs(x1 - ox));
      const double fy = std::max(std::abs(y0 - oy), std::abs(y1 - oy));
      const double s_max = std::hypot(fx, fy);
      // The least slope that keeps a ray kHorizonLift above h over [s_min, s_max]: a rising ray is
      // lowest where it enters the block, a falling one where it leaves it.
      const double rise = h - oz + kHorizonLift;
      const double slope = rise > 0.0 ? (s_min > 0.0 ? rise / s_min : kInf) : rise / s_max;
      const double tall = rise > 0.0 ? s_min : kInf;
      const double low = rise > 0.0 ? -kInf : h;
      if (ex == 0.0 && ey == 0.0) {  // the origin is over the block: every direction crosses it
        raise(0, n - 1, slope, tall, low);
        continue;
      }
      const double cx[4] = {x0 - ox, x1 - ox, x0 - ox, x1 - ox}, cy[4] = {y0 - oy, y0 - oy, y1 - oy, y1 - oy};
      if (y0 <= oy && oy <= y1 && x1 > ox) {  // astride the +x half-line: the sector range wraps
        int top = 0, bottom = n - 1;
        for (int k = 0; k < 4; ++k) {
          if (cx[k] == 0.0 && cy[k] == 0.0) continue;
          const int s = TerrainHorizon::sector(cx[k], cy[k]);
          if (cy[k] >= 0.0) top = std::max(top, s);
          if (cy[k] < 0.0) bottom = std::min(bottom, s);
        }
        raise(0, top, slope, tall, low);
        raise(bottom, n - 1, slope, tall, low);
        continue;
      }
      int lo = n - 1, hi = 0;
      for (int k = 0; k < 4; ++k) {
        if (cx[k] == 0.0 && cy[k] == 0.0) continue;
        const int s = TerrainHorizon::sector(cx[k], cy[k]);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      raise(lo, hi, slope, tall, low);
    }
  }
  out.sectors_ = std::move(sec);
  return out;
}

}  // namespace vantage::kernels
