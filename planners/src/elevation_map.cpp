// Elevation map: world-fixed column store and the robot-centred window (see elevation_map.hpp).
#include "vantage/planners/elevation_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "vantage/kernels/error.hpp"

namespace vantage::planners {
namespace {

constexpr int kTileBits = 5;  // 32 × 32 columns a tile
constexpr int kTileSide = 1 << kTileBits;
constexpr std::int64_t kTileMask = kTileSide - 1;

struct Bin {
  std::int32_t iz;
  std::uint32_t count;
  float zmin;
  float zmax;
};

using Column = std::vector<Bin>;  // sorted by iz; ground columns hold one or two bins

struct Tile {
  std::array<Column, kTileSide * kTileSide> columns;
};

std::uint64_t tileKey(std::int64_t tx, std::int64_t ty) noexcept {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) |
         static_cast<std::uint64_t>(static_cast<std::uint32_t>(ty));
}

void addToColumn(Column& column, std::int32_t iz, float z) {
  auto it = std::lower_bound(column.begin(), column.end(), iz, [](const Bin& b, std::int32_t k) { return b.iz < k; });
  if (it != column.end() && it->iz == iz) {
    ++it->count;
    it->zmin = std::min(it->zmin, z);
    it->zmax = std::max(it->zmax, z);
  } else {
    column.insert(it, Bin{iz, 1u, z, z});
  }
}

float columnHeight(const Column& column, const ElevationMapOptions& o) noexcept {
  if (column.empty()) return std::numeric_limits<float>::quiet_NaN();
  std::size_t floor_bin = 0;
  for (std::size_t b = 0; b < column.size(); ++b) {
    if (column[b].count >= static_cast<std::uint32_t>(std::max(1, o.min_floor_points))) {
      floor_bin = b;
      break;
    }
  }
  const double ceiling = static_cast<double>(column[floor_bin].zmin) + o.clearance;
  float h = column[floor_bin].zmax;
  for (std::size_t b = floor_bin + 1; b < column.size() && column[b].zmin <= ceiling; ++b) h = std::max(h, column[b].zmax);
  return h;
}

}  // namespace

struct ElevationMap::Store {
  std::unordered_map<std::uint64_t, std::unique_ptr<Tile>> tiles;
  // Cache of the last tile touched: consecutive returns of a sweep mostly fall in the same tile.
  std::uint64_t last_key = ~0ull;
  Tile* last_tile = nullptr;

  Tile& tile(std::int64_t tx, std::int64_t ty) {
    const std::uint64_t key = tileKey(tx, ty);
    if (key == last_key && last_tile) return *last_tile;
    auto& slot = tiles[key];
    if (!slot) slot = std::make_unique<Tile>();
    last_key = key;
    last_tile = slot.get();
    return *slot;
  }
  [[nodiscard]] const Column* find(std::int64_t ix, std::int64_t iy) const {
    const auto it = tiles.find(tileKey(ix >> kTileBits, iy >> kTileBits));  // arithmetic shift floors negatives
    if (it == tiles.end()) return nullptr;
    return &it->second->columns[static_cast<std::size_t>(((iy & kTileMask) << kTileBits) | (ix & kTileMask))];
  }
};

ElevationMap::ElevationMap(ElevationMapOptions options) : options_(options), store_(std::make_unique<Store>()) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(options_.length) || !positive(options_.cell) || !positive(options_.bin_height) ||
      !(std::isfinite(options_.clearance) && options_.clearance >= 0.0))
    throw InputError("ElevationMap: length, cell and bin_height must be positive and finite, clearance >= 0");
  if (options_.length / options_.cell > 20000.0) throw InputError("ElevationMap: window of more than 20000 cells a side");
  size_ = static_cast<int>(std::ceil(options_.length / options_.cell - 1e-9));
  window_.assign(static_cast<std::size_t>(size_) * size_, std::numeric_limits<float>::quiet_NaN());
  recenter(0.0, 0.0);
}

