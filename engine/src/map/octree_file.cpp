// OctoMap's file formats, checked and read in parallel (octree_file.hpp).
//
// Both formats (octomap/AbstractOccupancyOcTree.cpp, AbstractOcTree.cpp, OcTreeBaseImpl.hxx,
// OccupancyOcTreeBase.hxx) are a text header of "id", "size" (the number of nodes, inner and leaves),
// "res" and "data" lines, then the nodes depth first. `.bt`: per inner node two bytes holding two bits
// per child (01 free leaf, 10 occupied leaf, 11 inner node, 00 no child, low bit first); a leaf's
// log-odds is the clamping bound of its state and an inner node's the largest of its children's (the
// root's the upper bound). `.ot`: per node its float log-odds and a byte with one bit per child.
#include "octree_file.hpp"

#include <octomap/OcTree.h>

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <functional>
#include <cctype>
#include <limits>
#include <sstream>

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage::mapfile {
namespace {

constexpr int kTreeDepth = 16;           // OcTree's fixed depth (OcTreeBaseImpl tree_depth)
constexpr double kMinResolution = 1e-4;  // 0.1 mm: finer keys than any sensor resolves
constexpr double kMaxResolution = 1e3;   // 1 km voxels: 65.5 km across at depth 16
constexpr std::size_t kMinTaskBytes = std::size_t{64} << 10;
constexpr std::size_t kTasksPerFile = 64;
constexpr std::size_t kOtRecord = sizeof(float) + 1;  // .ot: log-odds, child bits

[[noreturn]] void badOctree(const std::string& kind, const std::string& path, const std::string& why) {
  throw InputError("OctoMap " + kind + " file '" + path + "': " + why);
}

/// The two bits of child i in a .bt node's two bytes.
unsigned childBits(unsigned char low, unsigned char high, int i) noexcept {
  return ((i < 4 ? low : high) >> (2 * (i % 4))) & 3u;
}

class OctreeChecker {
 public:
  OctreeChecker(const std::string& path, std::string_view data, std::size_t pos, bool binary,
                std::vector<OctreeLayout::Entry>& inner)
      : path_(path), data_(data), pos_(pos), kind_(binary ? ".bt" : ".ot"), inner_(inner) {}

  [[noreturn]] void fail(const std::string& why) const { badOctree(kind_, path_, why); }

  /// Walks one .bt inner node at `depth` (its children lie at depth + 1).
  void binaryNode(int depth) {
    if (data_.size() - pos_ < 2) fail("truncated node data");
    const std::size_t entry = enter(depth);
    const auto low = static_cast<unsigned char>(data_[pos_]),
               high = static_cast<unsigned char>(data_[pos_ + 1]);
    pos_ += 2;
    int n_inner = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned bits = childBits(low, high, i);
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
    leave(entry);
  }

  /// Walks one .ot node at `depth`.
  void fullNode(int depth) {
    float log_odds = 0.0f;
    if (data_.size() - pos_ < kOtRecord) fail("truncated node data");
    std::memcpy(&log_odds, data_.data() + pos_, sizeof log_odds);
    const auto children = static_cast<unsigned char>(data_[pos_ + sizeof log_odds]);
    const std::size_t entry = children != 0 ? enter(depth) : kNoEntry;
    pos_ += kOtRecord;
    ++nodes_;
    if (!std::isfinite(log_odds)) fail("node " + std::to_string(nodes_ - 1) + " has a non-finite log-odds");
    if (children != 0 && depth >= kTreeDepth)
      fail("nodes nest deeper than the tree's " + std::to_string(kTreeDepth) + " levels");
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) fullNode(depth + 1);
    leave(entry);
  }

  [[nodiscard]] std::size_t nodes() const noexcept { return nodes_; }

 private:
  static constexpr std::size_t kNoEntry = std::numeric_limits<std::size_t>::max();

  std::size_t enter(int depth) {
    if (depth > OctreeLayout::kPlanDepth) return kNoEntry;
    inner_.push_back({pos_, 0, 0, static_cast<std::uint8_t>(depth)});
    return inner_.size() - 1;
  }
  void leave(std::size_t entry) {
    if (entry == kNoEntry) return;
    inner_[entry].span = pos_ - inner_[entry].offset;
    inner_[entry].end = static_cast<std::uint32_t>(inner_.size());
  }

  std::string path_;
  std::string_view data_;
  std::size_t pos_;
  std::string kind_;
  std::vector<OctreeLayout::Entry>& inner_;
  std::size_t nodes_ = 0;
};

/// OcTree with the two members a reader sets: the root and the node count. Adds no state: the
/// object is used and destroyed as an octomap::OcTree.
class AssembledOcTree final : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;
  octomap::OcTreeNode* makeRoot() {
    root = new octomap::OcTreeNode();
    tree_size = 1;
    size_changed = true;
    return root;
  }
  void setNodeCount(std::size_t n) noexcept {
    tree_size = n;
    size_changed = true;
  }
};

