// The brick grid of the transparent model's whole-ray gains: built from the octree, walked by DDA
// (see brick_grid.hpp).
#include "brick_grid.hpp"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage::scoring {
namespace {

// A class's key: the bits of its (P_o, w).
std::pair<std::uint64_t, std::uint64_t> classBits(double p, double w) noexcept {
  std::pair<std::uint64_t, std::uint64_t> bits;
  std::memcpy(&bits.first, &p, sizeof p);
  std::memcpy(&bits.second, &w, sizeof w);
  return bits;
}

// 2^26 entries (256 MiB): a 5 cm grid of 3.2 × 3.2 × 3.2 km of bricks, far beyond any ROI a
// scoring job has; past it the box scene, whose size follows the map's leaves, is used instead.
constexpr std::size_t kMaxBricks = std::size_t{1} << 26;

}  // namespace

bool BrickGrid::fits(const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi) noexcept {
  std::size_t n = 1;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t extent = (hi[a] >> kShift) - (lo[a] >> kShift) + 1;
    if (extent <= 0 || static_cast<std::size_t>(extent) > kMaxBricks) return false;
    n *= static_cast<std::size_t>(extent);
    if (n > kMaxBricks) return false;
  }
  return true;
}

std::uint32_t BrickGrid::solidBox(const ClassId* vox) noexcept {
  std::uint32_t lo[3] = {kSide - 1, kSide - 1, kSide - 1}, hi[3] = {0, 0, 0};
  for (std::int64_t z = 0; z < kSide; ++z)
    for (std::int64_t y = 0; y < kSide; ++y)
      for (std::int64_t x = 0; x < kSide; ++x) {
        if (vox[voxelInBrick(x, y, z)] == kFree) continue;
        const std::uint32_t v[3] = {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                    static_cast<std::uint32_t>(z)};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], v[a]);
          hi[a] = std::max(hi[a], v[a]);
        }
      }
  // (A mixed brick has a voxel that is not free, so the box is never empty.)
  return lo[0] | lo[1] << 3 | lo[2] << 6 | hi[0] << 9 | hi[1] << 12 | hi[2] << 15;
}

void BrickGrid::clear() {
  ids_.clear();
  last_bits_ = {~0ull, ~0ull};
  last_id_ = kFree;
  free_slots_.clear();
  boxes_.clear();
  entries_.clear();
  entries_.shrink_to_fit();
  pool_.clear();
  pool_.shrink_to_fit();
  narrow_.clear();
  narrow_.shrink_to_fit();
  wide_ = false;
  step_p_.clear();
  ent_.clear();
  prob_.clear();
  weight_.clear();
  leaves_ = 0;
  for (int a = 0; a < 3; ++a) base_[a] = dims_[a] = 0;
}

void BrickGrid::setParams(const kernels::GainParams& params) {
  const double opaque_p = std::nextafter(params.occupied_threshold, 2.0);
  for (std::size_t k = 1; k < prob_.size(); ++k) {
    const double p = prob_[k], w = weight_[k];
    // The reference walk's rule: an unresolved voxel (w < 1) still in the band is opaque.
    const bool opaque = w < 1.0 && p >= params.unknown_low && p <= params.unknown_high;
    step_p_[k] = opaque ? opaque_p : p;
    ent_[k] = w * kernels::voxelInformation(params, p);
  }
}

BrickGrid::ClassId BrickGrid::classOf(double p, double w) {
  if (p < unknown_low_) return kFree;  // transparent whatever its weight
  const auto bits = classBits(p, w);
  if (bits == last_bits_) return last_id_;
  auto it = ids_.find(bits);
  if (it == ids_.end()) {
    if (prob_.size() > std::numeric_limits<ClassId>::max())  // (class ids 0 .. 65 535)
      throw std::length_error("more distinct (P_o, w) pairs than a brick grid's class id holds");
    if (prob_.size() == 256 && !wide_) {  // a byte no longer holds the ids
      pool_.assign(narrow_.begin(), narrow_.end());
      std::vector<std::uint8_t>().swap(narrow_);
      wide_ = true;
    }
    it = ids_.emplace(bits, static_cast<ClassId>(prob_.size())).first;
    prob_.push_back(p);
    weight_.push_back(w);
    step_p_.push_back(0.0);
    ent_.push_back(0.0);
  }
  last_bits_ = bits;
  last_id_ = it->second;
  return last_id_;
}

