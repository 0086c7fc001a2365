// Fast insertion of a sweep into the OcTree with OctoMap's insertPointCloud semantics.
//
// OctoMap (OccupancyOcTreeBase::insertPointCloud, 1.9.7) gathers the free and occupied keys of all
// rays into two unordered_sets, erases from the free set every key that is also occupied, and then
// calls updateNode once per key. Its cost is the hashing of every ray key and a 16-level descent,
// prune test and inner-node refresh per key. Here:
//   1. The keys of each ray are those of OctoMap's computeRayKeys / coordToKeyChecked / inBBX (the
//      same walk with the same float arithmetic, without storing the keys or walking beyond the
//      ROI), computed in parallel chunks; each worker ORs them into its own sparse set of 8x8x8
//      "bricks" of bits (one hash lookup per brick, not per key). The union of sets is
//      independent of which worker saw which ray, so the result does not depend on the thread count.
//   2. Occupied wins: free bricks are masked with the occupied bricks.
//   3. The keys are visited in Morton order (the octree's depth-first child order) and applied in
//      one recursive pass: every node is descended, created, expanded, pruned and refreshed once.
//
// Why the result is bit-identical to OctoMap's sequence of updateNode calls: each key is updated at
// most once, so its new log-odds is clamp(old + update) whatever the order, where old is the value
// at its location before the insertion (expansion copies a value down, pruning only merges equal
// values, so the value at a location changes only through its own update). OctoMap's early abort
// (the node found by search() is already at the clamp in the update's direction) therefore depends
// only on that old value, and is mirrored below at the same node search() would return. After every
// updateNode OctoMap leaves no collapsible node on the updated path and sets each inner node on it
// to the maximum of its children; a tree in which no node is collapsible is the unique minimal tree
// of its known cells and values, and max is order-independent, so the final structure, the inner
// values and the node count are the same for any order in which the same keys are applied, including
// the single pass here (which prunes and refreshes each touched node once, after all its children).
// With lazy_eval neither OctoMap nor this pass prunes or refreshes, and the structure (created and
// expanded nodes) is again a function of the key set. The argument assumes the tree passed in has
// no collapsible node, which holds for any tree built by non-lazy updates (OctoMap's or these).
#include "vantage/engine/map_builder.hpp"

#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {
namespace {

using octomap::OcTreeKey;
using octomap::OcTreeNode;
using octomap::point3d;

constexpr unsigned kTreeDepth = 16;  // OctoMap's OcTree is always 16 levels deep
constexpr std::size_t kChunk = 256;  // points per parallel task: fixed, so partitioning is reproducible

/// Spreads the low 21 bits of v so that bit i lands at bit 3i.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

std::uint64_t compact3(std::uint64_t v) {
  v &= 0x1249249249249249ULL;
  v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v ^ (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v ^ (v >> 8)) & 0x1f0000ff0000ffULL;
  v = (v ^ (v >> 16)) & 0x1f00000000ffffULL;
  v = (v ^ (v >> 32)) & 0x1fffff;
  return v;
}

/// Morton code with x in the lowest bit of each triple: its order is OctoMap's depth-first child
/// order (computeChildIdx adds 1 for x, 2 for y, 4 for z).
std::uint64_t morton(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return spread3(x) | spread3(y) << 1 | spread3(z) << 2;
}

OcTreeKey keyOfMorton(std::uint64_t m) {
  return OcTreeKey(static_cast<octomap::key_type>(compact3(m)),
                   static_cast<octomap::key_type>(compact3(m >> 1)),
                   static_cast<octomap::key_type>(compact3(m >> 2)));
}

/// A sparse set of keys: 8x8x8-cell bricks of bits in an open-addressing table (one lookup per
/// brick a ray passes through rather than per key; the last brick is cached).
class KeyBrickSet {
 public:
  using Mask = std::array<std::uint64_t, 8>;

  KeyBrickSet() { rehash(1024); }

