// Elevation map: world-fixed column store and the robot-centred window (see elevation_map.hpp).
#include "vantage/planners/elevation_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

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
  std::int32_t next;  // next bin of the same column in the tile's pool, −1 at the end
};

/// 32 × 32 columns. A column's first bin lives in the tile itself (count 0: empty column), further
/// bins in a linked list in the tile's pool: most columns hold one bin, so a return costs one access
/// to contiguous memory and no allocation.
struct Tile {
  std::array<Bin, kTileSide * kTileSide> first;
  /// Per column: the bin index of the current floor (lowest bin with enough points) and the highest
  /// bin index that can still count, floor((floor zmin + clearance) / bin_height). The floor only
  /// moves down and its zmin only decreases, so the ceiling never rises: a return in a bin above it
  /// can never count and is not stored (this bounds a facade column to ~clearance / bin_height bins).
  std::array<std::int32_t, kTileSide * kTileSide> floor_iz;
  std::array<std::int32_t, kTileSide * kTileSide> ceiling_iz;
  std::vector<Bin> pool;
  Tile() {
    first.fill(Bin{0, 0u, 0.0f, 0.0f, -1});
    floor_iz.fill(std::numeric_limits<std::int32_t>::max());
    ceiling_iz.fill(std::numeric_limits<std::int32_t>::max());
  }
};

std::uint64_t tileKey(std::int64_t tx, std::int64_t ty) noexcept {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) |
         static_cast<std::uint64_t>(static_cast<std::uint32_t>(ty));
}

struct BinRule {
  std::uint32_t floor_points;
  double clearance;
  double bin_height;
};

void updateFloor(Tile& tile, std::size_t column, const Bin& bin, const BinRule& rule) {
  if (bin.count < rule.floor_points || bin.iz > tile.floor_iz[column]) return;
  tile.floor_iz[column] = bin.iz;
  tile.ceiling_iz[column] = static_cast<std::int32_t>(
      std::floor((static_cast<double>(bin.zmin) + rule.clearance) / rule.bin_height));
}

void addToColumn(Tile& tile, std::size_t column, std::int32_t iz, float z, const BinRule& rule) {
  if (iz > tile.ceiling_iz[column]) return;  // above anything that can count (see Tile)
  Bin* bin = &tile.first[column];
  if (bin->count == 0) {
    *bin = Bin{iz, 1u, z, z, -1};
    updateFloor(tile, column, *bin, rule);
    return;
  }
  while (true) {
    if (bin->iz == iz) {
      ++bin->count;
      bin->zmin = std::min(bin->zmin, z);
      bin->zmax = std::max(bin->zmax, z);
      updateFloor(tile, column, *bin, rule);
      return;
    }
    if (bin->next < 0) break;
    bin = &tile.pool[static_cast<std::size_t>(bin->next)];
  }
  // Append to the list; `bin` may be invalidated by the pool's growth, so link by index first.
  const auto index = static_cast<std::int32_t>(tile.pool.size());
  bin->next = index;
  tile.pool.push_back(Bin{iz, 1u, z, z, -1});
  updateFloor(tile, column, tile.pool.back(), rule);
}

/// Visits the bins of a column.
template <class F>
void forEachBin(const Tile& tile, std::size_t column, const F& f) {
  const Bin* bin = &tile.first[column];
  if (bin->count == 0) return;
  while (true) {
    f(*bin);
    if (bin->next < 0) return;
    bin = &tile.pool[static_cast<std::size_t>(bin->next)];
  }
}

/// The floor bin of a column: the lowest bin with `min_floor_points` points, else its lowest bin;
/// nullptr for an empty column. count/min/max of a bin do not depend on the order points arrived in,
/// and bins are searched by iz, not by list position, so neither does the result.
const Bin* floorBin(const Tile& tile, std::size_t column, const ElevationMapOptions& o) noexcept {
  const std::uint32_t need = static_cast<std::uint32_t>(std::max(1, o.min_floor_points));
  const Bin* lowest = nullptr;
  const Bin* floor = nullptr;
  forEachBin(tile, column, [&](const Bin& bin) {
    if (!lowest || bin.iz < lowest->iz) lowest = &bin;
    if (bin.count >= need && (!floor || bin.iz < floor->iz)) floor = &bin;
  });
  return floor ? floor : lowest;
}