float readFloat(const char* p) noexcept {
  float f;
  std::memcpy(&f, p, sizeof f);
  return f;
}

/// One subtree of a .bt file, as OccupancyOcTreeBase::readBinaryNode reads it: `node`'s log-odds the
/// upper clamping bound, its children made, each inner child read and then given the largest of its
/// children's log-odds. `maker` makes the nodes (and counts them).
void readBinarySubtree(octomap::OcTree& maker, octomap::OcTreeNode* node, const char*& p, float lo, float hi) {
  node->setLogOdds(hi);
  const auto low = static_cast<unsigned char>(p[0]), high = static_cast<unsigned char>(p[1]);
  p += 2;
  for (unsigned i = 0; i < 8; ++i) {
    const unsigned bits = childBits(low, high, static_cast<int>(i));
    if (bits == 0) continue;
    octomap::OcTreeNode* child = maker.createNodeChild(node, i);
    child->setLogOdds(bits == 1 ? lo : hi);  // an inner child's is set after its children
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (childBits(low, high, static_cast<int>(i)) != 3) continue;
    octomap::OcTreeNode* child = maker.getNodeChild(node, i);
    readBinarySubtree(maker, child, p, lo, hi);
    child->setLogOdds(child->getMaxChildLogOdds());
  }
}

/// One subtree of a .ot file, as OcTreeBaseImpl::readNodesRecurs reads it.
void readFullSubtree(octomap::OcTree& maker, octomap::OcTreeNode* node, const char*& p) {
  node->setLogOdds(readFloat(p));
  const auto children = static_cast<unsigned char>(p[sizeof(float)]);
  p += kOtRecord;
  for (unsigned i = 0; i < 8; ++i)
    if (children & (1u << i)) readFullSubtree(maker, maker.createNodeChild(node, i), p);
}

struct Task {
  octomap::OcTreeNode* node;
  std::size_t offset;
};

/// Makes, on the calling thread, the nodes of the entries too large for one task, and lists the
/// tasks that read the rest. `skeleton` gets the entries made here, parents before children.
class Planner {
 public:
  Planner(AssembledOcTree& tree, std::string_view data, const OctreeLayout& layout, std::size_t grain)
      : tree_(tree), data_(data), layout_(layout), grain_(grain), lo_(tree.getClampingThresMinLog()),
        hi_(tree.getClampingThresMaxLog()) {}

  void plan(std::uint32_t k, octomap::OcTreeNode* node) {
    const OctreeLayout::Entry& e = layout_.inner[k];
    if (e.span <= grain_ || e.depth >= OctreeLayout::kPlanDepth) {
      tasks.push_back({node, e.offset});
      return;
    }
    skeleton.push_back({node, k});
    const char* p = data_.data() + e.offset;
    std::uint32_t next = k + 1;  // the entry of the next inner child
    if (layout_.binary) {
      node->setLogOdds(hi_);
      const auto low = static_cast<unsigned char>(p[0]), high = static_cast<unsigned char>(p[1]);
      for (unsigned i = 0; i < 8; ++i) {
        const unsigned bits = childBits(low, high, static_cast<int>(i));
        if (bits == 0) continue;
        octomap::OcTreeNode* child = tree_.createNodeChild(node, i);
        child->setLogOdds(bits == 1 ? lo_ : hi_);
      }
      for (unsigned i = 0; i < 8; ++i) {
        if (childBits(low, high, static_cast<int>(i)) != 3) continue;
        plan(next, tree_.getNodeChild(node, i));
        next = layout_.inner[next].end;
      }
      return;
    }
    node->setLogOdds(readFloat(p));
    const auto children = static_cast<unsigned char>(p[sizeof(float)]);
    std::size_t at = e.offset + kOtRecord;
    for (unsigned i = 0; i < 8; ++i) {
      if (!(children & (1u << i))) continue;
      octomap::OcTreeNode* child = tree_.createNodeChild(node, i);
      if (data_[at + sizeof(float)] == 0) {  // a leaf: its record alone
        child->setLogOdds(readFloat(data_.data() + at));
        at += kOtRecord;
      } else {
        plan(next, child);
        at += layout_.inner[next].span;
        next = layout_.inner[next].end;
      }
    }
  }