  void insert(const OcTreeKey& k) {
    const std::uint64_t brick = brickOf(k);
    if (brick != last_brick_) {
      last_mask_ = &masks_[slot(brick)];
      last_brick_ = brick;
    }
    const unsigned bit =
        static_cast<unsigned>(kLocal[k[0] & 7] | kLocal[k[1] & 7] << 1 | kLocal[k[2] & 7] << 2);
    (*last_mask_)[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  }

  void unite(const KeyBrickSet& other) {
    for (std::size_t i = 0; i < other.bricks_.size(); ++i) {
      Mask& m = masks_[slot(other.bricks_[i])];
      for (int w = 0; w < 8; ++w) m[w] |= other.masks_[i][w];
    }
  }

  /// The mask of a brick, or nullptr when the set has no key in it.
  [[nodiscard]] const Mask* find(std::uint64_t brick) const {
    std::size_t h = hash(brick);
    for (;;) {
      const std::uint32_t s = table_[h];
      if (s == kEmpty) return nullptr;
      if (bricks_[s] == brick) return &masks_[s];
      h = (h + 1) & (table_.size() - 1);
    }
  }

  [[nodiscard]] const std::vector<std::uint64_t>& bricks() const noexcept { return bricks_; }
  [[nodiscard]] const Mask& mask(std::size_t i) const noexcept { return masks_[i]; }

  static std::uint64_t brickOf(const OcTreeKey& k) {
    return std::uint64_t{k[0]} >> 3 | (std::uint64_t{k[1]} >> 3) << 13 | (std::uint64_t{k[2]} >> 3) << 26;
  }
  static std::uint64_t brickMorton(std::uint64_t brick) {
    return morton(brick & 0x1fff, (brick >> 13) & 0x1fff, (brick >> 26) & 0x1fff);
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  static constexpr std::uint8_t kLocal[8] = {0, 1, 8, 9, 64, 65, 72, 73};  // 3-bit spread, x lowest

  [[nodiscard]] std::size_t hash(std::uint64_t b) const {
    return static_cast<std::size_t>((b * 0x9e3779b97f4a7c15ULL) >> 20) & (table_.size() - 1);
  }

  std::size_t slot(std::uint64_t brick) {
    std::size_t h = hash(brick);
    for (;;) {
      const std::uint32_t s = table_[h];
      if (s == kEmpty) break;
      if (bricks_[s] == brick) return s;
      h = (h + 1) & (table_.size() - 1);
    }
    const auto s = static_cast<std::uint32_t>(bricks_.size());
    bricks_.push_back(brick);
    masks_.push_back(Mask{});
    table_[h] = s;
    if (2 * bricks_.size() > table_.size()) {
      rehash(2 * table_.size());
      last_brick_ = kNoBrick;  // masks_ may have moved
    }
    return s;
  }

  void rehash(std::size_t size) {
    table_.assign(size, kEmpty);
    for (std::uint32_t s = 0; s < bricks_.size(); ++s) {
      std::size_t h = hash(bricks_[s]);
      while (table_[h] != kEmpty) h = (h + 1) & (size - 1);
      table_[h] = s;
    }
  }

  static constexpr std::uint64_t kNoBrick = ~std::uint64_t{0};
  std::vector<std::uint32_t> table_;
  std::vector<std::uint64_t> bricks_;
  std::vector<Mask> masks_;
  std::uint64_t last_brick_ = kNoBrick;
  Mask* last_mask_ = nullptr;
};

struct Worker {
  std::vector<OcTreeKey> run;  // one return's in-box keys
  KeyBrickSet free_keys;
  KeyBrickSet occupied_keys;
};

/// The ROI as OctoMap's bounding-box limit, in keys (inclusive), with a slab test for whole rays.
struct KeyBox {
  std::array<int, 3> lo{}, hi{};
  std::array<double, 3> min{}, max{};  // the cells' extent widened by half a cell: a conservative slab

  explicit KeyBox(const octomap::OcTree& tree) {
    OcTreeKey a, b;
    // OccupancyOcTreeBase::setBBXMin/Max derive bbx_min_key/bbx_max_key the same way
    const bool ok = tree.coordToKeyChecked(tree.getBBXMin(), a) && tree.coordToKeyChecked(tree.getBBXMax(), b);
    const double res = tree.getResolution();
    for (int i = 0; i < 3; ++i) {
      lo[i] = ok ? a[i] : 1;
      hi[i] = ok ? b[i] : 0;  // an invalid box holds no key
      min[i] = tree.keyToCoord(static_cast<octomap::key_type>(lo[i])) - res;
      max[i] = tree.keyToCoord(static_cast<octomap::key_type>(hi[i])) + res;
    }
  }

  [[nodiscard]] bool contains(const OcTreeKey& k) const {
    return k[0] >= lo[0] && k[1] >= lo[1] && k[2] >= lo[2] && k[0] <= hi[0] && k[1] <= hi[1] && k[2] <= hi[2];
  }

  /// False only when the segment a-b stays more than half a cell away from every cell of the box, so
  /// that no key of its walk can be inside (the walk visits the cells the segment crosses).
  [[nodiscard]] bool mayTouch(const point3d& a, const point3d& b) const {
    double t0 = 0.0, t1 = 1.0;
    for (int i = 0; i < 3; ++i) {
      const double o = a(i), d = static_cast<double>(b(i)) - o;
      if (d == 0.0) {
        if (o < min[i] || o > max[i]) return false;
        continue;
      }
      double ta = (min[i] - o) / d, tb = (max[i] - o) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    return true;
  }
};

/// The keys OctoMap's computeRayKeys (1.9.7, Amanatides & Woo) gives for origin -> end, with the same
/// float and double arithmetic step for step, handed to visit() in ray order instead of stored. With a
/// box, only the keys inside it are visited, and the walk stops once it has left the box: a walk moves
/// monotonically along each axis, so it cannot come back. The visited keys are therefore exactly
/// computeRayKeys' keys filtered by inBBX, without the steps beyond the box.
enum class Walk { kOutOfRange, kDone, kLeftBox };  // kOutOfRange: computeRayKeys returns false

template <class Visit>
Walk walkRayKeys(const octomap::OcTree& tree, const point3d& origin, const point3d& end, const KeyBox* box,
                 Visit&& visit) {
  OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end))
    return Walk::kOutOfRange;
  if (key_origin == key_end) return Walk::kDone;

  point3d direction = end - origin;
  const auto length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  OcTreeKey key = key_origin;
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double border = tree.keyToCoord(key[i]);
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  if (box) {
    for (int i = 0; i < 3; ++i) {
      const bool past = (step[i] > 0 && key[i] > box->hi[i]) || (step[i] < 0 && key[i] < box->lo[i]) ||
                        (step[i] == 0 && (key[i] < box->lo[i] || key[i] > box->hi[i]));
      if (past) return Walk::kLeftBox;
    }
    if (box->contains(key)) visit(key);
  } else {
    visit(key);
  }
  for (;;) {
    unsigned dim;
    if (t_max[0] < t_max[1])
      dim = t_max[0] < t_max[2] ? 0 : 2;
    else
      dim = t_max[1] < t_max[2] ? 1 : 2;
    key[dim] = static_cast<octomap::key_type>(key[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (key == key_end) break;
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) break;
    if (box) {
      if ((step[dim] > 0 && key[dim] > box->hi[dim]) || (step[dim] < 0 && key[dim] < box->lo[dim]))
        return Walk::kLeftBox;
      if (!box->contains(key)) continue;
    }
    visit(key);
  }
  return Walk::kDone;
}

/// One return, exactly as OccupancyOcTreeBase::computeUpdate (OctoMap 1.9.7) treats it. In the
/// bounding-box case OctoMap adds the ray's keys from the last one back towards the sensor until one
/// is outside the box. The in-box keys of a monotone walk are one run, so that is the whole run when
/// the last key is inside, and nothing when the walk left the box before its end (possible only where
/// rounding carries the walk one cell past an end point on the box's face).
void collectReturn(const octomap::OcTree& tree, const KeyBox* box, const point3d& origin, const point3d& p,
                   double maxrange, bool through_box, Worker& w) {
  const auto free = [&w](const OcTreeKey& k) { w.free_keys.insert(k); };
  if (!box) {
    if (maxrange < 0.0 || (p - origin).norm() <= maxrange) {
      walkRayKeys(tree, origin, p, nullptr, free);
      OcTreeKey key;
      if (tree.coordToKeyChecked(p, key)) w.occupied_keys.insert(key);
    } else {
      const point3d direction = (p - origin).normalized();
      const point3d new_end = origin + direction * static_cast<float>(maxrange);
      walkRayKeys(tree, origin, new_end, nullptr, free);
    }
  } else if (tree.inBBX(p) && (maxrange < 0.0 || (p - origin).norm() <= maxrange)) {
    OcTreeKey key;
    if (tree.coordToKeyChecked(p, key)) w.occupied_keys.insert(key);
    w.run.clear();
    if (walkRayKeys(tree, origin, p, box, [&w](const OcTreeKey& k) { w.run.push_back(k); }) == Walk::kDone)
      for (const auto& k : w.run) w.free_keys.insert(k);
  } else if (through_box && !tree.inBBX(p)) {
    // A return beyond the box: the box cells its ray crosses are seen free, as along a void ray
    // (the end cell is outside and not touched). Within maxrange, as OctoMap's maxrange rays.
    point3d end = p;
    if (maxrange >= 0.0 && (p - origin).norm() > maxrange)
      end = origin + (p - origin).normalized() * static_cast<float>(maxrange);
    if (!box->mayTouch(origin, end)) return;
    walkRayKeys(tree, origin, end, box, [&w](const OcTreeKey& k) { w.free_keys.insert(k); });
  }
}

/// A void ray (no return): free space up to `range` along it, inside the bounding box when set.
void collectVoidRay(const octomap::OcTree& tree, const KeyBox* box, const point3d& origin, const point3d& dir,
                    float range, Worker& w) {
  const point3d end = origin + dir * range;
  if (box && !box->mayTouch(origin, end)) return;
  walkRayKeys(tree, origin, end, box, [&w](const OcTreeKey& k) { w.free_keys.insert(k); });
}

/// Access to the node count and size flag of an OcTree, which OctoMap keeps protected: a pointer to
/// a protected member formed inside a derived class may be applied to any object of the base.
struct TreeCounters : octomap::OcTree {
  static std::size_t& size(octomap::OcTree& t) { return t.*(&TreeCounters::tree_size); }
  static bool& sizeChanged(octomap::OcTree& t) { return t.*(&TreeCounters::size_changed); }
};

/// Applies Morton-sorted updates (code << 1 | occupied) to the subtree under a node, mirroring
/// OccupancyOcTreeBase::updateNode / updateNodeRecurs. Disjoint subtrees are updated in parallel.
/// Node creation, expansion and pruning go through a per-worker scratch OcTree: OctoMap's node
/// functions only touch the tree's node counter, so each worker counts into its own and the sum is
/// added to the real tree once (its counter is not atomic).
class BatchUpdater {
 public:
  BatchUpdater(octomap::OcTree& tree, bool lazy)
      : tree_(tree),
        lazy_(lazy),
        hit_(tree.getProbHitLog()),
        miss_(tree.getProbMissLog()),
        clamp_min_(tree.getClampingThresMinLog()),
        clamp_max_(tree.getClampingThresMaxLog()),
        scratch_([&tree] { return octomap::OcTree(tree.getResolution()); }) {}

  /// Returns whether anything under node changed.
  bool apply(OcTreeNode* node, bool just_created, unsigned depth, std::uint64_t* b, std::uint64_t* e) {
    if (depth == kTreeDepth) {  // one key per leaf: the sets are disjoint and deduplicated
      const float update = (*b & 1) ? hit_ : miss_;
      if (!just_created && aborts(node->getLogOdds(), update)) return false;
      tree_.updateNodeLogOdds(node, update);
      return true;
    }
    octomap::OcTree& ops = scratch_.local();
    if (!just_created && !ops.nodeHasChildren(node)) {
      // A pruned leaf: search() would return it for every key below, so OctoMap's early abort
      // compares against its value; the keys that survive expand it (and every level below).
      const float value = node->getLogOdds();
      e = std::remove_if(b, e, [&](std::uint64_t c) { return aborts(value, (c & 1) ? hit_ : miss_); });
      if (b == e) return false;
      ops.expandNode(node);
    }
    const unsigned shift = 3 * (kTreeDepth - 1 - depth) + 1;
    struct Group {
      std::uint64_t *b, *e;
      OcTreeNode* child;
      bool created;
    };
    std::array<Group, 8> groups;
    std::size_t n = 0;
    for (std::uint64_t* gb = b; gb != e; ++n) {
      const unsigned child = static_cast<unsigned>((*gb >> shift) & 7);
      std::uint64_t* ge = gb + 1;
      while (ge != e && ((*ge >> shift) & 7) == child) ++ge;
      const bool created = !ops.nodeChildExists(node, child);
      if (created) ops.createNodeChild(node, child);
      groups[n] = {gb, ge, ops.getNodeChild(node, child), created};
      gb = ge;
    }
    std::array<char, 8> touched{};
    if (n > 1 && e - b >= kParallelKeys) {  // big enough to be worth a task per child
      par::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        const Group& g = groups[i];
        touched[i] = apply(g.child, g.created, depth + 1, g.b, g.e);
      });
    } else {
      for (std::size_t i = 0; i < n; ++i)
        touched[i] = apply(groups[i].child, groups[i].created, depth + 1, groups[i].b, groups[i].e);
    }
    const bool any = std::any_of(touched.begin(), touched.begin() + static_cast<std::ptrdiff_t>(n),
                                 [](char t) { return t != 0; });
    if (any && !lazy_) {
      octomap::OcTree& after = scratch_.local();  // the thread may differ after the parallel loop
      if (!after.pruneNode(node)) node->updateOccupancyChildren();
    }
    return any;
  }