/// The height rule (see ElevationMap).
float columnHeight(const Tile& tile, std::size_t column, const ElevationMapOptions& o) noexcept {
  const Bin* floor = floorBin(tile, column, o);
  if (!floor) return std::numeric_limits<float>::quiet_NaN();
  const double ceiling = static_cast<double>(floor->zmin) + o.clearance;
  float h = floor->zmax;
  forEachBin(tile, column, [&](const Bin& bin) {
    if (bin.iz > floor->iz && bin.zmin <= ceiling) h = std::max(h, bin.zmax);
  });
  return h;
}

/// The floor rule (see ElevationMap::floorHeight()).
float columnFloor(const Tile& tile, std::size_t column, const ElevationMapOptions& o) noexcept {
  const Bin* floor = floorBin(tile, column, o);
  return floor ? floor->zmax : std::numeric_limits<float>::quiet_NaN();
}

struct StoreImpl {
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
  /// The tile holding column (ix, iy) and the column's index in it; nullptr when no tile.
  [[nodiscard]] const Tile* find(std::int64_t ix, std::int64_t iy, std::size_t& column) const {
    const auto it =
        tiles.find(tileKey(ix >> kTileBits, iy >> kTileBits));  // arithmetic shift floors negatives
    if (it == tiles.end()) return nullptr;
    column = static_cast<std::size_t>(((iy & kTileMask) << kTileBits) | (ix & kTileMask));
    return it->second.get();
  }
};

std::size_t columnOf(std::int64_t ix, std::int64_t iy) noexcept {
  return static_cast<std::size_t>(((iy & kTileMask) << kTileBits) | (ix & kTileMask));
}

/// Inserts the points `keep` accepts. With several threads, each part owns the tiles of every
/// parts-th stripe of tiles along x and walks the whole cloud in order, so every column sees its returns
/// in the same order as a serial insert: the store is identical for any thread count. (A sweep's
/// returns reach columns at random, so the insert is bound by memory latency, which parts overlap.)
template <class Keep>
std::uint64_t insertPoints(StoreImpl& store, const ElevationMapOptions& o, const PointCloud& points,
                           const Keep& keep) {
  const BinRule rule{static_cast<std::uint32_t>(std::max(1, o.min_floor_points)), o.clearance, o.bin_height};
  const double inv = 1.0 / o.cell;
  const auto bin = [&](float z) {
    return static_cast<std::int32_t>(std::floor(static_cast<double>(z) / o.bin_height));
  };
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(tbb::this_task_arena::max_concurrency());
  const int parts = (threads > 1 && points.size() >= 65536) ? std::min(threads, 64) : 1;
  if (parts == 1) {
    std::uint64_t count = 0;
    for (const auto& p : points) {
      if (!keep(p)) continue;
      const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv)),
                 iy = static_cast<std::int64_t>(std::floor(p.y() * inv));
      addToColumn(store.tile(ix >> kTileBits, iy >> kTileBits), columnOf(ix, iy), bin(p.z()), p.z(), rule);
      ++count;
    }
    return count;
  }
  std::vector<std::unordered_map<std::uint64_t, std::unique_ptr<Tile>>> fresh(
      static_cast<std::size_t>(parts));
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(parts), 0);
  tbb::task_arena arena(parts);
  par::execute(arena, [&] {
    par::parallel_for(
        tbb::blocked_range<int>(0, parts, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int part = r.begin(); part < r.end(); ++part) {
            auto& mine = fresh[static_cast<std::size_t>(part)];
            std::uint64_t last_key = ~0ull, count = 0;
            Tile* last = nullptr;
            for (const auto& p : points) {
              if (!keep(p)) continue;
              const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv)),
                         iy = static_cast<std::int64_t>(std::floor(p.y() * inv));
              const std::int64_t tx = ix >> kTileBits, ty = iy >> kTileBits;
              if (((tx % parts) + parts) % parts != part) continue;
              const std::uint64_t key = tileKey(tx, ty);
              if (key != last_key || !last) {           // tile (-1, -1) has the key ~0, the cache's "none"
                const auto it = store.tiles.find(key);  // read only while parts run
                if (it != store.tiles.end()) {
                  last = it->second.get();
                } else {
                  auto& slot = mine[key];
                  if (!slot) slot = std::make_unique<Tile>();
                  last = slot.get();
                }
                last_key = key;
              }
              addToColumn(*last, columnOf(ix, iy), bin(p.z()), p.z(), rule);
              ++count;
            }
            counts[static_cast<std::size_t>(part)] = count;
          }
        },
        tbb::simple_partitioner());
  });
  for (auto& mine : fresh)
    for (auto& [key, tile] : mine) store.tiles.emplace(key, std::move(tile));  // disjoint keys
  store.last_key = ~0ull;
  store.last_tile = nullptr;
  std::uint64_t total = 0;
  for (const auto c : counts) total += c;
  return total;
}

}  // namespace