ElevationMap::~ElevationMap() = default;
ElevationMap::ElevationMap(ElevationMap&&) noexcept = default;
ElevationMap& ElevationMap::operator=(ElevationMap&&) noexcept = default;

std::int64_t ElevationMap::latticeIndex(double v) const noexcept {
  return static_cast<std::int64_t>(std::floor(v / options_.cell));
}

void ElevationMap::insertPoint(double x, double y, double z) {
  const std::int64_t ix = latticeIndex(x), iy = latticeIndex(y);
  Tile& tile = store_->tile(ix >> kTileBits, iy >> kTileBits);
  Column& column = tile.columns[static_cast<std::size_t>(((iy & kTileMask) << kTileBits) | (ix & kTileMask))];
  addToColumn(column, static_cast<std::int32_t>(std::floor(z / options_.bin_height)), static_cast<float>(z));
  ++point_count_;
}

void ElevationMap::insert(const PointCloud& points) {
  for (const auto& p : points) {
    if (!p.allFinite() || std::abs(p.x()) > 1e6f || std::abs(p.y()) > 1e6f || std::abs(p.z()) > 1e6f) continue;
    insertPoint(p.x(), p.y(), p.z());
  }
}

void ElevationMap::addGroundDisc(double x, double y, double z, double radius) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(radius) || radius < 0.0)
    throw InputError("ElevationMap::addGroundDisc: non-finite centre or negative radius");
  const double c = options_.cell;
  const std::int64_t i0 = latticeIndex(x - radius), i1 = latticeIndex(x + radius);
  const std::int64_t j0 = latticeIndex(y - radius), j1 = latticeIndex(y + radius);
  for (std::int64_t j = j0; j <= j1; ++j) {
    for (std::int64_t i = i0; i <= i1; ++i) {
      const double cx = (static_cast<double>(i) + 0.5) * c, cy = (static_cast<double>(j) + 0.5) * c;
      if ((cx - x) * (cx - x) + (cy - y) * (cy - y) > radius * radius) continue;
      // Enough points to define the floor on their own (min_floor_points).
      for (int k = 0; k < std::max(1, options_.min_floor_points); ++k) insertPoint(cx, cy, z);
    }
  }
}

void ElevationMap::recenter(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) throw InputError("ElevationMap::recenter: non-finite position");
  origin_ix_ = latticeIndex(x) - size_ / 2;
  origin_iy_ = latticeIndex(y) - size_ / 2;
  for (int j = 0; j < size_; ++j) {
    for (int i = 0; i < size_; ++i) {
      const Column* column = store_->find(origin_ix_ + i, origin_iy_ + j);
      window_[static_cast<std::size_t>(j) * size_ + i] =
          column ? columnHeight(*column, options_) : std::numeric_limits<float>::quiet_NaN();
    }
  }
}

std::optional<double> ElevationMap::height(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  const Column* column = store_->find(latticeIndex(x), latticeIndex(y));
  if (!column || column->empty()) return std::nullopt;
  return static_cast<double>(columnHeight(*column, options_));
}

Eigen::Vector2d ElevationMap::cellCentre(int i, int j) const noexcept {
  return {(static_cast<double>(origin_ix_ + i) + 0.5) * options_.cell, (static_cast<double>(origin_iy_ + j) + 0.5) * options_.cell};
}

bool ElevationMap::cellOf(double x, double y, int& i, int& j) const noexcept {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const std::int64_t ii = latticeIndex(x) - origin_ix_, jj = latticeIndex(y) - origin_iy_;
  if (ii < 0 || jj < 0 || ii >= size_ || jj >= size_) return false;
  i = static_cast<int>(ii);
  j = static_cast<int>(jj);
  return true;
}

std::size_t ElevationMap::knownCells() const noexcept {
  return static_cast<std::size_t>(std::count_if(window_.begin(), window_.end(), [](float h) { return !std::isnan(h); }));
}

}  // namespace vantage::planners
