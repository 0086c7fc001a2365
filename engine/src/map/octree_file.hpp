// Reading OctoMap's `.bt` and `.ot` files: the file checked before any node is made, then the tree
// assembled in parallel, node for node and value for value the tree OctoMap's own readers make.
//
// Not installed: OccupancyMap::load() is the public door; the tests and the benchmark include it to
// compare against OctoMap's readers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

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

/// The first lines of the two formats.
inline constexpr const char* kBinaryFirstLine = "# Octomap OcTree binary file";
inline constexpr const char* kFullFirstLine = "# Octomap OcTree file";

}  // namespace vantage::mapfile