void BrickGrid::build(const octomap::OcTree& tree, const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi,
                      const kernels::GainParams& params, const kernels::InformationWeights* weights) {
  pour(
      [&](const kernels::VoxelIndex& slo, const kernels::VoxelIndex& shi, auto& emit, std::size_t* leaves,
          std::int64_t count_from_x) { visitTreeLeaves(tree, slo, shi, weights, emit, leaves, count_from_x); },
      lo, hi, params);
}

void BrickGrid::build(const mapfile::Index& file, const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi,
                      const kernels::GainParams& params) {
  pour(
      [&](const kernels::VoxelIndex& slo, const kernels::VoxelIndex& shi, auto& emit, std::size_t* leaves,
          std::int64_t count_from_x) { file.visitLeaves(slo, shi, emit, leaves, count_from_x); },
      lo, hi, params);
}

template <class Visit>
void BrickGrid::pour(const Visit& visit, const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi,
                     const kernels::GainParams& params) {
  clear();
  lo_ = lo;
  hi_ = hi;
  wide_ = true;  // poured two bytes a voxel, narrowed below when the classes allow
  std::size_t n = 1;
  for (int a = 0; a < 3; ++a) {
    base_[a] = lo[a] >> kShift;
    dims_[a] = (hi[a] >> kShift) - base_[a] + 1;
    n *= static_cast<std::size_t>(dims_[a]);
  }
  // Class 0: observed free space, then never-observed space; the others numbered as the slabs below
  // meet them, slab after slab. A class id only indexes the tables, so the numbering changes no result.
  unknown_low_ = params.unknown_low;
  step_p_.assign(1, 0.0);
  ent_.assign(1, 0.0);
  prob_.assign(1, 0.0);
  weight_.assign(1, 1.0);
  unknown_ = classOf(0.5, 1.0);  // space no scan reached (and voxels outside the tree)
  entries_.assign(n, kUniform | unknown_);

  // The grid cut along x into slabs of whole bricks, a fixed number of them whatever the threads,
  // poured in parallel: each slab's traversal writes only its own bricks' entries, into a pool and a
  // class table of its own (ids local to the slab), which are merged below in slab order.
  const std::int64_t slab_bricks = std::max<std::int64_t>(1, (dims_[0] + 63) / 64);
  const std::size_t slabs = static_cast<std::size_t>((dims_[0] + slab_bricks - 1) / slab_bricks);
  struct Slab {
    std::vector<ClassId> pool;
    std::vector<std::pair<double, double>> classes;  // local id -> (P_o, w); 0: free, 1: unknown
    std::map<std::pair<std::uint64_t, std::uint64_t>, ClassId> ids;
    std::size_t leaves = 0;
  };
  std::vector<Slab> parts(slabs);
  const ClassId unknown_local = 1;
  auto pourSlab = [&](std::size_t k) {
    Slab& slab = parts[k];
    slab.classes = {{0.0, 1.0}, {0.5, 1.0}};
    auto local = [&](double p, double w) -> ClassId {
      if (p < unknown_low_) return kFree;
      if (p == 0.5 && w == 1.0) return unknown_local;
      const auto bits = classBits(p, w);
      const auto it = slab.ids.find(bits);
      if (it != slab.ids.end()) return it->second;
      if (slab.classes.size() > std::numeric_limits<ClassId>::max())
        throw std::length_error("more distinct (P_o, w) pairs than a brick grid's class id holds");
      const auto id = static_cast<ClassId>(slab.classes.size());
      slab.classes.emplace_back(p, w);
      slab.ids.emplace(bits, id);
      return id;
    };
    const std::int64_t bx0 = base_[0] + static_cast<std::int64_t>(k) * slab_bricks;
    const std::int64_t bx1 = std::min(bx0 + slab_bricks, base_[0] + dims_[0]) - 1;
    kernels::VoxelIndex slo = lo_, shi = hi_;
    slo[0] = std::max(lo_[0], bx0 * kSide);
    shi[0] = std::min(hi_[0], (bx1 + 1) * kSide - 1);
    auto emit = [&](const Cube& c0, std::int64_t size, double p, double w) {
      const ClassId cls = local(p, w);
      if (size >= kSide) {  // whole bricks (octree cubes of 8 voxels or more are brick-aligned)
        std::int64_t b0[3], b1[3];
        for (int a = 0; a < 3; ++a) {
          b0[a] = std::max(c0[a] >> kShift, base_[a]);
          b1[a] = std::min((c0[a] + size - 1) >> kShift, base_[a] + dims_[a] - 1);
        }
        b0[0] = std::max(b0[0], bx0);  // this slab's bricks only
        b1[0] = std::min(b1[0], bx1);
        for (std::int64_t z = b0[2]; z <= b1[2]; ++z)
          for (std::int64_t y = b0[1]; y <= b1[1]; ++y) {
            const std::size_t row =
                static_cast<std::size_t>(((z - base_[2]) * dims_[1] + (y - base_[1])) * dims_[0]);
            for (std::int64_t x = b0[0]; x <= b1[0]; ++x)
              entries_[row + static_cast<std::size_t>(x - base_[0])] = kUniform | cls;
          }
        return;
      }
      // A cube smaller than a brick lies inside one brick, which then holds its voxels one by one
      // (the voxels outside the range keep the class the brick had: unknown).
      std::uint32_t& e = entries_[brickOf(c0)];
      if (e & kUniform) {
        const auto before = static_cast<ClassId>(e & 0xFFFFu);
        const std::size_t index = slab.pool.size() / kBrickVoxels;
        slab.pool.resize(slab.pool.size() + kBrickVoxels, before);
        e = static_cast<std::uint32_t>(index);
      }
      ClassId* vox = slab.pool.data() + static_cast<std::size_t>(e) * kBrickVoxels;
      for (std::int64_t z = 0; z < size; ++z)
        for (std::int64_t y = 0; y < size; ++y)
          for (std::int64_t x = 0; x < size; ++x) vox[voxelInBrick({c0[0] + x, c0[1] + y, c0[2] + z})] = cls;
    };
    // (The entries no cube reached still hold the grid's unknown_, 1, or 0 where the band makes
    // never-observed space free: the local ids that map to it.)
    visit(slo, shi, emit, &slab.leaves, k == 0 ? std::numeric_limits<std::int64_t>::min() : slo[0]);
  };
  par::parallel_for(
      tbb::blocked_range<std::size_t>(0, slabs, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) pourSlab(k);
      },
      tbb::simple_partitioner());

  // The slabs' classes in the grid's table, slab after slab, and their ids mapped to it.
  std::vector<std::vector<ClassId>> to_global(slabs);
  leaves_ = 0;
  for (std::size_t k = 0; k < slabs; ++k) {
    to_global[k].resize(parts[k].classes.size());
    to_global[k][0] = kFree;
    to_global[k][1] = unknown_;
    for (std::size_t i = 2; i < parts[k].classes.size(); ++i)
      to_global[k][i] = classOf(parts[k].classes[i].first, parts[k].classes[i].second);
    leaves_ += parts[k].leaves;
  }
  // Every entry and pool voxel renamed, in parallel (each slab its own).
  par::parallel_for(
      tbb::blocked_range<std::size_t>(0, slabs, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const std::vector<ClassId>& g = to_global[k];
          for (ClassId& v : parts[k].pool) v = g[v];
          const std::int64_t bx0 = static_cast<std::int64_t>(k) * slab_bricks;
          const std::int64_t bx1 = std::min(bx0 + slab_bricks, dims_[0]);
          for (std::int64_t z = 0; z < dims_[2]; ++z)
            for (std::int64_t y = 0; y < dims_[1]; ++y) {
              const std::size_t row = static_cast<std::size_t>((z * dims_[1] + y) * dims_[0]);
              for (std::int64_t x = bx0; x < bx1; ++x) {
                std::uint32_t& e = entries_[row + static_cast<std::size_t>(x)];
                if (!(e & kUniform)) continue;  // a slot of the slab's pool
                e = kUniform | g[e & 0xFFFFu];
              }
            }
        }
      },
      tbb::simple_partitioner());
  // The voxels of the brick of entry i, in its slab's pool.
  auto slotVoxels = [&](std::size_t i, std::uint32_t e) {
    const auto x = static_cast<std::int64_t>(i % static_cast<std::size_t>(dims_[0]));
    return parts[static_cast<std::size_t>(x / slab_bricks)].pool.data() +
           static_cast<std::size_t>(e) * kBrickVoxels;
  };

  // A brick whose voxels all fell into one class (air seen free with different miss counts is one
  // class here) becomes a uniform entry (each entry on its own: in parallel); the pool keeps the
  // others, in grid order, a byte a voxel when at most 256 classes occur.
  par::parallel_for(tbb::blocked_range<std::size_t>(0, entries_.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        std::uint32_t& e = entries_[i];
                        if (e & kUniform) continue;
                        const ClassId* vox = slotVoxels(i, e);
                        if (std::all_of(vox + 1, vox + kBrickVoxels, [&](ClassId k) { return k == vox[0]; }))
                          e = kUniform | vox[0];
                      }
                    });
  std::vector<const ClassId*> from;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    std::uint32_t& e = entries_[i];
    if (e & kUniform) continue;
    from.push_back(slotVoxels(i, e));
    e = static_cast<std::uint32_t>(from.size() - 1);
  }
  const std::size_t mixed = from.size();
  wide_ = prob_.size() > 256;
  pool_.clear();
  narrow_.clear();
  if (wide_) {
    pool_.resize(mixed * kBrickVoxels);
  } else {
    narrow_.resize(mixed * kBrickVoxels);
  }
  boxes_.resize(mixed);
  par::parallel_for(
      tbb::blocked_range<std::size_t>(0, mixed, 256), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const ClassId* vox = from[i];
          if (wide_) {
            std::copy(vox, vox + kBrickVoxels, pool_.begin() + static_cast<std::ptrdiff_t>(i * kBrickVoxels));
          } else {
            std::transform(vox, vox + kBrickVoxels,
                           narrow_.begin() + static_cast<std::ptrdiff_t>(i * kBrickVoxels),
                           [](ClassId k) { return static_cast<std::uint8_t>(k); });
          }
          boxes_[i] = solidBox(vox);
        }
      });
  setParams(params);
}

