// Exact body clearance against the scene's triangles: each triangle near the body is clipped to the
// body's height band and the 2-D distance from the body's axis to its projection taken.
#include "vantage/engine/path_safety.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {
namespace {

struct Triangle {
  std::array<Eigen::Vector3d, 3> v;
  double zmin, zmax;
};

/// Sutherland–Hodgman: the part of polygon `in` (n vertices) on the side keep(z) of the plane z = h.
int clipZ(const Eigen::Vector3d* in, int n, double h, bool above, Eigen::Vector3d* out) {
  int m = 0;
  const auto inside = [&](const Eigen::Vector3d& p) { return above ? p.z() >= h : p.z() <= h; };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % n];
    const bool ia = inside(a), ib = inside(b);
    if (ia) out[m++] = a;
    if (ia != ib) {
      const double t = (h - a.z()) / (b.z() - a.z());
      out[m++] = a + t * (b - a);
    }
  }
  return m;
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Distance in xy from p to the part of t between heights z0 and z1; +inf when there is none.
double bandDistance(const Triangle& t, const Eigen::Vector2d& p, double z0, double z1) {
  if (t.zmax < z0 || t.zmin > z1) return std::numeric_limits<double>::infinity();
  Eigen::Vector3d a[8], b[8];
  for (int i = 0; i < 3; ++i) a[i] = t.v[static_cast<std::size_t>(i)];
  int n = clipZ(a, 3, z0, true, b);
  n = clipZ(b, n, z1, false, a);
  if (n == 0) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  double area2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d u = a[i].head<2>(), w = a[(i + 1) % n].head<2>();
    best = std::min(best, segmentDistance(p, u, w));
    area2 += u.x() * w.y() - w.x() * u.y();
  }
  // Inside a projection with an interior (not a vertical face seen edge-on): distance 0.
  if (std::abs(area2) > 1e-12) {
    bool inside = true;
    for (int i = 0; i < n && inside; ++i) {
      const Eigen::Vector2d u = a[i].head<2>(), w = a[(i + 1) % n].head<2>();
      const double cross = (w.x() - u.x()) * (p.y() - u.y()) - (w.y() - u.y()) * (p.x() - u.x());
      inside = area2 > 0.0 ? cross >= 0.0 : cross <= 0.0;
    }
    if (inside) return 0.0;
  }
  return best;
}

}  // namespace

struct PathSafetyChecker::Impl {
  const Scene* scene = nullptr;
  BodyShape body;
  double reach = 2.0;
  std::vector<Triangle> tris;
  // 2-D grid of triangle indices (CSR), cells of kCell metres from (x0, y0)
  static constexpr double kCell = 1.0;
  double x0 = 0.0, y0 = 0.0;
  int nx = 0, ny = 0;
  std::vector<std::size_t> start;
  std::vector<std::uint32_t> index;

  void add(const TriangleMesh& mesh) {
    for (const auto& f : mesh.triangles) {
      Triangle t;
      for (int i = 0; i < 3; ++i)
        t.v[static_cast<std::size_t>(i)] = mesh.vertices[static_cast<std::size_t>(f[i])].cast<double>();
      t.zmin = std::min({t.v[0].z(), t.v[1].z(), t.v[2].z()});
      t.zmax = std::max({t.v[0].z(), t.v[1].z(), t.v[2].z()});
      tris.push_back(t);
    }
  }

  void cellRange(double lo, double hi, double origin, int n, int& a, int& b) const {
    a = std::clamp(static_cast<int>(std::floor((lo - origin) / kCell)), 0, n - 1);
    b = std::clamp(static_cast<int>(std::floor((hi - origin) / kCell)), 0, n - 1);
  }