  /// Adds the workers' node counts to the tree.
  void commitCounts() {
    std::size_t delta = 0;  // unsigned wrap-around: deletions count negatively, the sum is exact
    for (octomap::OcTree& s : scratch_) delta += s.size();
    TreeCounters::size(tree_) += delta;
    TreeCounters::sizeChanged(tree_) = true;
  }

 private:
  static constexpr std::ptrdiff_t kParallelKeys = 1 << 14;

  [[nodiscard]] bool aborts(float value, float update) const {
    return (update >= 0 && value >= clamp_max_) || (update <= 0 && value <= clamp_min_);
  }

  octomap::OcTree& tree_;
  bool lazy_;
  float hit_, miss_, clamp_min_, clamp_max_;
  tbb::enumerable_thread_specific<octomap::OcTree> scratch_;
};

}  // namespace

void insertSweep(OccupancyMap& map, const Sweep& sweep, const InsertOptions& options, MapChanges* changes) {
  if (!sweep.origin.allFinite()) throw InputError("sweep origin must be finite");
  for (const auto& p : sweep.points)
    if (!p.allFinite()) throw InputError("sweep contains a non-finite point");
  if (options.clear_void_rays) {
    if (!std::isfinite(options.void_ray_range) || options.void_ray_range <= 0.0)
      throw InputError("map.void_ray_range must be a positive number of metres");
    for (const auto& d : sweep.void_directions)
      if (!d.allFinite()) throw InputError("sweep contains a non-finite void-ray direction");
  }
  if (std::isnan(options.max_range)) throw InputError("max_range must not be NaN");

  octomap::OcTree& tree = map.tree();
  const point3d origin(static_cast<float>(sweep.origin.x()), static_cast<float>(sweep.origin.y()),
                       static_cast<float>(sweep.origin.z()));
  const std::size_t n_returns = sweep.points.size();
  const std::size_t n_void = options.clear_void_rays ? sweep.void_directions.size() : 0;
  const std::size_t n_rays = n_returns + n_void;
  if (n_rays == 0) return;

  // 1. key sets, in parallel
  std::optional<KeyBox> box;
  if (tree.bbxSet()) box.emplace(tree);
  const KeyBox* bbx = box ? &*box : nullptr;
  tbb::enumerable_thread_specific<Worker> workers;
  ThreadArena arena(options.threads);
  arena.execute([&] {
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, n_rays, kChunk),
        [&](const tbb::blocked_range<std::size_t>& r) {
          Worker& w = workers.local();
          for (std::size_t i = r.begin(); i < r.end(); ++i) {
            if (i < n_returns) {
              const auto& q = sweep.points[i];
              collectReturn(tree, bbx, origin, point3d(q.x(), q.y(), q.z()), options.max_range,
                            options.clear_through_roi, w);
            } else {
              const auto& d = sweep.void_directions[i - n_returns];
              collectVoidRay(tree, bbx, origin, point3d(d.x(), d.y(), d.z()),
                             static_cast<float>(options.void_ray_range), w);
            }
          }
        },
        tbb::simple_partitioner());
  });

  // 2. union of the workers' sets (order-independent), occupied wins
  KeyBrickSet free_keys, occupied_keys;
  for (const Worker& w : workers) {
    free_keys.unite(w.free_keys);
    occupied_keys.unite(w.occupied_keys);
  }
  struct Brick {
    std::uint64_t morton;
    KeyBrickSet::Mask free, occupied;
  };
  std::vector<Brick> bricks;
  bricks.reserve(free_keys.bricks().size() + occupied_keys.bricks().size());
  for (std::size_t i = 0; i < free_keys.bricks().size(); ++i) {
    const std::uint64_t id = free_keys.bricks()[i];
    Brick b{KeyBrickSet::brickMorton(id), free_keys.mask(i), {}};
    if (const auto* occ = occupied_keys.find(id)) b.occupied = *occ;
    for (int w = 0; w < 8; ++w) b.free[w] &= ~b.occupied[w];
    bricks.push_back(b);
  }
  for (std::size_t i = 0; i < occupied_keys.bricks().size(); ++i) {
    const std::uint64_t id = occupied_keys.bricks()[i];
    if (!free_keys.find(id)) bricks.push_back({KeyBrickSet::brickMorton(id), {}, occupied_keys.mask(i)});
  }
  std::sort(bricks.begin(), bricks.end(), [](const Brick& a, const Brick& b) { return a.morton < b.morton; });
  if (changes) {
    for (std::size_t i = 0; i < free_keys.bricks().size(); ++i) {
      const std::uint64_t id = free_keys.bricks()[i];
      changes->bricks.push_back(occupied_keys.find(id) ? id | MapChanges::kHit : id);
    }
    for (std::size_t i = 0; i < occupied_keys.bricks().size(); ++i) {
      const std::uint64_t id = occupied_keys.bricks()[i];
      if (!free_keys.find(id)) changes->bricks.push_back(id | MapChanges::kHit);
    }
  }

  // 3. Morton-ordered updates, code << 1 | occupied
  std::vector<std::uint64_t> updates;
  for (const Brick& b : bricks) {
    for (int w = 0; w < 8; ++w) {
      std::uint64_t any = b.free[w] | b.occupied[w];
      while (any) {
        const int bit = __builtin_ctzll(any);
        any &= any - 1;
        const std::uint64_t code = b.morton << 9 | static_cast<std::uint64_t>(w * 64 + bit);
        updates.push_back(code << 1 | ((b.occupied[w] >> bit) & 1));
      }
    }
  }
  if (updates.empty()) return;

  // 4. apply once. OctoMap creates the root inside updateNode; let it do so for the first key.
  std::uint64_t* first = updates.data();
  std::uint64_t* last = updates.data() + updates.size();
  if (tree.getRoot() == nullptr) {
    tree.updateNode(keyOfMorton(*first >> 1), static_cast<bool>(*first & 1), options.lazy_eval);
    ++first;
  }
  if (tree.isChangeDetectionEnabled()) {
    // change tracking is per updateNode call; keep OctoMap's own path for it
    for (; first != last; ++first)
      tree.updateNode(keyOfMorton(*first >> 1), static_cast<bool>(*first & 1), options.lazy_eval);
    return;
  }
  BatchUpdater updater(tree, options.lazy_eval);
  arena.execute([&] { updater.apply(tree.getRoot(), false, 0, first, last); });
  updater.commitCounts();
}