std::size_t BrickGrid::update(const octomap::OcTree& tree, const MapChanges& changes,
                              const kernels::GainParams& params) {
  // One entry per brick, a hit anywhere in it counting for the brick.
  std::vector<std::uint64_t> bricks = changes.bricks;
  std::sort(bricks.begin(), bricks.end(), [](std::uint64_t a, std::uint64_t b) {
    return (a & ~MapChanges::kHit) < (b & ~MapChanges::kHit) ||
           ((a & ~MapChanges::kHit) == (b & ~MapChanges::kHit) && a > b);  // the hit first
  });
  const int depth = static_cast<int>(tree.getTreeDepth());
  const std::int64_t half_range = std::int64_t{1} << (depth - 1);
  const std::int64_t key_bricks = half_range >> kShift;  // a key's brick less the index's
  // The bricks to pour, in that order: inside the grid, and not a brick of observed free space that
  // only missed (misses only lower P_o, so it stays one).
  std::vector<Cube> todo;
  todo.reserve(bricks.size());
  for (std::size_t i = 0; i < bricks.size(); ++i) {
    const std::uint64_t id = bricks[i] & ~MapChanges::kHit;
    if (i > 0 && (bricks[i - 1] & ~MapChanges::kHit) == id) continue;
    const bool hit = (bricks[i] & MapChanges::kHit) != 0;
    const Cube b{static_cast<std::int64_t>(id & 0x1fff) - key_bricks,
                 static_cast<std::int64_t>((id >> 13) & 0x1fff) - key_bricks,
                 static_cast<std::int64_t>((id >> 26) & 0x1fff) - key_bricks};
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && b[a] >= base_[a] && b[a] < base_[a] + dims_[a];
    if (!inside) continue;
    const Cube lo{b[0] * kSide, b[1] * kSide, b[2] * kSide};  // (a shift of a negative index is UB in C++17)
    if (!hit && entries_[brickOf(lo)] == (kUniform | std::uint32_t{kFree})) continue;
    todo.push_back(lo);
  }

  // Each brick as build() pours it: from the node that covers it (a leaf of 8 voxels or more, a missing
  // child, or the node of exactly this brick), voxels outside the range left unknown. `known` reads the
  // classes met so far without adding any: a brick with a (P_o, w) not yet met is poured again below,
  // in order, so that classes are numbered as the bricks meet them whatever the thread count.
  struct Poured {
    bool uniform = true, unresolved = false;
    ClassId uniform_class = kFree;
  };
  auto pour = [&](const Cube& lo, ClassId* local, auto&& cls_of) {
    Poured out;
    const octomap::OcTreeNode* node = tree.getRoot();
    Cube c0{-half_range, -half_range, -half_range};
    std::int64_t size = 2 * half_range;
    while (node && tree.nodeHasChildren(node) && size > kSide) {
      const std::int64_t h = size / 2;
      unsigned child = 0;
      for (int a = 0; a < 3; ++a)
        if (lo[a] >= c0[a] + h) {
          child |= 1u << a;
          c0[a] += h;
        }
      node = tree.nodeChildExists(node, child) ? tree.getNodeChild(node, child) : nullptr;
      size = h;
    }
    if (size > kSide) {  // a leaf or an unobserved cube larger than the brick
      out.uniform_class = cls_of(node ? node->getOccupancy() : 0.5, 1.0, out.unresolved);
      return out;
    }
    std::fill(local, local + kBrickVoxels, unknown_);
    auto emit = [&](const Cube& v0, std::int64_t s, double p, double w) {
      const ClassId cls = cls_of(p, w, out.unresolved);
      for (std::int64_t z = 0; z < s; ++z)
        for (std::int64_t y = 0; y < s; ++y)
          for (std::int64_t x = 0; x < s; ++x) local[voxelInBrick({v0[0] + x, v0[1] + y, v0[2] + z})] = cls;
    };
    visitLeaves(tree, node, 0.5, lo, kSide, lo_, hi_, nullptr, emit, nullptr);
    out.uniform_class = local[0];
    out.uniform = std::all_of(local + 1, local + kBrickVoxels, [&](ClassId k) { return k == local[0]; });
    return out;
  };
  auto known = [this](double p, double w, bool& unresolved) -> ClassId {
    if (p < unknown_low_) return kFree;
    const auto it = ids_.find(classBits(p, w));
    if (it != ids_.end()) return it->second;
    unresolved = true;
    return kFree;
  };
  auto adding = [this](double p, double w, bool&) { return classOf(p, w); };

  // In chunks of bricks: poured in parallel (the tree and the class table only read), then stored in
  // order, one thread, as a serial pour stores them.
  constexpr std::size_t kChunk = 2048;
  std::vector<ClassId> voxels(std::min(todo.size(), kChunk) * kBrickVoxels);
  std::vector<Poured> result(std::min(todo.size(), kChunk));
  std::size_t poured = 0;
  for (std::size_t c0 = 0; c0 < todo.size(); c0 += kChunk) {
    const std::size_t n = std::min(kChunk, todo.size() - c0);
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 64),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i)
            result[i] = pour(todo[c0 + i], voxels.data() + i * kBrickVoxels, known);
        },
        tbb::simple_partitioner());
    for (std::size_t i = 0; i < n; ++i) {
      ClassId* local = voxels.data() + i * kBrickVoxels;
      Poured r = result[i];
      if (r.unresolved) r = pour(todo[c0 + i], local, adding);  // a class not met before: in order
      ++poured;
      std::uint32_t& e = entries_[brickOf(todo[c0 + i])];
      if (r.uniform) {
        if (!(e & kUniform)) free_slots_.push_back(e);
        e = kUniform | r.uniform_class;
        continue;
      }
      if (e & kUniform) {
        if (!free_slots_.empty()) {
          e = free_slots_.back();
          free_slots_.pop_back();
        } else {
          e = static_cast<std::uint32_t>(mixedSlots());
          if (wide_) {
            pool_.resize(pool_.size() + kBrickVoxels);
          } else {
            narrow_.resize(narrow_.size() + kBrickVoxels);
          }
          boxes_.resize(mixedSlots());
        }
      }
      boxes_[e] = solidBox(local);
      const std::size_t at = static_cast<std::size_t>(e) * kBrickVoxels;
      if (wide_) {
        std::copy(local, local + kBrickVoxels, pool_.begin() + static_cast<std::ptrdiff_t>(at));
      } else {
        std::transform(local, local + kBrickVoxels, narrow_.begin() + static_cast<std::ptrdiff_t>(at),
                       [](ClassId k) { return static_cast<std::uint8_t>(k); });
      }
    }
  }
  setParams(params);
  return poured;
}

