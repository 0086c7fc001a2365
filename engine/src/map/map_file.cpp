// MapFile: an OctoMap file's bytes and the index of its nodes (octree_file.hpp).
#include "vantage/engine/map_file.hpp"

#include <octomap/OcTree.h>

#include <utility>

#include "octree_file.hpp"
#include "vantage/engine/parallel.hpp"

namespace vantage {

MapFile::MapFile(std::unique_ptr<mapfile::Index> index) : index_(std::move(index)) {}
MapFile::~MapFile() = default;
MapFile::MapFile(MapFile&&) noexcept = default;
MapFile& MapFile::operator=(MapFile&&) noexcept = default;

MapFile MapFile::open(const std::string& path, int threads) {
  std::string data = mapfile::readWholeFile(path);
  std::unique_ptr<mapfile::Index> index;
  ThreadArena arena(threads);
  arena.execute([&] { index = std::make_unique<mapfile::Index>(path, std::move(data)); });
  return MapFile(std::move(index));
}

const std::string& MapFile::path() const noexcept {
  return index_->path();
}

double MapFile::resolution() const noexcept {
  return index_->layout().resolution;
}

std::optional<Aabb> MapFile::knownBounds() const noexcept {
  return index_->bounds();
}

std::size_t MapFile::leafCount() const noexcept {
  return index_->leaves();
}

OccupancyMap MapFile::tree(int threads) const {
  std::unique_ptr<octomap::OcTree> tree;
  ThreadArena arena(threads);
  arena.execute([&] { tree = mapfile::assembleOctree(index_->data(), index_->layout()); });
  return OccupancyMap(std::move(tree));
}

}  // namespace vantage
