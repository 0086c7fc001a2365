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

}  // namespace vantage::mapfile