  struct Made {
    octomap::OcTreeNode* node;
    std::uint32_t entry;
  };
  std::vector<Task> tasks;
  std::vector<Made> skeleton;

 private:
  AssembledOcTree& tree_;
  std::string_view data_;
  const OctreeLayout& layout_;
  std::size_t grain_;
  float lo_, hi_;
};

/// The header's values, read token by token as OctoMap's readBinaryFileHeader/readHeader read them.
struct Header {
  std::string id;
  unsigned long long size = 0;
  double res = 0.0;
  bool have_size = false, have_res = false, have_data = false;
  std::size_t data_offset = 0;
};

Header readHeader(std::string_view text, const std::function<void(const std::string&)>& fail) {
  std::istringstream s{std::string(text)};
  Header h;
  std::string first, token;
  std::getline(s, first);
  auto skipLine = [&] {
    std::string rest;
    std::getline(s, rest);
  };
  while (!h.have_data && s >> token) {
    if (token == "data") {
      skipLine();
      h.have_data = true;
    } else if (token[0] == '#') {
      skipLine();
    } else if (token == "id") {
      if (!(s >> h.id)) fail("header line 'id' has no value");
    } else if (token == "size") {
      std::string value;
      s >> value;
      if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos)
        fail("header 'size' must be a number of nodes, got '" + value + "'");
      errno = 0;
      h.size = std::strtoull(value.c_str(), nullptr, 10);
      if (errno == ERANGE || h.size > std::numeric_limits<unsigned>::max())
        fail("header 'size' " + value + " is too large");
      h.have_size = true;
    } else if (token == "res") {
      std::string value;
      s >> value;
      char* end = nullptr;
      h.res = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(h.res))
        fail("header 'res' must be a finite number of metres, got '" + value + "'");
      h.have_res = true;
    } else {
      skipLine();  // OctoMap skips unknown keywords too
    }
  }
  h.data_offset = s.eof() ? text.size() : static_cast<std::size_t>(s.tellg());
  return h;
}

/// One past the first line whose first word is "data": where the header most likely ends.
std::size_t firstDataLineEnd(std::string_view data) {
  std::size_t at = 0;
  while (at < data.size()) {
    const std::size_t eol = data.find('\n', at);
    const std::string_view line = data.substr(at, eol == std::string_view::npos ? data.size() - at : eol - at);
    const std::size_t first = line.find_first_not_of(" \t\r\v\f");
    if (first != std::string_view::npos && line.substr(first, 4) == "data" &&
        (first + 4 == line.size() || std::isspace(static_cast<unsigned char>(line[first + 4]))))
      return eol == std::string_view::npos ? data.size() : eol + 1;
    if (eol == std::string_view::npos) break;
    at = eol + 1;
  }
  return data.size();
}

}  // namespace

OctreeLayout checkOctreeFile(const std::string& path, std::string_view data, bool binary) {
  const std::string kind = binary ? ".bt" : ".ot";
  const std::function<void(const std::string&)> fail = [&](const std::string& why) { badOctree(kind, path, why); };
  // Only the header's lines are copied into a stream (the data can be hundreds of megabytes); where
  // they do not end the header as the tokens are read (a "data" line read as a value), all of it is.
  const std::size_t prefix = firstDataLineEnd(data);
  Header h = readHeader(data.substr(0, prefix), fail);
  if (!h.have_data && prefix < data.size()) h = readHeader(data, fail);
  const auto& [id, size, res, have_size, have_res, have_data, data_offset] = h;
  if (!have_data) fail("header has no 'data' line (truncated?)");
  if (id != "OcTree") fail("holds an octree of type '" + id + "', expected OcTree");
  if (!have_size) fail("header has no 'size'");
  if (!have_res) fail("header has no 'res'");
  if (!(res >= kMinResolution && res <= kMaxResolution))
    fail("resolution " + std::to_string(res) + " m is outside [0.0001, 1000]");
  OctreeLayout layout;
  layout.binary = binary;
  layout.resolution = res;
  layout.nodes = static_cast<std::size_t>(size);
  layout.data_offset = data_offset;
  if (size > 0) {
    OctreeChecker walk(path, data, layout.data_offset, binary, layout.inner);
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
  return layout;
}

std::unique_ptr<octomap::OcTree> assembleOctree(std::string_view data, const OctreeLayout& layout) {
  auto tree = std::make_unique<AssembledOcTree>(layout.resolution);
  if (layout.nodes == 0) return tree;
  octomap::OcTreeNode* root = tree->makeRoot();
  const float lo = tree->getClampingThresMinLog(), hi = tree->getClampingThresMaxLog();
  if (layout.inner.empty()) {  // a .ot of one leaf (a .bt root is always inner)
    root->setLogOdds(readFloat(data.data() + layout.data_offset));
    return tree;
  }
  const std::size_t grain = std::max(kMinTaskBytes, (data.size() - layout.data_offset) / kTasksPerFile);
  Planner planner(*tree, data, layout, grain);
  planner.plan(0, root);
  std::vector<std::size_t> made(planner.tasks.size(), 0);
  par::parallel_for(
      tbb::blocked_range<std::size_t>(0, planner.tasks.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t t = r.begin(); t != r.end(); ++t) {
          octomap::OcTree maker(layout.resolution);  // counts the nodes this task makes
          const Task& task = planner.tasks[t];
          const char* p = data.data() + task.offset;
          if (layout.binary) {
            readBinarySubtree(maker, task.node, p, lo, hi);
          } else {
            readFullSubtree(maker, task.node, p);
          }
          made[t] = maker.size();
        }
      },
      tbb::simple_partitioner());
  std::size_t nodes = tree->size();
  for (const std::size_t n : made) nodes += n;
  tree->setNodeCount(nodes);
  if (layout.binary) {
    // readBinaryNode gives an inner node the largest of its children's log-odds once they are read;
    // the root keeps the upper bound it was given first. Children come after their parents in the
    // skeleton, so the reverse order sets them from the bottom up; the tasks' roots are children of
    // skeleton nodes (or the root).
    for (auto it = planner.skeleton.rbegin(); it != planner.skeleton.rend(); ++it)
      for (unsigned i = 0; i < 8; ++i) {
        if (!tree->nodeChildExists(it->node, i)) continue;
        octomap::OcTreeNode* child = tree->getNodeChild(it->node, i);
        if (tree->nodeHasChildren(child)) child->setLogOdds(child->getMaxChildLogOdds());
      }
  }
  return tree;
}

