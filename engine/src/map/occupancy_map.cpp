// OccupancyMap over octomap::OcTree: construction, file formats, ROI, queries.
#include "vantage/engine/occupancy_map.hpp"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string_view>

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

// ---- checking an OctoMap file before OctoMap reads it ------------------------------------------
// Both formats (octomap/AbstractOccupancyOcTree.cpp, AbstractOcTree.cpp, OcTreeBaseImpl.hxx) are a
// text header of "id", "size" (the number of nodes, inner and leaves), "res" and "data" lines, then
// the nodes depth first. `.bt`: per inner node two bytes holding two bits per child (10 free leaf,
// 01 occupied leaf, 11 inner node, 00 no child). `.ot`: per node its float log-odds and a byte with
// one bit per existing child.

constexpr const char* kBinaryFirstLine = "# Octomap OcTree binary file";
constexpr const char* kFullFirstLine = "# Octomap OcTree file";
constexpr int kTreeDepth = 16;           // OcTree's fixed depth (OcTreeBaseImpl tree_depth)
constexpr double kMinResolution = 1e-4;  // 0.1 mm: finer keys than any sensor resolves
constexpr double kMaxResolution = 1e3;   // 1 km voxels: 65.5 km across at depth 16

[[noreturn]] void badOctree(const std::string& kind, const std::string& path, const std::string& why) {
  throw InputError("OctoMap " + kind + " file '" + path + "': " + why);
}

struct OctreeFile {
  double resolution = 0.0;
  std::size_t nodes = 0;        ///< the header's size, checked against the data
  std::size_t data_offset = 0;  ///< first byte after the "data" line
  std::string canonical_header;
};

class OctreeChecker {
 public:
  OctreeChecker(const std::string& path, std::string_view data, std::size_t pos, bool binary)
      : path_(path), data_(data), pos_(pos), kind_(binary ? ".bt" : ".ot") {}

  [[noreturn]] void fail(const std::string& why) const { badOctree(kind_, path_, why); }

  /// Walks one .bt inner node at `depth` (its children lie at depth + 1).
  void binaryNode(int depth) {
    if (data_.size() - pos_ < 2) fail("truncated node data");
    const auto low = static_cast<unsigned char>(data_[pos_]),
               high = static_cast<unsigned char>(data_[pos_ + 1]);
    pos_ += 2;
    int n_inner = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned bits = ((i < 4 ? low : high) >> (2 * (i % 4))) & 3u;
      if (bits == 0) continue;
      ++nodes_;
      if (bits == 3) ++n_inner;  // an inner node: its own two bytes follow, in child order
    }
    if (n_inner > 0 && depth + 1 >= kTreeDepth)
      fail("nodes nest deeper than the tree's " + std::to_string(kTreeDepth) + " levels");
    for (int k = 0; k < n_inner; ++k) {
      const std::size_t before = nodes_;
      binaryNode(depth + 1);
      if (nodes_ == before)
        fail("an inner node has no children");  // OctoMap would make it a leaf of log-odds -FLT_MAX
    }
  }

  /// Walks one .ot node at `depth`.
  void fullNode(int depth) {
    float log_odds = 0.0f;
    if (data_.size() - pos_ < sizeof log_odds + 1) fail("truncated node data");
    std::memcpy(&log_odds, data_.data() + pos_, sizeof log_odds);
    const auto children = static_cast<unsigned char>(data_[pos_ + sizeof log_odds]);
    pos_ += sizeof log_odds + 1;
    ++nodes_;
    if (!std::isfinite(log_odds)) fail("node " + std::to_string(nodes_ - 1) + " has a non-finite log-odds");
    if (children != 0 && depth >= kTreeDepth)
      fail("nodes nest deeper than the tree's " + std::to_string(kTreeDepth) + " levels");
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) fullNode(depth + 1);
  }

  [[nodiscard]] std::size_t nodes() const noexcept { return nodes_; }

 private:
  std::string path_;
  std::string_view data_;
  std::size_t pos_;
  std::string kind_;
  std::size_t nodes_ = 0;
};