struct ElevationMap::Store : StoreImpl {};

ElevationMap::ElevationMap(ElevationMapOptions options)
    : options_(options), store_(std::make_unique<Store>()) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(options_.length) || !positive(options_.cell) || !positive(options_.bin_height) ||
      !(std::isfinite(options_.clearance) && options_.clearance >= 0.0) ||
      !(std::isfinite(options_.max_gap) && options_.max_gap >= 0.0) || !(options_.max_distance > 0.0) ||
      options_.threads < 0 || options_.threads > 1024)
    throw InputError("ElevationMap: length, cell and bin_height must be positive and finite, clearance >= 0");
  if (options_.length / options_.cell > 20000.0)
    throw InputError("ElevationMap: window of more than 20000 cells a side");
  size_ = static_cast<int>(std::ceil(options_.length / options_.cell - 1e-9));
  window_.assign(static_cast<std::size_t>(size_) * size_, std::numeric_limits<float>::quiet_NaN());
  filled_.assign(window_.size(), 0);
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
  const BinRule rule{static_cast<std::uint32_t>(std::max(1, options_.min_floor_points)), options_.clearance,
                     options_.bin_height};
  addToColumn(tile, static_cast<std::size_t>(((iy & kTileMask) << kTileBits) | (ix & kTileMask)),
              static_cast<std::int32_t>(std::floor(z / options_.bin_height)), static_cast<float>(z), rule);
  ++point_count_;
}

void ElevationMap::insert(const PointCloud& points) {
  point_count_ += insertPoints(*store_, options_, points, [](const Eigen::Vector3f& p) {
    return p.allFinite() && std::abs(p.x()) <= 1e6f && std::abs(p.y()) <= 1e6f && std::abs(p.z()) <= 1e6f;
  });
}

void ElevationMap::insert(const PointCloud& points, const Eigen::Vector3d& sensor) {
  if (!sensor.allFinite()) throw InputError("ElevationMap::insert: non-finite sensor origin");
  const double r2 = options_.max_distance * options_.max_distance;
  const double sx = sensor.x(), sy = sensor.y();
  point_count_ += insertPoints(*store_, options_, points, [=](const Eigen::Vector3f& p) {
    if (!p.allFinite() || std::abs(p.z()) > 1e6f) return false;
    const double dx = p.x() - sx, dy = p.y() - sy;
    return dx * dx + dy * dy <= r2;
  });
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
      std::size_t column = 0;
      const Tile* tile = store_->find(origin_ix_ + i, origin_iy_ + j, column);
      window_[static_cast<std::size_t>(j) * size_ + i] =
          tile ? columnHeight(*tile, column, options_) : std::numeric_limits<float>::quiet_NaN();
    }
  }
  fillSmallHoles();
}

