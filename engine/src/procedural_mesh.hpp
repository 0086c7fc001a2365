// Small builders for the procedural built-in scenes: boxes, lofts between polygon rings, quads and
// rectangles with rectangular holes. Private to the engine.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage::detail {

using Ring = std::vector<Eigen::Vector3d>;

inline int addVertex(TriangleMesh& m, const Eigen::Vector3d& p) {
  m.vertices.push_back(p.cast<float>());
  return static_cast<int>(m.vertices.size()) - 1;
}

/// Quad a-b-c-d (counter-clockwise seen from the side it faces) as two triangles.
inline void addQuad(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const int i = addVertex(m, a), j = addVertex(m, b), k = addVertex(m, c), l = addVertex(m, d);
  m.triangles.emplace_back(i, j, k);
  m.triangles.emplace_back(i, k, l);
}

/// Closed axis-aligned box [lo, hi].
inline void addBox(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  addQuad(m, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});  // bottom
  addQuad(m, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});  // top
  addQuad(m, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});  // -y
  addQuad(m, {x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1});  // +y
  addQuad(m, {x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1});  // -x
  addQuad(m, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});  // +x
}

/// Fan-triangulated convex polygon.
inline void addPolygon(TriangleMesh& m, const Ring& ring) {
  std::vector<int> idx;
  for (const auto& p : ring) idx.push_back(addVertex(m, p));
  for (std::size_t i = 1; i + 1 < idx.size(); ++i) m.triangles.emplace_back(idx[0], idx[i], idx[i + 1]);
}

/// Side surface between two rings of equal size, optionally capped (convex caps).
inline void addLoft(TriangleMesh& m, const Ring& a, const Ring& b, bool cap_a, bool cap_b) {
  const std::size_t n = a.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    addQuad(m, a[i], a[j], b[j], b[i]);
  }
  if (cap_a) addPolygon(m, Ring(a.rbegin(), a.rend()));
  if (cap_b) addPolygon(m, b);
}

/// Ring of n points on an axis-aligned ellipse-like polygon in the plane x = const (for lofts along x).
inline Ring ringX(double x, double cy, double cz, double half_w, double half_h, int n, double phase = 0.0) {
  Ring r;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2.0 * 3.14159265358979323846 * i / n;
    r.emplace_back(x, cy + half_w * std::cos(a), cz + half_h * std::sin(a));
  }
  return r;
}

/// Rectangle in the plane z = const in the xy-plane [x0,x1]×[y0,y1] (upward facing).
inline Ring rectZ(double x0, double y0, double x1, double y1, double z) {
  return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
}

/// Cylinder with axis along y (a wheel), n sides, capped.
inline void addCylinderY(TriangleMesh& m, const Eigen::Vector3d& c, double radius, double width, int n) {
  Ring a, b;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * 3.14159265358979323846 * i / n;
    a.emplace_back(c.x() + radius * std::cos(t), c.y() - 0.5 * width, c.z() + radius * std::sin(t));
    b.emplace_back(c.x() + radius * std::cos(t), c.y() + 0.5 * width, c.z() + radius * std::sin(t));
  }
  addLoft(m, a, b, true, true);
}

struct Rect {
  double x0, y0, x1, y1;
};

/// Upward-facing horizontal surface at height z covering `outer` minus `holes`, split on the grid of
/// all rectangle edges (exact, no slivers).
inline void addSlabTop(TriangleMesh& m, const Rect& outer, const std::vector<Rect>& holes, double z) {
  std::vector<double> xs{outer.x0, outer.x1}, ys{outer.y0, outer.y1};
  for (const auto& h : holes) {
    xs.push_back(h.x0);
    xs.push_back(h.x1);
    ys.push_back(h.y0);
    ys.push_back(h.y1);
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      const double cx = 0.5 * (xs[i] + xs[i + 1]), cy = 0.5 * (ys[j] + ys[j + 1]);
      bool in_hole = false;
      for (const auto& h : holes) in_hole = in_hole || (cx > h.x0 && cx < h.x1 && cy > h.y0 && cy < h.y1);
      if (in_hole || cx < outer.x0 || cx > outer.x1 || cy < outer.y0 || cy > outer.y1) continue;
      addPolygon(m, rectZ(xs[i], ys[j], xs[i + 1], ys[j + 1], z));
    }
}

/// Inward-facing vertical walls of a rectangular shaft from z0 up to z1.
inline void addShaftWalls(TriangleMesh& m, const Rect& r, double z0, double z1) {
  addQuad(m, {r.x0, r.y0, z0}, {r.x0, r.y0, z1}, {r.x1, r.y0, z1}, {r.x1, r.y0, z0});
  addQuad(m, {r.x1, r.y1, z0}, {r.x1, r.y1, z1}, {r.x0, r.y1, z1}, {r.x0, r.y1, z0});
  addQuad(m, {r.x0, r.y1, z0}, {r.x0, r.y1, z1}, {r.x0, r.y0, z1}, {r.x0, r.y0, z0});
  addQuad(m, {r.x1, r.y0, z0}, {r.x1, r.y0, z1}, {r.x1, r.y1, z1}, {r.x1, r.y1, z0});
}

}  // namespace vantage::detail
