// OccupancyMap over octomap::OcTree: construction, file formats, ROI, queries.
#include "vantage/engine/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "octree_file.hpp"
#include "vantage/engine/parallel.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage {
namespace {

void applyModel(octomap::OcTree& t, const SensorModel& m) {
  t.setProbHit(m.prob_hit);
  t.setProbMiss(m.prob_miss);
  t.setClampingThresMin(m.clamping_min);
  t.setClampingThresMax(m.clamping_max);
  t.setOccupancyThres(m.occupancy_threshold);
}

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

OccupancyMap::OccupancyMap(double resolution, const SensorModel& model) {
  if (!std::isfinite(resolution) || resolution <= 0.0)
    throw InputError("map resolution must be a positive number of metres, got " + std::to_string(resolution));
  tree_ = std::make_unique<octomap::OcTree>(resolution);
  applyModel(*tree_, model);
}

OccupancyMap::OccupancyMap(std::unique_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {}
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;
OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : tree_(std::make_unique<octomap::OcTree>(*other.tree_)), roi_(other.roi_) {}
OccupancyMap& OccupancyMap::operator=(const OccupancyMap& other) {
  if (this != &other) {
    tree_ = std::make_unique<octomap::OcTree>(*other.tree_);
    roi_ = other.roi_;
  }
  return *this;
}

OccupancyMap OccupancyMap::load(const std::string& path, int threads) {
  const std::string data = mapfile::readWholeFile(path);
  // OctoMap's readers trust the file: they recurse once per level with no limit and read on past the
  // end of the data, so a file that nests deeper than the tree's 16 levels or ends early overflows the
  // stack or builds a tree its keys cannot address. The file is checked first, and the checked file
  // read in parallel into the tree OctoMap's reader would make (octree_file.hpp).
  const mapfile::OctreeLayout layout = mapfile::checkOctreeFile(path, data, mapfile::isBinaryOctree(path, data));
  std::unique_ptr<octomap::OcTree> tree;
  ThreadArena arena(threads);
  arena.execute([&] { tree = mapfile::assembleOctree(data, layout); });
  return OccupancyMap(std::move(tree));
}

void OccupancyMap::save(const std::string& path) const {
  const std::string ext = extensionOf(path);
  bool ok = false;
  if (ext == ".bt") {
    // OcTree::writeBinaryConst writes this header and then the data, but also prints " done." on
    // stderr; writing the same bytes here keeps a library's output clean.
    io::AtomicFile file(path);
    std::ofstream& out = file.stream();
    {
      out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line "
             "as it "
             "is!)\n#\n";
      out << "id " << tree_->getTreeType() << std::endl;
      out << "size " << tree_->size() << std::endl;
      out << "res " << tree_->getResolution() << std::endl;
      out << "data" << std::endl;
      tree_->writeBinaryData(out);
      file.commit();
      ok = true;
    }
  } else if (ext == ".ot") {
    io::AtomicFile file(path);
    ok = tree_->write(file.stream());
    if (ok) file.commit();
  } else {
    throw InputError("map file '" + path + "' must end in .bt or .ot");
  }
  if (!ok) throw FileError("cannot write map file '" + path + "'");
}

double OccupancyMap::resolution() const noexcept {
  return tree_->getResolution();
}

SensorModel OccupancyMap::sensorModel() const noexcept {
  return {tree_->getProbHit(), tree_->getProbMiss(), tree_->getClampingThresMin(),
          tree_->getClampingThresMax(), tree_->getOccupancyThres()};
}

void OccupancyMap::setRoi(const Aabb& roi) {
  if (!roi.valid()) throw InputError("region of interest must be a finite box with min <= max on every axis");
  roi_ = roi;
  octomap::point3d lo(static_cast<float>(roi.min.x()), static_cast<float>(roi.min.y()),
                      static_cast<float>(roi.min.z()));
  octomap::point3d hi(static_cast<float>(roi.max.x()), static_cast<float>(roi.max.y()),
                      static_cast<float>(roi.max.z()));
  tree_->setBBXMin(lo);  // OctoMap 1.9 takes a non-const reference
  tree_->setBBXMax(hi);
  tree_->useBBXLimit(true);
}

void OccupancyMap::clearRoi() {
  roi_.reset();
  tree_->useBBXLimit(false);
}

std::optional<Aabb> OccupancyMap::roi() const noexcept {
  return roi_;
}

double OccupancyMap::probability(const Eigen::Vector3d& p) const {
  const octomap::OcTreeNode* n = tree_->search(p.x(), p.y(), p.z());
  return n ? n->getOccupancy() : 0.5;
}

bool OccupancyMap::isKnown(const Eigen::Vector3d& p) const {
  return tree_->search(p.x(), p.y(), p.z()) != nullptr;
}

std::optional<Aabb> OccupancyMap::knownBounds() const {
  if (tree_->size() == 0) return std::nullopt;
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  return Aabb{{x0, y0, z0}, {x1, y1, z1}};
}

std::size_t OccupancyMap::leafCount() const {
  return tree_->getNumLeafNodes();
}

std::size_t OccupancyMap::occupiedLeafCount() const {
  std::size_t n = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (tree_->isNodeOccupied(*it)) ++n;
  return n;
}

bool OccupancyMap::empty() const {
  return tree_->size() == 0;
}

}  // namespace vantage