namespace {

/// The lowest and highest metric corner over leaves, as OcTreeBaseImpl::calcMinMax computes them.
struct Extent {
  double min[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::max()};
  double max[3] = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                   -std::numeric_limits<double>::max()};
  std::size_t leaves = 0;

  /// A leaf at `depth` whose cube begins at voxel c0: its key is the leaf iterator's (the cube's
  /// lowest key plus half its side), its centre and side OcTree's keyToCoord and getNodeSize.
  void add(const octomap::OcTree& geometry, const Index::Cube& c0, int depth) {
    ++leaves;
    const std::int64_t half_keys = (std::int64_t{1} << (kTreeDepth - depth)) / 2;
    const double size = geometry.getNodeSize(static_cast<unsigned>(depth));
    const double half = size / 2.0;
    for (int a = 0; a < 3; ++a) {
      const auto key = static_cast<octomap::key_type>(c0[static_cast<std::size_t>(a)] + (std::int64_t{1} << 15) + half_keys);
      double v = geometry.keyToCoord(key, static_cast<unsigned>(depth)) - half;
      if (v < min[a]) min[a] = v;
      v += size;
      if (v > max[a]) max[a] = v;
    }
  }
  void merge(const Extent& o) {
    for (int a = 0; a < 3; ++a) {
      if (o.min[a] < min[a]) min[a] = o.min[a];
      if (o.max[a] > max[a]) max[a] = o.max[a];
    }
    leaves += o.leaves;
  }
};

Index::Cube childCube(const Index::Cube& c0, std::int64_t h, unsigned i) noexcept {
  return {c0[0] + ((i & 1) ? h : 0), c0[1] + ((i & 2) ? h : 0), c0[2] + ((i & 4) ? h : 0)};
}

std::int64_t cubeSide(int depth) noexcept { return std::int64_t{1} << (kTreeDepth - depth); }

}  // namespace

std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open map file '" + path + "'");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError("cannot read map file '" + path + "'");
  return data;
}

bool isBinaryOctree(const std::string& path, std::string_view data) {
  const std::string_view first = data.substr(0, data.find('\n'));
  if (first.rfind(kBinaryFirstLine, 0) == 0) return true;
  if (first.rfind(kFullFirstLine, 0) == 0) return false;
  throw InputError("'" + path + "' is not an OctoMap file (.bt or .ot)");
}

