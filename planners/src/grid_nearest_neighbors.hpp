// Exact, deterministic nearest-neighbour structure for OMPL's SE(2) trees (private to planners/src).
//
// OMPL's default (GNAT) picks its pivots with a generator seeded from OMPL's process-wide seed and
// returns equal-distance neighbours (RRT* adds the goal state several times) in an order that depends on
// those pivots; its linear scan is exact but sorts every element per query, which made RRT* spend most
// of its time there. This structure buckets the tree's motions on a square grid in (x, y), searches
// rings of buckets outwards until the ring's lower bound on the horizontal distance — a lower bound on
// the SE(2) distance for any yaw weight — exceeds the k-th best, draws nothing at random, and returns
// results ordered by (distance, insertion order), so ties come out the same every run.
#pragma once

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace vantage::planners::detail {

/// T is a pointer to an OMPL planner's Motion, whose `state` is an SE2StateSpace state.
template <typename T>
class GridNearestNeighbors final : public ompl::NearestNeighbors<T> {
 public:
  /// Bucket side, m: ~3 motions a bucket for a few thousand motions over a 12 m window.
  static constexpr double kBucket = 0.5;

  [[nodiscard]] bool reportsSortedResults() const override { return true; }
  void clear() override {
    buckets_.clear();
    inserted_.clear();
    next_id_ = 0;
    have_extent_ = false;
  }
  void add(const T& data) override {
    const auto [bx, by] = bucketOf(data);
    buckets_[key(bx, by)].push_back({data, next_id_++});
    inserted_.push_back(data);
    if (!have_extent_) {
      min_bx_ = max_bx_ = bx;
      min_by_ = max_by_ = by;
      have_extent_ = true;
    }
    min_bx_ = std::min(min_bx_, bx);
    max_bx_ = std::max(max_bx_, bx);
    min_by_ = std::min(min_by_, by);
    max_by_ = std::max(max_by_, by);
  }
  bool remove(const T& data) override {
    const auto it = std::find(inserted_.begin(), inserted_.end(), data);
    if (it == inserted_.end()) return false;
    inserted_.erase(it);
    const auto [bx, by] = bucketOf(data);
    auto& bucket = buckets_[key(bx, by)];
    bucket.erase(std::find_if(bucket.begin(), bucket.end(), [&](const Item& m) { return m.data == data; }));
    return true;
  }
  [[nodiscard]] T nearest(const T& data) const override {
    std::vector<T> out;
    search(data, 1, std::numeric_limits<double>::infinity(), out);
    if (out.empty()) throw ompl::Exception("GridNearestNeighbors: no elements");
    return out.front();
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    search(data, k, std::numeric_limits<double>::infinity(), nbh);
  }
  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    search(data, std::numeric_limits<std::size_t>::max(), radius, nbh);
  }
  [[nodiscard]] std::size_t size() const override { return inserted_.size(); }
  void list(std::vector<T>& data) const override { data = inserted_; }  // insertion order

 private:
  struct Item {
    T data;
    std::size_t id;
  };
  using Ranked = std::pair<std::pair<double, std::size_t>, T>;  // ((distance, id), element)

  static std::pair<std::int64_t, std::int64_t> bucketOf(const T& m) {
    const auto* s = m->state->template as<ompl::base::SE2StateSpace::StateType>();
    return {static_cast<std::int64_t>(std::floor(s->getX() / kBucket)),
            static_cast<std::int64_t>(std::floor(s->getY() / kBucket))};
  }
  static std::uint64_t key(std::int64_t bx, std::int64_t by) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(bx)) << 32) |
           static_cast<std::uint32_t>(by);
  }

  void search(const T& q, std::size_t k, double radius, std::vector<T>& nbh) const {
    nbh.clear();
    if (k == 0 || inserted_.empty()) return;
    std::vector<Ranked>& best = scratch_;  // max-heap on (distance, id) of at most k items
    best.clear();
    double bound = radius;
    const auto consider = [&](const Item& m) {
      const double d = this->distFun_(q, m.data);
      if (d > radius) return;
      const Ranked r{{d, m.id}, m.data};
      if (best.size() >= k) {
        if (!(r.first < best.front().first)) return;
        std::pop_heap(best.begin(), best.end(), less);
        best.back() = r;
      } else {
        best.push_back(r);
      }
      std::push_heap(best.begin(), best.end(), less);
      if (best.size() >= k) bound = std::min(bound, best.front().first.first);
    };
    const auto [qx, qy] = bucketOf(q);
    const std::int64_t max_ring =
        std::max({qx - min_bx_, max_bx_ - qx, qy - min_by_, max_by_ - qy, std::int64_t{0}});
    for (std::int64_t ring = 0; ring <= max_ring; ++ring) {
      // Every point of a bucket in ring r lies at least (r − 1) buckets away horizontally.
      if (ring >= 1 && static_cast<double>(ring - 1) * kBucket > bound) break;
      for (std::int64_t by = qy - ring; by <= qy + ring; ++by) {
        const bool edge_row = by == qy - ring || by == qy + ring;
        for (std::int64_t bx = qx - ring; bx <= qx + ring; bx += (edge_row || ring == 0) ? 1 : 2 * ring) {
          const auto it = buckets_.find(key(bx, by));
          if (it == buckets_.end()) continue;
          for (const Item& m : it->second) consider(m);
        }
      }
    }
    std::sort_heap(best.begin(), best.end(), less);  // ascending (distance, insertion id): canonical
    nbh.reserve(best.size());
    for (const auto& r : best) nbh.push_back(r.second);
  }
  static bool less(const Ranked& a, const Ranked& b) { return a.first < b.first; }

  std::unordered_map<std::uint64_t, std::vector<Item>> buckets_;
  std::vector<T> inserted_;
  std::size_t next_id_ = 0;
  bool have_extent_ = false;
  std::int64_t min_bx_ = 0, max_bx_ = 0, min_by_ = 0, max_by_ = 0;
  mutable std::vector<Ranked> scratch_;  // OMPL's trees query their structure from one thread
};

}  // namespace vantage::planners::detail