void insertFreeCylinder(OccupancyMap& map, double x, double y, double z0, double z1, double radius,
                        MapChanges* changes) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z0) || !std::isfinite(z1) ||
      !std::isfinite(radius))
    throw InputError("free cylinder: every coordinate must be finite");
  if (radius < 0.0 || z1 < z0) throw InputError("free cylinder: needs radius >= 0 and z0 <= z1");
  octomap::OcTree& tree = map.tree();
  const double res = tree.getResolution();
  const auto roi = map.roi();
  const auto lo = [res](double v) { return static_cast<std::int64_t>(std::floor(v / res)); };
  for (std::int64_t k = lo(z0); k <= lo(z1); ++k)
    for (std::int64_t j = lo(y - radius); j <= lo(y + radius); ++j)
      for (std::int64_t i = lo(x - radius); i <= lo(x + radius); ++i) {
        const Eigen::Vector3d c((static_cast<double>(i) + 0.5) * res, (static_cast<double>(j) + 0.5) * res,
                                (static_cast<double>(k) + 0.5) * res);
        if (c.z() < z0 || c.z() > z1) continue;
        if ((c.x() - x) * (c.x() - x) + (c.y() - y) * (c.y() - y) > radius * radius) continue;
        if (roi && !roi->contains(c)) continue;
        octomap::OcTreeKey key;
        if (!tree.coordToKeyChecked(c.x(), c.y(), c.z(), key)) continue;
        tree.updateNode(key, false);
        if (changes) changes->bricks.push_back(KeyBrickSet::brickOf(key));
      }
}

}  // namespace vantage
