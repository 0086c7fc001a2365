// The transparent model's scene for the whole-ray gains (SPEC §2b; OA and UV): the ROI's voxels as
// 8³ bricks of class ids, and the walk that integrates a ray over them.
//
// Under the transparent rule observed free space adds nothing and lets visibility through, so a ray
// needs only to know, voxel by voxel, which class each non-free voxel has. setMap() pours the octree's
// leaves into a grid of bricks, and updateMap() pours again only the bricks a scan touched: a brick
// the octree holds as one cube (or whose voxels all fall into one class, as a brick of air seen with
// different miss counts does under the transparent rule) is one 32-bit entry; any other brick has 512
// class ids of its own. The walk is SPEC §2's Amanatides–Woo DDA step for step (kernels::nextAxis's
// rule, each axis's next three face crossings held in registers so that the divisions overlap, and
// recomputed after a run of free bricks only where the walk enters one that is not) and feeds the shared
// accumulator one voxel at a time, as the reference walk does, so each ray's gain equals the
// reference's bit for bit. What it saves is the octree: a lookup is two array reads, and a ray
// crosses a brick of air in one step, as it crosses, within a run of such bricks, a mixed brick whose
// voxels that are not free it provably passes clear of (each mixed brick keeps their bounding box).
//
// Not installed: only the files of engine/src/scoring include it (and tests/scoring/test_grid_ties.cpp,
// which drives the walk with rays the candidate pattern never casts).
#pragma once

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "../map/octree_file.hpp"
#include "leaf_walk.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/gain.hpp"
#include "vantage/kernels/information_weights.hpp"
#include "vantage/kernels/voxel_walk.hpp"

namespace vantage::scoring {

class BrickGrid {
 public:
  static constexpr int kShift = 3;  // 8 voxels a side
  static constexpr std::int64_t kSide = std::int64_t{1} << kShift;
  static constexpr std::size_t kBrickVoxels = std::size_t{1} << (3 * kShift);
  // A map has few classes (4 on a building mapped by three sweeps, 14 after ten: occupied voxels hit
  // a different number of times), so the bricks hold a byte per voxel (512 bytes a brick) when at most
  // 256 classes occur, and two bytes otherwise (a map of random probabilities).
  using ClassId = std::uint16_t;
  static constexpr ClassId kFree = 0;  // observed free space: transparent, adds nothing

  /// Whether a grid over the voxel range [lo, hi] (inclusive) stays within the entry budget.
  [[nodiscard]] static bool fits(const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi) noexcept;

  /// Pours the tree's leaves inside the voxel range [lo, hi] into the grid: the range cut along x into
  /// a fixed number of slabs of whole bricks, poured by TBB tasks of the calling arena and merged in
  /// slab order, so the grid does not depend on the threads. A voxel's class is its (P_o, w) pair;
  /// every P_o below the band is kFree. Throws std::length_error when the map has more
  /// distinct (P_o, w) pairs than a class id holds, 65 535 (the caller falls back to the box scene).
  void build(const octomap::OcTree& tree, const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi,
             const kernels::GainParams& params, const kernels::InformationWeights* weights);
  /// build() from a map file's bytes (no information weights): the grid build() makes of the file's
  /// tree (OccupancyMap::load), the same entries, voxels and classes, without the tree.
  void build(const mapfile::Index& file, const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi,
             const kernels::GainParams& params);
  /// Pours again the bricks `changes` names (those that can have changed: a brick of observed free
  /// space that only missed stays free), from the tree they were updated in. The grid is then the one
  /// build() would make of the tree, up to where its bricks are stored. Returns the bricks poured.
  /// Unweighted grids only (the caller rebuilds when weights are in use). The bricks are read from the
  /// tree by TBB tasks of the calling arena and stored in order on one thread; a brick that meets a
  /// (P_o, w) not met before is read again in that order, so the grid does not depend on the threads.
  std::size_t update(const octomap::OcTree& tree, const MapChanges& changes, const kernels::GainParams& params);
  /// Recomputes the per-class information for another gain kind (OA <-> UV) on the same map.
  void setParams(const kernels::GainParams& params);

  /// SPEC §2's walk from `first` to `last` (kernels::walkVoxelsFrom's steps and t values) with each
  /// voxel added to `acc` until it returns false; observed free voxels are passed over (they cannot
  /// change a whole-ray accumulator under the transparent rule). Returns the number of voxels visited,
  /// the one that ended the ray included, as the reference walk counts them.
  std::int64_t walk(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res, double t0,
                    const kernels::VoxelIndex& first, const kernels::VoxelIndex& last,
                    kernels::RayGainAccumulator& acc) const noexcept;

