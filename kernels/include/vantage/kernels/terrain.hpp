// The terrain a candidate's rays must not pass under (SPEC §2b, "The ground occludes"): a height
// field on a regular xy grid, and the shortening of a ray segment at the first point where it passes
// below the surface. Every kernel and the reference walk shorten their segments with this one
// function, so they agree on where a ray ends.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vantage::kernels {

class TerrainHeightfield;

/// What a height field can hide from one origin, for sparing the clip work it cannot change: per
/// sector of azimuth, from the maxima of the field's 8 × 8-cell blocks within reach, (1) the least slope
/// (tan of the elevation) with which a ray stays above every block of the sector, (2) the nearest block
/// that rises above the origin and (3) the highest of the blocks below the origin. Conservative:
/// clears(d) is true only when the ray o + t·d passes at least 1 µm above every cell it crosses for t up
/// to the range the horizon was built for, so that TerrainHeightfield::clip(o, d, t0, t1) returns t1 for
/// every t1 up to that range; aboveUntil(d) is a t before which the ray provably passes above every cell
/// (0 when nothing is known). Either may understate what holds; neither changes a clip's result.
/// \note Threading guarantees: immutable after construction; its methods may be called concurrently.
class TerrainHorizon {
 public:
  /// Azimuth sectors, equal steps of a pseudo-angle (|x| + |y| normalised: monotone in the azimuth,
  /// no trigonometry): 0.2-0.5° each.
  static constexpr int kSectors = 1024;

  /// Knows nothing: no ray is cleared, aboveUntil() is 0.
  TerrainHorizon() = default;

  /// Whether the ray from the origin along the unit direction d provably never passes below the
  /// terrain within the range (see the class note).
  [[nodiscard]] bool clears(const Eigen::Vector3d& d) const noexcept {
    if (sectors_.empty()) return false;
    const double h2 = d.x() * d.x() + d.y() * d.y();
    if (!(h2 > 0.0)) return false;  // a vertical ray: left to the clip
    return d.z() >= sectors_[static_cast<std::size_t>(sector(d.x(), d.y()))].slope * std::sqrt(h2);
  }

  /// A t >= 0 before which the ray from the origin along the unit direction d passes above every cell:
  /// infinite (the whole range) when clears(d), else until it reaches the sector's nearest block that
  /// rises above the origin and, falling, until it comes down to the highest of the others. A segment
  /// that ends before it is not shortened; any other, pass it to TerrainHeightfield::clip. One
  /// sector lookup answers both, so a caller needs only this.
  [[nodiscard]] double aboveUntil(const Eigen::Vector3d& d) const noexcept;

  /// The sector of the horizontal direction (x, y), not both zero.
  [[nodiscard]] static int sector(double x, double y) noexcept {
    const double r = y / (std::abs(x) + std::abs(y));                // in [-1, 1]
    const double a = x >= 0.0 ? (y >= 0.0 ? r : 4.0 + r) : 2.0 - r;  // in [0, 4], anticlockwise from +x
    const int s = static_cast<int>(a * (kSectors / 4.0));
    return s < 0 ? 0 : (s >= kSectors ? kSectors - 1 : s);
  }

 private:
  friend class TerrainHeightfield;
  struct Sector {  // each already the bound over the sector and its two neighbours
    double slope;  // least slope that clears every block
    double tall;   // horizontal distance to the nearest block higher than the origin less 1 µm
    double low;    // highest of the other blocks
  };
  double oz_ = 0.0;  // the origin's height
  std::vector<Sector> sectors_;
};

/// Heights on the grid of cells [x0 + i·cell, x0 + (i+1)·cell) × [y0 + j·cell, y0 + (j+1)·cell),
/// i < nx, j < ny, row-major (i fastest). Every height is finite (fill unknown cells before building
/// one: see vantage::terrainFromElevation). Outside the grid there is no terrain.
/// \note Threading guarantees: immutable after construction; clip() may be called concurrently.
class TerrainHeightfield {
 public:
  /// An empty field: clip() never shortens anything.
  TerrainHeightfield() = default;
  /// Throws vantage::InputError for a non-positive or non-finite cell, non-finite origin or heights,
  /// or a height count other than nx·ny.
  TerrainHeightfield(double x0, double y0, double cell, int nx, int ny, std::vector<float> heights);

  [[nodiscard]] bool empty() const noexcept { return nx_ == 0 || ny_ == 0; }
  [[nodiscard]] double x0() const noexcept { return x0_; }
  [[nodiscard]] double y0() const noexcept { return y0_; }
  [[nodiscard]] double cell() const noexcept { return cell_; }
  [[nodiscard]] int nx() const noexcept { return nx_; }
  [[nodiscard]] int ny() const noexcept { return ny_; }
  [[nodiscard]] float height(int i, int j) const noexcept {
    return heights_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                    static_cast<std::size_t>(i)];
  }

  /// End of the segment o + t·d, t ∈ [t0, t1], shortened to the first t at which the point lies
  /// strictly below the surface of the cell under it (t0 itself when it starts below; t1 when it never
  /// passes below). Exact for the piecewise-constant surface: the segment is followed cell by cell
  /// (a 2-D Amanatides–Woo walk, skipping blocks of cells whose highest height it clears).
  [[nodiscard]] double clip(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0,
                            double t1) const noexcept;
  /// The same clip, told that the ray passes above every cell for t < above_until (a
  /// TerrainHorizon's aboveUntil(d) for this origin): the walk begins there, and the result is the
  /// one clip(o, d, t0, t1) gives, bit for bit.
  [[nodiscard]] double clip(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1,
                            double above_until) const noexcept;

  /// The horizon of the field seen from `origin` for rays up to `range` long (see TerrainHorizon),
  /// from the maxima of its 8 × 8-cell blocks. An empty field gives a horizon that every ray clears.
  [[nodiscard]] TerrainHorizon horizon(const Eigen::Vector3d& origin, double range) const;

 private:
  static constexpr int kBlock = 8;  // cells per side of a block of the coarse level
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  int bx_ = 0, by_ = 0;  // blocks per axis
  float max_height_ = 0.0f;
  std::vector<float> heights_;
  std::vector<float> block_max_;  // highest height of each kBlock × kBlock block
};

}  // namespace vantage::kernels
