// Where the robot can walk, remembered beyond the elevation window.
#include "vantage/engine/walk_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <queue>
#include <utility>

#include "vantage/kernels/error.hpp"

namespace vantage {

WalkMap::WalkMap(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double cell)
    : min_(min), cell_(cell) {
  if (!min.allFinite() || !max.allFinite() || !(max.x() > min.x()) || !(max.y() > min.y()))
    throw InputError("walk map: the region must be a finite box with min < max");
  if (!(cell > 0.0) || !std::isfinite(cell)) throw InputError("walk map: the cell must be > 0");
  const double nx = std::ceil((max.x() - min.x()) / cell), ny = std::ceil((max.y() - min.y()) / cell);
  if (nx * ny > static_cast<double>(std::int64_t{1} << 26)) throw InputError("walk map: too many cells");
  nx_ = static_cast<int>(nx);
  ny_ = static_cast<int>(ny);
  state_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_),
                static_cast<std::uint8_t>(State::kUnknown));
}

void WalkMap::update(const planners::TraversabilityMap& window, double blocked_share) {
  if (empty()) return;
  if (!(blocked_share > 0.0 && blocked_share <= 1.0))
    throw InputError("walk map: blocked_share must lie in (0, 1]");
  // Per grid cell: known window cells and unsafe ones among them, over the cells the window overlaps.
  const Eigen::Vector2d lo = window.windowMin();
  const int s = window.size();
  const double wc = window.cell();
  const int gi0 = std::max(0, static_cast<int>(std::floor((lo.x() - min_.x()) / cell_)));
  const int gj0 = std::max(0, static_cast<int>(std::floor((lo.y() - min_.y()) / cell_)));
  const int gi1 = std::min(nx_ - 1, static_cast<int>(std::floor((lo.x() + s * wc - min_.x()) / cell_)));
  const int gj1 = std::min(ny_ - 1, static_cast<int>(std::floor((lo.y() + s * wc - min_.y()) / cell_)));
  if (gi0 > gi1 || gj0 > gj1) return;
  const int w = gi1 - gi0 + 1, h = gj1 - gj0 + 1;
  std::vector<std::uint32_t> known(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0),
      unsafe(known.size(), 0);
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) {
      if (std::isnan(window.traversability(i, j))) continue;
      const double x = lo.x() + (i + 0.5) * wc, y = lo.y() + (j + 0.5) * wc;
      const int gi = static_cast<int>(std::floor((x - min_.x()) / cell_)) - gi0,
                gj = static_cast<int>(std::floor((y - min_.y()) / cell_)) - gj0;
      if (gi < 0 || gj < 0 || gi >= w || gj >= h) continue;
      const std::size_t k =
          static_cast<std::size_t>(gj) * static_cast<std::size_t>(w) + static_cast<std::size_t>(gi);
      ++known[k];
      if (!window.safe(i, j)) ++unsafe[k];
    }
  for (int gj = 0; gj < h; ++gj)
    for (int gi = 0; gi < w; ++gi) {
      const std::size_t k =
          static_cast<std::size_t>(gj) * static_cast<std::size_t>(w) + static_cast<std::size_t>(gi);
      if (known[k] == 0) continue;
      const bool blocked = static_cast<double>(unsafe[k]) >= blocked_share * static_cast<double>(known[k]);
      state_[index(gi0 + gi, gj0 + gj)] = static_cast<std::uint8_t>(blocked ? State::kBlocked : State::kFree);
    }
}

void WalkMap::clampedCell(const Eigen::Vector2d& p, int& i, int& j, double& outside) const noexcept {
  const double x = std::clamp(p.x(), min_.x(), min_.x() + nx_ * cell_),
               y = std::clamp(p.y(), min_.y(), min_.y() + ny_ * cell_);
  outside = std::hypot(p.x() - x, p.y() - y);
  i = std::clamp(static_cast<int>(std::floor((x - min_.x()) / cell_)), 0, nx_ - 1);
  j = std::clamp(static_cast<int>(std::floor((y - min_.y()) / cell_)), 0, ny_ - 1);
}

std::vector<double> WalkMap::distancesFrom(const Eigen::Vector2d& p) const {
  std::vector<double> d(state_.size(), kUnreachable);
  if (empty()) return d;
  int i0 = 0, j0 = 0;
  double outside = 0.0;
  clampedCell(p, i0, j0, outside);
  const auto blocked = [&](int i, int j) {
    return state_[index(i, j)] == static_cast<std::uint8_t>(State::kBlocked);
  };
  // Dijkstra; ties broken by the cell index, so the field is the same on every run.
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[index(i0, j0)] = outside;
  queue.push({outside, index(i0, j0)});
  const double diagonal = cell_ * std::sqrt(2.0);
  while (!queue.empty()) {
    const auto [dk, k] = queue.top();
    queue.pop();
    if (dk > d[k]) continue;
    const int i = static_cast<int>(k % static_cast<std::size_t>(nx_)),
              j = static_cast<int>(k / static_cast<std::size_t>(nx_));
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
        // Blocked cells are left alone, but for those within kStance cells of p: the robot stands
        // there, and a coarse cell that also holds the foot of a wall must not wall it in.
        const bool near_p = std::max(std::abs(a - i0), std::abs(b - j0)) <= kStance;
        if (!near_p && blocked(a, b)) continue;
        if (!near_p && di != 0 && dj != 0 && blocked(i + di, j) && blocked(i, j + dj))
          continue;  // no corner cut
        const double nd = dk + (di != 0 && dj != 0 ? diagonal : cell_);
        const std::size_t m = index(a, b);
        if (nd < d[m]) {
          d[m] = nd;
          queue.push({nd, m});
        }
      }
  }
  return d;
}

double WalkMap::distanceIn(const std::vector<double>& field, const Eigen::Vector2d& q) const {
  if (empty() || field.size() != state_.size()) return kUnreachable;
  int i = 0, j = 0;
  double outside = 0.0;
  clampedCell(q, i, j, outside);
  const std::size_t k = index(i, j);
  if (field[k] < kUnreachable) return field[k] + outside;
  double best = kUnreachable;
  for (int dj = -kStance; dj <= kStance; ++dj)
    for (int di = -kStance; di <= kStance; ++di) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
      const double v = field[index(a, b)];
      best = std::min(best, v + cell_ * std::hypot(static_cast<double>(di), static_cast<double>(dj)));
    }
  return best + outside;
}

void WalkMap::restore(const std::vector<std::uint8_t>& states) {
  if (states.size() != state_.size()) throw InputError("walk map: the states do not match the grid");
  for (const auto s : states)
    if (s > static_cast<std::uint8_t>(State::kBlocked))
      throw InputError("walk map: a state is not unknown, free or blocked");
  state_ = states;
}

}  // namespace vantage