std::int64_t BrickGrid::walk(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res, double t0,
                             const kernels::VoxelIndex& first, const kernels::VoxelIndex& last,
                             kernels::RayGainAccumulator& acc) const noexcept {
  return wide_ ? walkOver(pool_.data(), o, d, res, t0, first, last, acc)
               : walkOver(narrow_.data(), o, d, res, t0, first, last, acc);
}

namespace {

// One axis of the walk: the next three face crossings (kernels::faceCrossing's expression, so the
// same bits), the index of the voxel whose crossing comes after them and how many remain before the
// last voxel on that axis (past it the crossing is infinite: the walk never leaves it along that
// axis). Three ahead, so that a division is done two steps before its result is compared and the
// divisions overlap instead of each standing on the walk's critical path. Scalars, never indexed by a
// run-time axis, so that the walk keeps them in registers.
struct AxisWalk {
  double t0, t1, t2;
  std::int64_t next_i, remaining, step, plus;
  double o, d;

  [[nodiscard]] double ahead(double res) noexcept {  // the crossing of voxel next_i, then on
    double x = std::numeric_limits<double>::infinity();
    if (remaining > 0) {
      x = (static_cast<double>(next_i + plus) * res - o) / d;
      next_i += step;
      --remaining;
    }
    return x;
  }
  void restart(std::int64_t c, std::int64_t last, double res) noexcept {  // the crossings from voxel c on
    next_i = c;
    remaining = std::llabs(last - c);
    t0 = ahead(res);
    t1 = ahead(res);
    t2 = ahead(res);
  }
  void advance(double res) noexcept {  // the walk crossed t0
    t0 = t1;
    t1 = t2;
    t2 = ahead(res);
  }
};

}  // namespace

