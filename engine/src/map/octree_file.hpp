// Reading OctoMap's `.bt` and `.ot` files: the file checked before any node is made, then the tree
// assembled in parallel, node for node and value for value the tree OctoMap's own readers make.
//
// Not installed: OccupancyMap::load() is the public door; the tests and the benchmark include it to
// compare against OctoMap's readers.
#pragma once

#include <octomap/octomap_utils.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/voxel_walk.hpp"

namespace octomap {
class OcTree;
}

namespace vantage::mapfile {

/// What checkOctreeFile() found: the header's numbers and where each inner node near the root lies.
struct OctreeLayout {
  /// An inner node at depth <= kPlanDepth (the root is depth 0): where its record starts, how many
  /// bytes its whole subtree takes, and the index one past the last entry of its descendants (the
  /// entries are in the file's order, depth first, so a node's inner children follow it).
  struct Entry {
    std::size_t offset = 0;
    std::size_t span = 0;
    std::uint32_t end = 0;
    std::uint8_t depth = 0;
  };
  static constexpr int kPlanDepth = 10;

  bool binary = true;
  double resolution = 0.0;
  std::size_t nodes = 0;        ///< the header's size, checked against the data
  std::size_t data_offset = 0;  ///< first byte after the "data" line
  std::vector<Entry> inner;     ///< empty when the tree has no inner node (or no node)
};

/// Checks a whole file held in `data` (its first line says which format) before any node is made:
/// the header's id (OcTree), size and resolution in [0.1 mm, 1 km], nodes no deeper than the tree's 16
/// levels, every byte the nodes need there, as many nodes as the header says, finite log-odds, no
/// inner node without children. Throws vantage::InputError naming `path` and what is wrong.
[[nodiscard]] OctreeLayout checkOctreeFile(const std::string& path, std::string_view data, bool binary);

/// The tree of a checked file. Subtrees of about `data.size() / 64` bytes (at least 64 KiB) below the
/// root are parsed by TBB tasks of the calling arena, each node made with `new` and attached by
/// OctoMap's own createNodeChild as its readers do, so the tree owns and frees every node as one it
/// read itself; the nodes near the root are made first on the calling thread and the inner nodes'
/// log-odds (the largest of their children's, as readBinary sets them) are set after the tasks, from
/// the bottom up. The result does not depend on the number of threads.
[[nodiscard]] std::unique_ptr<octomap::OcTree> assembleOctree(std::string_view data, const OctreeLayout& layout);

/// The bytes of the file at `path`. Throws vantage::FileError when it cannot be read.
[[nodiscard]] std::string readWholeFile(const std::string& path);

/// Whether `data` is a `.bt` (true) or a `.ot` (false) by its first line. Throws vantage::InputError
/// naming `path` for neither.
[[nodiscard]] bool isBinaryOctree(const std::string& path, std::string_view data);

/// A checked file's bytes and an index of its nodes, enough to visit its leaves inside a voxel range
/// in the order, and with the values, scoring::visitTreeLeaves() visits those of its tree, without
/// making the tree (MapFile's state).
class Index {
 public:
  using Cube = std::array<std::int64_t, 3>;  // a cube's lowest voxel (voxel = OctoMap key - 2^15)

  /// Checks `data` (checkOctreeFile) and indexes it on the calling arena's threads.
  Index(std::string path, std::string data);

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::string_view data() const noexcept { return data_; }
  [[nodiscard]] const OctreeLayout& layout() const noexcept { return layout_; }
  [[nodiscard]] std::size_t leaves() const noexcept { return leaves_; }
  [[nodiscard]] const std::optional<Aabb>& bounds() const noexcept { return bounds_; }

  /// Calls emit(lo, size, p, 1.0) for every cube of the tree (a leaf of probability p, or a missing
  /// child, never observed, of p = 0.5) that meets the voxel range [lo, hi], in depth-first child
  /// order; counts in *leaves the leaves met whose cube begins at x >= count_from_x. The calls are
  /// those scoring::visitTreeLeaves() makes on the file's tree with no information weights.
  template <class Emit>
  void visitLeaves(const kernels::VoxelIndex& lo, const kernels::VoxelIndex& hi, Emit& emit, std::size_t* leaves,
                   std::int64_t count_from_x) const {
    const Cube root{-kHalfRange, -kHalfRange, -kHalfRange};
    if (!meets(root, 2 * kHalfRange, lo, hi)) return;
    if (layout_.nodes == 0) {
      emit(root, 2 * kHalfRange, 0.5, 1.0);
      return;
    }
    const std::size_t at = layout_.data_offset;
    if (layout_.binary ? (data_[at] == 0 && data_[at + 1] == 0) : data_[at + sizeof(float)] == 0) {
      if (leaves && root[0] >= count_from_x) ++*leaves;  // a root without children is a leaf
      emit(root, 2 * kHalfRange, layout_.binary ? p_occupied_ : leafProbability(at), 1.0);
      return;
    }
    if (layout_.binary) {
      visitBinary(at, root, 2 * kHalfRange, lo, hi, emit, leaves, count_from_x);
    } else {
      visitFull(at, root, 2 * kHalfRange, lo, hi, emit, leaves, count_from_x);
    }
  }