  void buildGrid() {
    if (tris.empty()) return;
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    x0 = y0 = std::numeric_limits<double>::infinity();
    for (const auto& t : tris)
      for (const auto& v : t.v) {
        x0 = std::min(x0, v.x());
        y0 = std::min(y0, v.y());
        x1 = std::max(x1, v.x());
        y1 = std::max(y1, v.y());
      }
    nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / kCell)) + 1);
    ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / kCell)) + 1);
    const auto cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    std::vector<std::size_t> count(cells + 1, 0);
    const auto each = [&](const Triangle& t, auto&& f) {
      int i0, i1, j0, j1;
      cellRange(std::min({t.v[0].x(), t.v[1].x(), t.v[2].x()}), std::max({t.v[0].x(), t.v[1].x(), t.v[2].x()}),
                x0, nx, i0, i1);
      cellRange(std::min({t.v[0].y(), t.v[1].y(), t.v[2].y()}), std::max({t.v[0].y(), t.v[1].y(), t.v[2].y()}),
                y0, ny, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) f(static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + i);
    };
    for (const auto& t : tris) each(t, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
    start = count;
    index.resize(start.back());
    for (std::uint32_t k = 0; k < tris.size(); ++k) each(tris[k], [&](std::size_t c) { index[count[c]++] = k; });
  }

  [[nodiscard]] double clearance(double x, double y) const {
    const double g = scene->groundHeight(x, y);
    if (!std::isfinite(g) || tris.empty()) return reach;
    const double z0 = g + body.floor_gap, z1 = g + body.height;
    const double r = body.radius + reach;
    int i0, i1, j0, j1;
    cellRange(x - r, x + r, x0, nx, i0, i1);
    cellRange(y - r, y + r, y0, ny, j0, j1);
    const Eigen::Vector2d p(x, y);
    double d = std::numeric_limits<double>::infinity();
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + i;
        for (std::size_t k = start[c]; k < start[c + 1]; ++k) d = std::min(d, bandDistance(tris[index[k]], p, z0, z1));
      }
    return std::min(d - body.radius, reach);
  }
};

PathSafetyChecker::PathSafetyChecker(const Scene& scene, BodyShape body, double reach)
    : impl_(std::make_unique<Impl>()) {
  if (!(body.radius > 0.0) || !std::isfinite(body.radius))
    throw InputError("path safety: the footprint radius must be a positive number of metres");
  if (!std::isfinite(body.floor_gap) || !std::isfinite(body.height) || !(body.height > body.floor_gap))
    throw InputError("path safety: the body must end above where it starts (height > floor gap)");
  if (!(reach > 0.0) || !std::isfinite(reach))
    throw InputError("path safety: the reach must be a positive number of metres");
  impl_->scene = &scene;
  impl_->body = body;
  impl_->reach = reach;
  impl_->add(scene.object());
  for (const auto& part : scene.surroundings()) impl_->add(part.mesh);
  impl_->buildGrid();
}

PathSafetyChecker::~PathSafetyChecker() = default;
PathSafetyChecker::PathSafetyChecker(PathSafetyChecker&&) noexcept = default;
PathSafetyChecker& PathSafetyChecker::operator=(PathSafetyChecker&&) noexcept = default;

double PathSafetyChecker::clearance(double x, double y) const {
  return impl_->clearance(x, y);
}

PathSafety PathSafetyChecker::check(const std::vector<Pose2>& path, double step) const {
  if (!(step > 0.0) || !std::isfinite(step))
    throw InputError("path safety: the step must be a positive number of metres");
  std::vector<Eigen::Vector2d> states;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Eigen::Vector2d a(path[k].x, path[k].y);
    if (k + 1 < path.size()) {
      const Eigen::Vector2d b(path[k + 1].x, path[k + 1].y);
      const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((b - a).norm() / step)));
      for (std::size_t i = 0; i < n; ++i) states.push_back(a + (b - a) * (static_cast<double>(i) / n));
    } else {
      states.push_back(a);
    }
  }
  std::vector<double> gaps(states.size());
  par::parallel_for(tbb::blocked_range<std::size_t>(0, states.size(), 64), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) gaps[i] = impl_->clearance(states[i].x(), states[i].y());
  });
  PathSafety s;
  s.states = states.size();
  s.min_clearance_m = impl_->reach;
  for (double g : gaps) {  // count and minimum: exact whatever the partition
    if (g < 0.0) ++s.collisions;
    s.min_clearance_m = std::min(s.min_clearance_m, g);
  }
  return s;
}

}  // namespace vantage