void ElevationMap::fillSmallHoles() {
  std::fill(filled_.begin(), filled_.end(), std::uint8_t{0});
  const int max_cells = static_cast<int>(std::floor(options_.max_gap / options_.cell + 1e-9));
  if (max_cells <= 0) return;
  const int s = size_;
  const auto at = [s](int i, int j) { return static_cast<std::size_t>(j) * s + i; };
  std::vector<std::uint8_t> seen(window_.size(), 0);
  std::vector<std::pair<int, int>> component, stack;
  std::vector<std::pair<int, int>> rim;
  // Row-major scan and depth-first labelling: the same components in the same order every run.
  for (int j0 = 0; j0 < s; ++j0) {
    for (int i0 = 0; i0 < s; ++i0) {
      if (seen[at(i0, j0)] || !std::isnan(window_[at(i0, j0)])) continue;
      component.clear();
      stack.assign(1, {i0, j0});
      seen[at(i0, j0)] = 1;
      int imin = i0, imax = i0, jmin = j0, jmax = j0;
      bool border = false;
      while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        component.emplace_back(i, j);
        imin = std::min(imin, i);
        imax = std::max(imax, i);
        jmin = std::min(jmin, j);
        jmax = std::max(jmax, j);
        border = border || i == 0 || j == 0 || i == s - 1 || j == s - 1;
        const std::array<std::pair<int, int>, 4> next{{{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}}};
        for (const auto& [a, b] : next) {
          if (a < 0 || b < 0 || a >= s || b >= s || seen[at(a, b)] || !std::isnan(window_[at(a, b)]))
            continue;
          seen[at(a, b)] = 1;
          stack.emplace_back(a, b);
        }
      }
      if (border || imax - imin + 1 > max_cells || jmax - jmin + 1 > max_cells) continue;
      rim.clear();
      for (int j = std::max(0, jmin - 1); j <= std::min(s - 1, jmax + 1); ++j)
        for (int i = std::max(0, imin - 1); i <= std::min(s - 1, imax + 1); ++i) {
          if (std::isnan(window_[at(i, j)]) || filled_[at(i, j)]) continue;
          bool adjacent = false;  // 8-adjacent to a cell of this hole
          for (const auto& [a, b] : component)
            adjacent = adjacent || (std::abs(a - i) <= 1 && std::abs(b - j) <= 1);
          if (adjacent) rim.emplace_back(i, j);
        }
      if (rim.empty()) continue;
      for (const auto& [i, j] : component) {
        double wsum = 0.0, hsum = 0.0;
        for (const auto& [a, b] : rim) {
          const double w = 1.0 / static_cast<double>((a - i) * (a - i) + (b - j) * (b - j));
          wsum += w;
          hsum += w * window_[at(a, b)];
        }
        window_[at(i, j)] = static_cast<float>(hsum / wsum);
        filled_[at(i, j)] = 1;
      }
    }
  }
}

std::optional<double> ElevationMap::height(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  std::size_t column = 0;
  const Tile* tile = store_->find(latticeIndex(x), latticeIndex(y), column);
  if (!tile) return std::nullopt;
  const float h = columnHeight(*tile, column, options_);
  if (std::isnan(h)) return std::nullopt;
  return static_cast<double>(h);
}

std::optional<double> ElevationMap::floorHeight(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  std::size_t column = 0;
  const Tile* tile = store_->find(latticeIndex(x), latticeIndex(y), column);
  if (!tile) return std::nullopt;
  const float h = columnFloor(*tile, column, options_);
  if (std::isnan(h)) return std::nullopt;
  return static_cast<double>(h);
}

Eigen::Vector2d ElevationMap::cellCentre(int i, int j) const noexcept {
  return {(static_cast<double>(origin_ix_ + i) + 0.5) * options_.cell,
          (static_cast<double>(origin_iy_ + j) + 0.5) * options_.cell};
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
  return static_cast<std::size_t>(
      std::count_if(window_.begin(), window_.end(), [](float h) { return !std::isnan(h); }));
}

}  // namespace vantage::planners
