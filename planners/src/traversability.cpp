// Slope, step and roughness filters and the footprint test (see traversability.hpp).
#include "vantage/planners/traversability.hpp"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage::planners {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Offset {
  int di, dj;
};

/// Cell offsets whose centres lie within `radius` of a cell's centre (grid_map's CircleIterator).
std::vector<Offset> discOffsets(double radius, double cell) {
  const int r = static_cast<int>(std::floor(radius / cell + 1e-9));
  const double r2 = (radius / cell) * (radius / cell) + 1e-9;
  std::vector<Offset> out;
  for (int dj = -r; dj <= r; ++dj)
    for (int di = -r; di <= r; ++di)
      if (di * di + dj * dj <= r2) out.push_back({di, dj});
  return out;
}

double term(double x, double critical) noexcept {
  return x < critical ? 1.0 - x / critical : 0.0;
}

/// Felzenszwalb & Huttenlocher's 1-D squared distance transform: d[q] = min_p (q − p)² + f[p]. "No
/// sample" is a large finite f (kFar), which keeps the parabola intersections finite.
constexpr double kFar = 1e20;
void distanceTransform1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                         std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double sp = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    while (sp <= z[k]) {
      --k;
      sp = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = sp;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

template <class Body>
void forEachRow(int rows, int threads, const Body& body) {
  // Rows are independent and each cell's value depends only on the input grid, so neither the
  // partition nor the thread count can change a result.
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  par::execute(arena, [&] {
    par::parallel_for(
        tbb::blocked_range<int>(0, rows, 8),
        [&](const tbb::blocked_range<int>& r) {
          for (int j = r.begin(); j < r.end(); ++j) body(j);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace

TraversabilityMap::TraversabilityMap(const ElevationMap& map, TraversabilityOptions options,
                                     const std::vector<std::uint8_t>* obstructed)
    : options_(options) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(options_.slope_critical) || !positive(options_.step_critical) ||
      !positive(options_.roughness_critical) || !positive(options_.surface_radius) ||
      !positive(options_.step_first_radius) || !positive(options_.step_second_radius) ||
      !positive(options_.slope_limit) ||
      !(std::isfinite(options_.footprint_radius) && options_.footprint_radius >= 0.0) ||
      !std::isfinite(options_.safe_threshold) || options_.step_critical_cells <= 0 || options_.threads < 0 ||
      options_.threads > 1024)
    throw InputError("TraversabilityMap: critical values, radii and limits must be positive and finite");

  size_ = map.size();
  cell_ = map.cell();
  origin_ix_ = map.originIndexX();
  origin_iy_ = map.originIndexY();
  const std::size_t n = static_cast<std::size_t>(size_) * size_;
  const std::vector<float>& h = map.windowHeights();
  slope_.assign(n, kNaN);
  step_.assign(n, kNaN);
  rough_.assign(n, kNaN);
  trav_.assign(n, kNaN);
  safe_.assign(n, 0);

  const auto surface = discOffsets(options_.surface_radius, cell_);
  const auto first = discOffsets(options_.step_first_radius, cell_);
  const auto second = discOffsets(options_.step_second_radius, cell_);
  const int s = size_;
  const auto inside = [s](int i, int j) { return i >= 0 && j >= 0 && i < s && j < s; };

  // Pass 1: plane fit (slope, roughness) and the first step window (max − min height).
  std::vector<float> step_height(n, kNaN);
  forEachRow(size_, options_.threads, [&](int j) {
    for (int i = 0; i < s; ++i) {
      const std::size_t c = index(i, j);
      if (std::isnan(h[c])) continue;
      float hmin = h[c], hmax = h[c];
      for (const auto& o : first) {
        const int a = i + o.di, b = j + o.dj;
        if (!inside(a, b)) continue;
        const float v = h[index(a, b)];
        if (std::isnan(v)) continue;
        hmin = std::min(hmin, v);
        hmax = std::max(hmax, v);
      }
      step_height[c] = hmax - hmin;

      // One pass of moments; coordinates relative to the cell keep them well conditioned.
      int k = 0;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
      for (const auto& o : surface) {
        const int a = i + o.di, b = j + o.dj;
        if (!inside(a, b)) continue;
        const float v = h[index(a, b)];
        if (std::isnan(v)) continue;
        const Eigen::Vector3d p(o.di * cell_, o.dj * cell_, static_cast<double>(v) - h[c]);
        sum += p;
        moments.noalias() += p * p.transpose();
        ++k;
      }
      if (k < 3) continue;  // no plane: the cell stays unknown
      const Eigen::Vector3d mean = sum / k;
      const Eigen::Matrix3d scatter = moments - k * mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(scatter);  // closed form for 3 × 3: no iteration, same result every run
      Eigen::Vector3d normal = eig.eigenvectors().col(0);
      if (normal.z() < 0.0) normal = -normal;
      slope_[c] = static_cast<float>(std::acos(std::clamp(normal.z(), -1.0, 1.0)));
      // Σ d² about the fitted plane is the scatter's smallest eigenvalue.
      rough_[c] = static_cast<float>(std::sqrt(std::max(0.0, eig.eigenvalues()(0)) / (k - 1)));
    }
  });

  // Pass 2: second step window, the three terms, their mean and the safety decision.
  forEachRow(size_, options_.threads, [&](int j) {
    for (int i = 0; i < s; ++i) {
      const std::size_t c = index(i, j);
      if (std::isnan(slope_[c])) continue;
      double step_max = 0.0;
      int critical = 0;
      for (const auto& o : second) {
        const int a = i + o.di, b = j + o.dj;
        if (!inside(a, b)) continue;
        const float v = step_height[index(a, b)];
        if (std::isnan(v)) continue;
        step_max = std::max(step_max, static_cast<double>(v));
        if (v > options_.step_critical) ++critical;
      }
      const double stp =
          std::min(step_max, static_cast<double>(critical) / options_.step_critical_cells * step_max);
      step_[c] = static_cast<float>(stp);
      const double ts = term(slope_[c], options_.slope_critical);
      const double tp = term(stp, options_.step_critical);
      const double tr = term(rough_[c], options_.roughness_critical);
      const double t = (ts + tp + tr) / 3.0;
      trav_[c] = static_cast<float>(t);
      safe_[c] = (t >= options_.safe_threshold && ts > 0.0 && tp > 0.0 && tr > 0.0 &&
                  slope_[c] <= options_.slope_limit)
                     ? 1
                     : 0;
    }
  });

  if (obstructed) {
    if (obstructed->size() != n)
      throw InputError("TraversabilityMap: the obstruction mask needs one entry per cell");
    for (std::size_t c = 0; c < n; ++c)
      if ((*obstructed)[c]) safe_[c] = 0;
  }

  // Clearance of every cell centre: distance to the nearest unsafe cell centre or out-of-window centre
  // (exact Euclidean distance transform), so that most footprint tests are one lookup.
  {
    std::vector<double> grid(n), f(static_cast<std::size_t>(s)), d(static_cast<std::size_t>(s)),
        z(static_cast<std::size_t>(s) + 1);
    std::vector<int> v(static_cast<std::size_t>(s));
    for (std::size_t c = 0; c < n; ++c) grid[c] = safe_[c] ? kFar : 0.0;
    for (int j = 0; j < s; ++j) {
      for (int i = 0; i < s; ++i) f[i] = grid[index(i, j)];
      distanceTransform1d(f, d, v, z);
      for (int i = 0; i < s; ++i) grid[index(i, j)] = d[i];
    }
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j) f[j] = grid[index(i, j)];
      distanceTransform1d(f, d, v, z);
      for (int j = 0; j < s; ++j) grid[index(i, j)] = d[j];
    }
    clearance_.assign(n, 0.0f);
    for (int j = 0; j < s; ++j)
      for (int i = 0; i < s; ++i) {
        const double border = std::min({i + 1, j + 1, s - i, s - j});
        const double g = grid[index(i, j)];
        clearance_[index(i, j)] =
            static_cast<float>(std::min(g >= 0.5 * kFar ? border : std::sqrt(g), border) * cell_);
      }
  }

  unsafe_prefix_.assign(static_cast<std::size_t>(size_) * (size_ + 1), 0);
  for (int j = 0; j < size_; ++j) {
    std::int32_t* row = &unsafe_prefix_[static_cast<std::size_t>(j) * (size_ + 1)];
    for (int i = 0; i < size_; ++i) row[i + 1] = row[i] + (safe_[index(i, j)] ? 0 : 1);
  }
}

Eigen::Vector2d TraversabilityMap::windowMin() const noexcept {
  return {static_cast<double>(origin_ix_) * cell_, static_cast<double>(origin_iy_) * cell_};
}
Eigen::Vector2d TraversabilityMap::windowMax() const noexcept {
  return {static_cast<double>(origin_ix_ + size_) * cell_, static_cast<double>(origin_iy_ + size_) * cell_};
}

bool TraversabilityMap::cellOf(double x, double y, int& i, int& j) const noexcept {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const auto ii = static_cast<std::int64_t>(std::floor(x / cell_)) - origin_ix_;
  const auto jj = static_cast<std::int64_t>(std::floor(y / cell_)) - origin_iy_;
  if (ii < 0 || jj < 0 || ii >= size_ || jj >= size_) return false;
  i = static_cast<int>(ii);
  j = static_cast<int>(jj);
  return true;
}

bool TraversabilityMap::safeAt(double x, double y) const noexcept {
  int i = 0, j = 0;
  return cellOf(x, y, i, j) && safe(i, j);
}

std::size_t TraversabilityMap::safeCells() const noexcept {
  return static_cast<std::size_t>(std::count(safe_.begin(), safe_.end(), std::uint8_t{1}));
}

bool TraversabilityMap::insideFootprint(int i, int j, double x, double y) const noexcept {
  const double cx = (static_cast<double>(origin_ix_ + i) + 0.5) * cell_;
  const double cy = (static_cast<double>(origin_iy_ + j) + 0.5) * cell_;
  const double r = options_.footprint_radius;
  return (cx - x) * (cx - x) + (cy - y) * (cy - y) <= r * r;
}

bool TraversabilityMap::isPoseValid(double x, double y) const noexcept {
  int ic = 0, jc = 0;
  if (!cellOf(x, y, ic, jc) || !safe(ic, jc))
    return false;  // the cell under the centre is always in the footprint
  const double r = options_.footprint_radius;
  // (x, y) is within half a cell diagonal of its cell's centre, so the triangle inequality decides
  // from the centre's clearance unless the footprint's rim is within that distance of an unsafe centre.
  const double clearance = clearance_[index(ic, jc)];
  const double slack = 0.7071067811865476 * cell_ + 1e-6;  // half diagonal, with room for float rounding
  if (clearance - slack > r) return true;
  if (clearance + slack < r) return false;
  const double fx = x / cell_ - 0.5 - static_cast<double>(origin_ix_);  // (x, y) in window cell-centre units
  const double fy = y / cell_ - 0.5 - static_cast<double>(origin_iy_);
  const double rc = r / cell_;
  const int j0 = static_cast<int>(std::ceil(fy - rc)) - 1, j1 = static_cast<int>(std::floor(fy + rc)) + 1;
  for (int j = j0; j <= j1; ++j) {
    const double dy = static_cast<double>(j) - fy;
    if (dy * dy > rc * rc + 1e-9) continue;
    const double w = std::sqrt(std::max(0.0, rc * rc - dy * dy));
    int i0 = static_cast<int>(std::ceil(fx - w)), i1 = static_cast<int>(std::floor(fx + w));
    // Settle the span's ends with the exact test, so that the answer is the brute-force one.
    while (insideFootprint(i0 - 1, j, x, y)) --i0;
    while (i0 <= i1 && !insideFootprint(i0, j, x, y)) ++i0;
    while (insideFootprint(i1 + 1, j, x, y)) ++i1;
    while (i1 >= i0 && !insideFootprint(i1, j, x, y)) --i1;
    if (i0 > i1) continue;
    if (j < 0 || j >= size_ || i0 < 0 || i1 >= size_) return false;  // footprint leaves the window
    const std::int32_t* row = &unsafe_prefix_[static_cast<std::size_t>(j) * (size_ + 1)];
    if (row[i1 + 1] != row[i0]) return false;
  }
  return true;
}

bool TraversabilityMap::isPoseValidBruteForce(double x, double y) const noexcept {
  int ic = 0, jc = 0;
  if (!cellOf(x, y, ic, jc) || !safe(ic, jc)) return false;
  const int reach = static_cast<int>(std::ceil(options_.footprint_radius / cell_)) + 2;
  for (int j = jc - reach; j <= jc + reach; ++j) {
    for (int i = ic - reach; i <= ic + reach; ++i) {
      if (!insideFootprint(i, j, x, y)) continue;
      if (i < 0 || j < 0 || i >= size_ || j >= size_ || !safe(i, j)) return false;
    }
  }
  return true;
}

}  // namespace vantage::planners