Index::Index(std::string path, std::string data) : path_(std::move(path)), data_(std::move(data)) {
  layout_ = checkOctreeFile(path_, data_, isBinaryOctree(path_, data_));
  const octomap::OcTree geometry(layout_.resolution);
  p_free_ = octomap::probability(geometry.getClampingThresMinLog());
  p_occupied_ = octomap::probability(geometry.getClampingThresMaxLog());
  if (layout_.nodes == 0) return;
  const std::size_t rs = recordSize(), off = layout_.data_offset;
  const Cube root{-kHalfRange, -kHalfRange, -kHalfRange};
  Extent extent;
  if (layout_.inner.empty() ||
      (layout_.binary && data_[off] == 0 && data_[off + 1] == 0)) {  // the root is the only node, a leaf
    records_ = {1};
    extent.add(geometry, root, 0);
  } else {
    records_.assign(layout_.inner[0].span / rs, 0);
    // The entries too large for one task, walked here (their records and leaf children), and the
    // subtrees the tasks walk, with their cubes.
    struct Part {
      std::size_t offset;
      Cube c0;
      int depth;
    };
    std::vector<Part> tasks;
    const std::size_t grain = std::max(kMinTaskBytes, (data_.size() - off) / kTasksPerFile);
    const auto collect = [&](const auto& self, std::uint32_t k, const Cube& c0) -> void {
      const OctreeLayout::Entry& e = layout_.inner[k];
      if (e.span <= grain || e.depth >= OctreeLayout::kPlanDepth) {
        tasks.push_back({e.offset, c0, e.depth});
        return;
      }
      records_[(e.offset - off) / rs] = static_cast<std::uint32_t>(e.span / rs);
      const std::int64_t h = cubeSide(e.depth + 1);
      std::uint32_t next = k + 1;
      if (layout_.binary) {
        const auto low = static_cast<unsigned char>(data_[e.offset]),
                   high = static_cast<unsigned char>(data_[e.offset + 1]);
        for (unsigned i = 0; i < 8; ++i) {
          const unsigned bits = childBits(low, high, static_cast<int>(i));
          if (bits == 1 || bits == 2) extent.add(geometry, childCube(c0, h, i), e.depth + 1);
          if (bits != 3) continue;
          self(self, next, childCube(c0, h, i));
          next = layout_.inner[next].end;
        }
        return;
      }
      const auto children = static_cast<unsigned char>(data_[e.offset + sizeof(float)]);
      std::size_t at = e.offset + rs;
      for (unsigned i = 0; i < 8; ++i) {
        if (!(children & (1u << i))) continue;
        if (data_[at + sizeof(float)] == 0) {
          records_[(at - off) / rs] = 1;
          extent.add(geometry, childCube(c0, h, i), e.depth + 1);
          at += rs;
        } else {
          self(self, next, childCube(c0, h, i));
          at += layout_.inner[next].span;
          next = layout_.inner[next].end;
        }
      }
    };
    collect(collect, 0, root);
    // Each task's subtree: the records of every node, its leaves and their extent.
    std::vector<Extent> parts(tasks.size());
    const auto walk = [&](const auto& self, std::size_t pos, const Cube& c0, int depth, Extent& x) -> std::size_t {
      std::size_t n = 1, at = pos + rs;
      const auto children = static_cast<unsigned char>(layout_.binary ? 1 : data_[pos + sizeof(float)]);
      if (children == 0) {  // a .ot leaf (a .bt leaf has no record of its own)
        x.add(geometry, c0, depth);
        records_[(pos - off) / rs] = 1;
        return n;
      }
      const std::int64_t h = cubeSide(depth + 1);  // the node is inner: depth < 16
      if (layout_.binary) {
        const auto low = static_cast<unsigned char>(data_[pos]), high = static_cast<unsigned char>(data_[pos + 1]);
        for (unsigned i = 0; i < 8; ++i) {
          const unsigned bits = childBits(low, high, static_cast<int>(i));
          if (bits == 1 || bits == 2) x.add(geometry, childCube(c0, h, i), depth + 1);
          if (bits != 3) continue;
          const std::size_t m = self(self, at, childCube(c0, h, i), depth + 1, x);
          n += m;
          at += m * rs;
        }
      } else {
        for (unsigned i = 0; i < 8; ++i) {
          if (!(children & (1u << i))) continue;
          const std::size_t m = self(self, at, childCube(c0, h, i), depth + 1, x);
          n += m;
          at += m * rs;
        }
      }
      records_[(pos - off) / rs] = static_cast<std::uint32_t>(n);
      return n;
    };
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, tasks.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t t = r.begin(); t != r.end(); ++t)
            walk(walk, tasks[t].offset, tasks[t].c0, tasks[t].depth, parts[t]);
        },
        tbb::simple_partitioner());
    for (const Extent& x : parts) extent.merge(x);
  }
  leaves_ = extent.leaves;
  bounds_ = Aabb{{extent.min[0], extent.min[1], extent.min[2]}, {extent.max[0], extent.max[1], extent.max[2]}};
}

}  // namespace vantage::mapfile