 private:
  static constexpr std::int64_t kHalfRange = std::int64_t{1} << 15;  // OcTree's key of the origin

  [[nodiscard]] static bool meets(const Cube& c0, std::int64_t size, const kernels::VoxelIndex& lo,
                                  const kernels::VoxelIndex& hi) noexcept {
    for (int a = 0; a < 3; ++a)
      if (c0[a] > hi[a] || c0[a] + size <= lo[a]) return false;
    return true;
  }
  [[nodiscard]] static Cube child(const Cube& c0, std::int64_t h, unsigned i) noexcept {
    return {c0[0] + ((i & 1) ? h : 0), c0[1] + ((i & 2) ? h : 0), c0[2] + ((i & 4) ? h : 0)};
  }
  [[nodiscard]] std::size_t recordSize() const noexcept { return layout_.binary ? 2 : sizeof(float) + 1; }
  /// The records (a .bt inner node's two bytes, a .ot node's five) of the subtree whose record is at `pos`.
  [[nodiscard]] std::size_t subtreeBytes(std::size_t pos) const noexcept {
    return static_cast<std::size_t>(records_[(pos - layout_.data_offset) / recordSize()]) * recordSize();
  }
  [[nodiscard]] double leafProbability(std::size_t pos) const noexcept {
    float l;
    std::memcpy(&l, data_.data() + pos, sizeof l);
    return octomap::probability(l);  // OcTreeNode::getOccupancy()
  }

  template <class Emit>
  void visitBinary(std::size_t pos, const Cube& c0, std::int64_t size, const kernels::VoxelIndex& lo,
                   const kernels::VoxelIndex& hi, Emit& emit, std::size_t* leaves, std::int64_t from) const {
    const auto low = static_cast<unsigned char>(data_[pos]), high = static_cast<unsigned char>(data_[pos + 1]);
    std::size_t at = pos + 2;
    const std::int64_t h = size / 2;
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned bits = ((i < 4 ? low : high) >> (2 * (i % 4))) & 3u;
      const Cube c = child(c0, h, i);
      const bool inside = meets(c, h, lo, hi);
      if (bits == 3) {
        if (inside) visitBinary(at, c, h, lo, hi, emit, leaves, from);
        at += subtreeBytes(at);
        continue;
      }
      if (!inside) continue;
      if (bits == 0) {
        emit(c, h, 0.5, 1.0);
        continue;
      }
      if (leaves && c[0] >= from) ++*leaves;
      emit(c, h, bits == 1 ? p_free_ : p_occupied_, 1.0);
    }
  }

  template <class Emit>
  void visitFull(std::size_t pos, const Cube& c0, std::int64_t size, const kernels::VoxelIndex& lo,
                 const kernels::VoxelIndex& hi, Emit& emit, std::size_t* leaves, std::int64_t from) const {
    const auto children = static_cast<unsigned char>(data_[pos + sizeof(float)]);
    std::size_t at = pos + sizeof(float) + 1;
    const std::int64_t h = size / 2;
    for (unsigned i = 0; i < 8; ++i) {
      const Cube c = child(c0, h, i);
      const bool inside = meets(c, h, lo, hi);
      if (!(children & (1u << i))) {
        if (inside) emit(c, h, 0.5, 1.0);
        continue;
      }
      const bool leaf = data_[at + sizeof(float)] == 0;
      if (inside) {
        if (!leaf) {
          visitFull(at, c, h, lo, hi, emit, leaves, from);
        } else {
          if (leaves && c[0] >= from) ++*leaves;
          emit(c, h, leafProbability(at), 1.0);
        }
      }
      at += leaf ? recordSize() : subtreeBytes(at);
    }
  }

  std::string path_;
  std::string data_;
  OctreeLayout layout_;
  /// Per record (in the file's order) the records of its subtree, itself included; a .bt's leaves
  /// have no record.
  std::vector<std::uint32_t> records_;
  std::size_t leaves_ = 0;
  std::optional<Aabb> bounds_;
  double p_free_ = 0.0, p_occupied_ = 0.0;  // a .bt leaf's probability (the clamping bounds')
};

/// The first lines of the two formats.
inline constexpr const char* kBinaryFirstLine = "# Octomap OcTree binary file";
inline constexpr const char* kFullFirstLine = "# Octomap OcTree file";

}  // namespace vantage::mapfile
