// The terrain a candidate's rays must not pass under (SPEC §2b, "The ground occludes"): a height
// field on a regular xy grid, and the shortening of a ray segment at the first point where it passes
// below the surface. Every kernel and the reference walk shorten their segments with this one
// function, so they agree on where a ray ends.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vantage::kernels {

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
