// An OctoMap file (`.bt` or `.ot`) held as its bytes, for scoring without a tree: Scorer::setMap()
// pours the grid kernel's bricks straight from it, with the bricks and scores it would make of the
// tree OccupancyMap::load() reads. Whatever needs a tree (the box kernel, queries, insertion) gets one
// from tree().
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/geometry.hpp"

namespace vantage {

namespace mapfile {
class Index;
}

class MapFile {
 public:
  /// Reads and checks the file as OccupancyMap::load() does (the same errors), then indexes its nodes
  /// on `threads` threads (<= 0: all): where each subtree ends, the leaf count and the known bounds.
  [[nodiscard]] static MapFile open(const std::string& path, int threads = 0);
  ~MapFile();
  MapFile(MapFile&&) noexcept;
  MapFile& operator=(MapFile&&) noexcept;

  [[nodiscard]] const std::string& path() const noexcept;
  [[nodiscard]] double resolution() const noexcept;
  /// OccupancyMap::knownBounds() of the file's tree, to the bit; nullopt for an empty tree.
  [[nodiscard]] std::optional<Aabb> knownBounds() const noexcept;
  /// OccupancyMap::leafCount() of the file's tree.
  [[nodiscard]] std::size_t leafCount() const noexcept;
  /// The file's tree, read as OccupancyMap::load() reads it.
  [[nodiscard]] OccupancyMap tree(int threads = 0) const;

  /// The index, for the engine's own readers.
  [[nodiscard]] const mapfile::Index& index() const noexcept { return *index_; }

 private:
  explicit MapFile(std::unique_ptr<mapfile::Index> index);
  std::unique_ptr<mapfile::Index> index_;
};

}  // namespace vantage