template <class Id>
std::int64_t BrickGrid::walkOver(const Id* pool, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res,
                                 double t0, const kernels::VoxelIndex& first, const kernels::VoxelIndex& last,
                                 kernels::RayGainAccumulator& acc) const noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::int64_t step[3], plus[3];
  for (int a = 0; a < 3; ++a) {
    step[a] = d[a] > 0.0 ? 1 : -1;
    plus[a] = d[a] > 0.0 ? 1 : 0;
  }
  AxisWalk X{0.0, 0.0, 0.0, 0, 0, step[0], plus[0], o[0], d[0]};
  AxisWalk Y{0.0, 0.0, 0.0, 0, 0, step[1], plus[1], o[1], d[1]};
  AxisWalk Z{0.0, 0.0, 0.0, 0, 0, step[2], plus[2], o[2], d[2]};
  std::int64_t cx = first[0], cy = first[1], cz = first[2];
  X.restart(cx, last[0], res);
  Y.restart(cy, last[1], res);
  Z.restart(cz, last[2], res);
  std::int64_t left =
      std::llabs(last[0] - first[0]) + std::llabs(last[1] - first[1]) + std::llabs(last[2] - first[2]);
  // The local index a step along an axis enters a new brick at.
  const std::int64_t ex = step[0] > 0 ? 0 : kSide - 1, ey = step[1] > 0 ? 0 : kSide - 1,
                     ez = step[2] > 0 ? 0 : kSide - 1;
  // Strides of voxelInBrick's layout along each axis: inside a 4³ block 1, 4, 16; into the next
  // block 64, 128, 256 less the three inner strides walked (signed by the walk's direction).
  const std::ptrdiff_t sx = step[0], sy = 4 * step[1], sz = 16 * step[2];
  const std::ptrdiff_t sx_block = (64 - 3) * step[0], sy_block = (128 - 12) * step[1],
                       sz_block = (256 - 48) * step[2];
  // The voxels visited once the walk reaches `last`; so far, total - left.
  const std::int64_t total = left + 1;
  double t = t0;
  bool stale = false;  // the axes' crossings are still those from before a skip over free bricks
  // Per axis, the brick boundary a skip leaves through and its crossing, kept for the brick
  // coordinate they were computed for: a run of free bricks leaves each through one face, and the
  // other axes' boundaries stay those of the brick before.
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();
  std::int64_t skip_lo[3] = {kNone, kNone, kNone};
  std::int64_t bound[3] = {0, 0, 0};
  double exit_t[3] = {kInf, kInf, kInf};
  double next_t[3] = {kInf, kInf, kInf};  // the crossing of the next brick's boundary along each axis
  // The crossing of the boundary after voxel `bnd` (a brick's last along the walk on axis a), infinite
  // where the walk ends before it.
  auto boundaryCrossing = [&](int a, std::int64_t bnd) {
    const bool leaves = step[a] > 0 ? last[a] > bnd : last[a] < bnd;
    return leaves ? (static_cast<double>(bnd + plus[a]) * res - o[a]) / d[a] : kInf;
  };
  // The step from a brick's entry to its neighbour's along each axis, signed by the walk's direction.
  const std::ptrdiff_t brick_stride[3] = {static_cast<std::ptrdiff_t>(step[0]),
                                          static_cast<std::ptrdiff_t>(step[1] * dims_[0]),
                                          static_cast<std::ptrdiff_t>(step[2] * dims_[0] * dims_[1])};
  const double inv_res = 1.0 / res;  // for the skip's estimate only, which a rounding cannot change
  // Whether the ray from t_from on provably passes clear of the voxels of a mixed brick (lowest voxel
  // lo) that are not free, the box of them (solidBox) widened by a millionth of a voxel, far more than
  // the rounding of this slab test or of the walk's own crossings: then the walk through the brick
  // would add nothing, and it is passed over as a free one. (kernels::clipSegment's slab test, on the
  // ray's inverses computed once here rather than three divisions a brick.)
  const double inv[3] = {d[0] != 0.0 ? 1.0 / d[0] : 0.0, d[1] != 0.0 ? 1.0 / d[1] : 0.0,
                         d[2] != 0.0 ? 1.0 / d[2] : 0.0};
  const double margin = 1e-6 * res;
  auto clear_of = [&](std::uint32_t box, const std::int64_t* lo, double t_from) {
    double lo_t = t_from, hi_t = kInf;
    for (int a = 0; a < 3; ++a) {
      const double s0 = static_cast<double>(lo[a] + ((box >> (3 * a)) & 7u)) * res - margin;
      const double s1 = static_cast<double>(lo[a] + ((box >> (9 + 3 * a)) & 7u) + 1) * res + margin;
      if (d[a] == 0.0) {
        if (o[a] < s0 || o[a] > s1) return true;
        continue;
      }
      double ta = (s0 - o[a]) * inv[a], tb = (s1 - o[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      lo_t = std::max(lo_t, ta);
      hi_t = std::min(hi_t, tb);
    }
    return lo_t > hi_t;
  };
  auto passable = [&](std::uint32_t e, const std::int64_t* lo, double t_from) {
    return e == (kUniform | std::uint32_t{kFree}) || (!(e & kUniform) && clear_of(boxes_[e], lo, t_from));
  };
  for (;;) {
    const std::uint32_t e = entries_[brickOf({cx, cy, cz})];
    if (e == (kUniform | std::uint32_t{kFree})) {
      // A run of bricks of observed free space (and, after its first brick, of mixed bricks the ray
      // passes clear of) adds nothing: go to where the walk leaves the run without visiting its
      // voxels. The walk leaves each brick through the axis whose boundary crossing comes first (ties
      // to the lowest axis, as every step's), into the neighbour along that axis, and the brick
      // coordinate changes on no other; so the run is followed brick by brick on the boundary
      // crossings alone. Only where it ends are the voxels on the other axes needed: there each has
      // taken the crossings earlier than the last exit (or as early, for an axis lower than the
      // exit's, which a tie steps first), counted from the last voxel known on that axis.
      kernels::VoxelIndex c{cx, cy, cz};  // per axis, the last voxel known exactly
      for (int a = 0; a < 3; ++a) {
        const std::int64_t lo = c[a] & ~(kSide - 1);
        if (lo == skip_lo[a]) continue;
        skip_lo[a] = lo;
        bound[a] = step[a] > 0 ? lo + kSide - 1 : lo;  // the brick's last voxel along the walk on a
        exit_t[a] = boundaryCrossing(a, bound[a]);
        next_t[a] = boundaryCrossing(a, bound[a] + step[a] * kSide);
      }
      std::size_t b = brickOf(c);
      int x;
      for (;;) {
        x = exit_t[1] < exit_t[0] ? 1 : 0;
        if (exit_t[2] < exit_t[x]) x = 2;
        if (exit_t[x] == kInf) return total;  // the ray ends in this brick: nothing more adds
        t = exit_t[x];
        // Into the neighbour along x, whose first voxel on x is known; its boundary crossing was
        // computed a brick ahead, and the one after it is computed now, off the run's critical path.
        c[x] = bound[x] + step[x];
        skip_lo[x] += step[x] * kSide;
        bound[x] += step[x] * kSide;
        exit_t[x] = next_t[x];
        next_t[x] = boundaryCrossing(x, bound[x] + step[x] * kSide);
        b = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(b) + brick_stride[x]);
        if (!passable(entries_[b], skip_lo, t)) break;
      }
      const double t_exit = t;
      for (int a = 0; a < 3; ++a) {
        if (a == x) continue;
        // Crossings before t_exit on axis a, at most up to the brick's boundary (which comes later).
        const std::int64_t most = std::min(std::llabs(bound[a] - c[a]), std::llabs(last[a] - c[a]));
        if (most <= 0) continue;
        // The voxel the point at t_exit lies in. Away from a face (by far more than the rounding of
        // these few operations) the crossings before t_exit are those up to it, whatever their own
        // rounding; within a millionth of a voxel of a face they are settled on the crossings
        // themselves, as the walk compares them.
        const double at = (o[a] + t_exit * d[a]) * inv_res;
        double cell_d = static_cast<double>(static_cast<std::int64_t>(at));
        if (cell_d > at) cell_d -= 1.0;  // the floor
        const double frac = at - cell_d;
        const auto cell = static_cast<std::int64_t>(cell_d);
        std::int64_t n = std::clamp<std::int64_t>(step[a] > 0 ? cell - c[a] : c[a] - cell, 0, most);
        if (!(frac > 1e-6 && frac < 1.0 - 1e-6)) {
          auto before = [&](std::int64_t k) {  // whether the k-th crossing (k = 0: c's own face) precedes
            const double tk = (static_cast<double>(c[a] + k * step[a] + plus[a]) * res - o[a]) / d[a];
            return a < x ? tk <= t_exit : tk < t_exit;
          };
          while (n > 0 && !before(n - 1)) --n;
          while (n < most && before(n)) ++n;
        }
        c[a] += n * step[a];
      }
      left = std::llabs(last[0] - c[0]) + std::llabs(last[1] - c[1]) + std::llabs(last[2] - c[2]);
      cx = c[0];
      cy = c[1];
      cz = c[2];
      stale = true;  // the crossings are restarted where the walk enters the next brick
      continue;
    }
    if (stale) {  // the crossings from the voxel the skips ended in on
      X.restart(cx, last[0], res);
      Y.restart(cy, last[1], res);
      Z.restart(cz, last[2], res);
      stale = false;
    }
    const Id* vox = (e & kUniform) ? nullptr : pool + static_cast<std::size_t>(e) * kBrickVoxels;
    const auto uniform = static_cast<ClassId>(e & 0xFFFFu);
    // The voxel's offset in the brick (voxelInBrick), kept up to date step by step: a step moves it by
    // the axis's stride inside a 4³ block and across into the next block by that block's stride less
    // the three strides it walked in the one before.
    std::ptrdiff_t off = static_cast<std::ptrdiff_t>(voxelInBrick(cx, cy, cz));
    for (;;) {  // the voxels of this brick
      const ClassId k = vox ? ClassId{vox[off]} : uniform;
      if (k != kFree) {
        const bool more = acc.needsIncidence() ? acc.add(step_p_[k], ent_[k], 1, 0.0, t,
                                                         kernels::entryCosine(o, d, res, {cx, cy, cz}))
                                               : acc.add(step_p_[k], ent_[k], 1, 0.0, t);
        if (!more) return total - left;
      }
      if (left == 0) return total;
      --left;
      // kernels::nextAxis: the smallest crossing, ties to the lowest axis.
      if (X.t0 <= Y.t0 && X.t0 <= Z.t0) {
        t = X.t0;
        cx += X.step;
        X.advance(res);
        if ((cx & (kSide - 1)) == ex) break;  // into the next brick
        off += (cx & 3) == (ex & 3) ? sx_block : sx;
      } else if (Y.t0 <= Z.t0) {
        t = Y.t0;
        cy += Y.step;
        Y.advance(res);
        if ((cy & (kSide - 1)) == ey) break;
        off += (cy & 3) == (ey & 3) ? sy_block : sy;
      } else {
        t = Z.t0;
        cz += Z.step;
        Z.advance(res);
        if ((cz & (kSide - 1)) == ez) break;
        off += (cz & 3) == (ez & 3) ? sz_block : sz;
      }
    }
  }
}

}  // namespace vantage::scoring