OctreeFile checkOctreeFile(const std::string& path, const std::string& data, bool binary) {
  const std::string kind = binary ? ".bt" : ".ot";
  auto fail = [&](const std::string& why) { badOctree(kind, path, why); };
  // The header, token by token as OctoMap's readBinaryFileHeader/readHeader read it.
  std::istringstream s(data);
  std::string first, token, id;
  std::getline(s, first);
  unsigned long long size = 0;
  double res = 0.0;
  bool have_size = false, have_res = false, have_data = false;
  auto skipLine = [&] {
    std::string rest;
    std::getline(s, rest);
  };
  while (!have_data && s >> token) {
    if (token == "data") {
      skipLine();
      have_data = true;
    } else if (token[0] == '#') {
      skipLine();
    } else if (token == "id") {
      if (!(s >> id)) fail("header line 'id' has no value");
    } else if (token == "size") {
      std::string value;
      s >> value;
      if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos)
        fail("header 'size' must be a number of nodes, got '" + value + "'");
      errno = 0;
      size = std::strtoull(value.c_str(), nullptr, 10);
      if (errno == ERANGE || size > std::numeric_limits<unsigned>::max())
        fail("header 'size' " + value + " is too large");
      have_size = true;
    } else if (token == "res") {
      std::string value;
      s >> value;
      char* end = nullptr;
      res = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(res))
        fail("header 'res' must be a finite number of metres, got '" + value + "'");
      have_res = true;
    } else {
      skipLine();  // OctoMap skips unknown keywords too
    }
  }
  if (!have_data) fail("header has no 'data' line (truncated?)");
  if (id != "OcTree") fail("holds an octree of type '" + id + "', expected OcTree");
  if (!have_size) fail("header has no 'size'");
  if (!have_res) fail("header has no 'res'");
  if (!(res >= kMinResolution && res <= kMaxResolution))
    fail("resolution " + std::to_string(res) + " m is outside [0.0001, 1000]");
  OctreeFile file;
  file.resolution = res;
  file.nodes = static_cast<std::size_t>(size);
  file.data_offset = s.eof() ? data.size() : static_cast<std::size_t>(s.tellg());
  if (size > 0) {
    OctreeChecker walk(path, data, file.data_offset, binary);
    if (binary) {
      walk.binaryNode(0);
      if (walk.nodes() + 1 != size)  // + 1: the root, which has no bits of its own
        fail("header says " + std::to_string(size) + " nodes, the data holds " +
             std::to_string(walk.nodes() + 1));
    } else {
      walk.fullNode(0);
      if (walk.nodes() != size)
        fail("header says " + std::to_string(size) + " nodes, the data holds " +
             std::to_string(walk.nodes()));
    }
  }
  std::ostringstream header;
  header.precision(17);  // round-trips the resolution
  header << (binary ? kBinaryFirstLine : kFullFirstLine) << "\nid OcTree\nsize " << size << "\nres " << res
         << "\ndata\n";
  file.canonical_header = header.str();
  return file;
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

OccupancyMap OccupancyMap::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open map file '" + path + "'");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError("cannot read map file '" + path + "'");
  const std::string first = data.substr(0, data.find('\n'));
  const bool binary = first.rfind(kBinaryFirstLine, 0) == 0;
  if (!binary && first.rfind(kFullFirstLine, 0) != 0)
    throw InputError("'" + path + "' is not an OctoMap file (.bt or .ot)");
  // OctoMap's readers trust the file: they recurse once per level with no limit and read on past the
  // end of the data (the child bits are then whatever is on the stack), so a file that nests deeper
  // than the tree's 16 levels or ends early overflows the stack or builds a tree its keys cannot
  // address. The file is checked here first, and OctoMap is handed a header written from what was
  // checked, so that both read the same numbers.
  const OctreeFile file = checkOctreeFile(path, data, binary);
  std::istringstream checked(file.canonical_header + data.substr(file.data_offset));
  std::stringstream quiet;  // OctoMap reports problems on std::cerr; we report them ourselves
  auto* old = std::cerr.rdbuf(quiet.rdbuf());
  std::unique_ptr<octomap::OcTree> tree;
  if (binary) {
    tree = std::make_unique<octomap::OcTree>(file.resolution);
    if (!tree->readBinary(checked)) tree.reset();
  } else {
    std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(checked));
    if (auto* as_octree = dynamic_cast<octomap::OcTree*>(abstract.get())) {
      abstract.release();
      tree.reset(as_octree);
    }
  }
  std::cerr.rdbuf(old);
  if (!tree || tree->getResolution() != file.resolution || tree->size() != file.nodes)
    throw InputError("'" + path + "' is a corrupt OctoMap " + (binary ? ".bt" : ".ot") + " file");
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