  [[nodiscard]] std::size_t bricks() const noexcept { return entries_.size(); }
  [[nodiscard]] std::size_t mixedBricks() const noexcept { return mixedSlots() - free_slots_.size(); }
  [[nodiscard]] std::size_t leaves() const noexcept { return leaves_; }
  [[nodiscard]] std::size_t classes() const noexcept { return step_p_.size(); }
  [[nodiscard]] std::size_t bytes() const noexcept {
    return entries_.size() * sizeof(std::uint32_t) + pool_.size() * sizeof(ClassId) + narrow_.size() +
           boxes_.size() * sizeof(std::uint32_t);
  }
  void clear();

 private:
  static constexpr std::uint32_t kUniform = 0x80000000u;  // entry: uniform brick of class (entry & 0xFFFF)

  /// The build from `visit(lo, hi, emit, leaves, count_from_x)`, which calls emit(c0, size, p, w) for
  /// the cubes of a voxel range as visitTreeLeaves() does.
  template <class Visit>
  void pour(const Visit& visit, const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi,
            const kernels::GainParams& params);
  [[nodiscard]] std::size_t mixedSlots() const noexcept { return (pool_.size() + narrow_.size()) / kBrickVoxels; }
  // The box of a mixed brick's voxels that are not observed free, as the brick-local indices of its
  // lowest and highest voxel, 3 bits each (x, y, z low, then x, y, z high).
  [[nodiscard]] static std::uint32_t solidBox(const ClassId* vox) noexcept;
  ClassId classOf(double p, double w);
  template <class Id>
  std::int64_t walkOver(const Id* pool, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res,
                        double t0, const kernels::VoxelIndex& first, const kernels::VoxelIndex& last,
                        kernels::RayGainAccumulator& acc) const noexcept;

  [[nodiscard]] std::size_t brickOf(const kernels::VoxelIndex& v) const noexcept {
    return static_cast<std::size_t>(((v[2] >> kShift) - base_[2]) * dims_[1] + ((v[1] >> kShift) - base_[1])) *
               static_cast<std::size_t>(dims_[0]) +
           static_cast<std::size_t>((v[0] >> kShift) - base_[0]);
  }
  // Voxel order inside a brick: eight 4³ blocks of 64 bytes, one cache line each, so that the dozen
  // voxels a ray crosses in a brick lie on two to four lines instead of a dozen.
  [[nodiscard]] static std::size_t voxelInBrick(std::int64_t vx, std::int64_t vy, std::int64_t vz) noexcept {
    const auto x = static_cast<std::size_t>(vx & 7), y = static_cast<std::size_t>(vy & 7),
               z = static_cast<std::size_t>(vz & 7);
    return ((z >> 2) << 8 | (y >> 2) << 7 | (x >> 2) << 6) | ((z & 3) << 4 | (y & 3) << 2 | (x & 3));
  }
  [[nodiscard]] static std::size_t voxelInBrick(const kernels::VoxelIndex& v) noexcept {
    return voxelInBrick(v[0], v[1], v[2]);
  }

  kernels::VoxelIndex lo_{0, 0, 0}, hi_{-1, -1, -1};  // the voxel range (the ROI's), inclusive
  std::int64_t base_[3] = {0, 0, 0};  // brick index of the grid's first brick per axis
  std::int64_t dims_[3] = {0, 0, 0};  // bricks per axis
  std::vector<std::uint32_t> entries_;
  // The mixed bricks' voxels, kBrickVoxels class ids each: in pool_ (two bytes) when wide_, else in
  // narrow_ (a byte; at most 256 classes); the other vector is empty.
  std::vector<ClassId> pool_;
  std::vector<std::uint8_t> narrow_;
  bool wide_ = false;
  // Per class: what the accumulator is given (SPEC §2's step probability and w·I(P_o)), and the
  // (P_o, w) it stands for.
  std::vector<double> step_p_, ent_, prob_, weight_;
  std::map<std::pair<std::uint64_t, std::uint64_t>, ClassId> ids_;  // (P_o, w) bits -> class
  std::pair<std::uint64_t, std::uint64_t> last_bits_{~0ull, ~0ull};
  ClassId last_id_ = kFree;
  ClassId unknown_ = kFree;  // the class of never-observed space
  double unknown_low_ = 0.0;  // P_o below this is observed free (kFree)
  std::vector<std::uint32_t> free_slots_;  // pool slots of bricks an update made uniform
  std::vector<std::uint32_t> boxes_;       // per pool slot, solidBox() of its voxels
  std::size_t leaves_ = 0;
};

}  // namespace vantage::scoring
