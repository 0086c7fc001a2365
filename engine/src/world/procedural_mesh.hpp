// Small builders for the procedural built-in scenes: boxes, lofts between polygon rings, cylinders, quads,
// rectangles with rectangular holes and walls with recessed openings. Private to the engine.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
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

/// Faces of an axis-aligned box, by the direction they face.
enum BoxFace : unsigned {
  kBoxBottom = 1u,
  kBoxTop = 2u,
  kBoxMinusY = 4u,
  kBoxPlusY = 8u,
  kBoxMinusX = 16u,
  kBoxPlusX = 32u,
  kBoxAll = 63u,
};

/// The faces `faces` (BoxFace bits) of the axis-aligned box [lo, hi], facing outwards. A box standing
/// on the ground or against a wall leaves out the face it touches: it is not surface.
inline void addBoxFaces(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                        unsigned faces) {
  const double x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  if (faces & kBoxBottom) addQuad(m, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});
  if (faces & kBoxTop) addQuad(m, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});
  if (faces & kBoxMinusY) addQuad(m, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});
  if (faces & kBoxPlusY) addQuad(m, {x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1});
  if (faces & kBoxMinusX) addQuad(m, {x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1});
  if (faces & kBoxPlusX) addQuad(m, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});
}

/// Closed axis-aligned box [lo, hi].
inline void addBox(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  addBoxFaces(m, lo, hi, kBoxAll);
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

/// Cylinder from centre a to centre b (any axis), n sides facing outwards, each end optionally capped.
inline void addCylinder(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                        int n, bool cap_a, bool cap_b) {
  const Eigen::Vector3d u = (b - a).normalized();
  const Eigen::Vector3d e1 =
      (std::abs(u.z()) < 0.9 ? u.cross(Eigen::Vector3d::UnitZ()) : u.cross(Eigen::Vector3d::UnitX()))
          .normalized();
  const Eigen::Vector3d e2 = u.cross(e1);  // e1 x e2 = u: the rings turn anticlockwise about u
  Ring ra, rb;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * 3.14159265358979323846 * i / n;
    const Eigen::Vector3d r = radius * (std::cos(t) * e1 + std::sin(t) * e2);
    ra.push_back(a + r);
    rb.push_back(b + r);
  }
  addLoft(m, ra, rb, cap_a, cap_b);
}

/// Axis-aligned rectangles of the grid of all edges of `outer` and `holes` that lie in `outer` and in
/// no hole, each row's consecutive free cells merged into one rectangle. Hole edges outside `outer`
/// are ignored.
inline std::vector<Rect> freeCells(const Rect& outer, const std::vector<Rect>& holes) {
  std::vector<double> xs{outer.x0, outer.x1}, ys{outer.y0, outer.y1};
  for (const auto& h : holes) {
    for (double x : {h.x0, h.x1})
      if (x > outer.x0 && x < outer.x1) xs.push_back(x);
    for (double y : {h.y0, h.y1})
      if (y > outer.y0 && y < outer.y1) ys.push_back(y);
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  std::vector<Rect> out;
  for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
    const double cy = 0.5 * (ys[j] + ys[j + 1]);
    std::size_t run = xs.size();  // first column of the current run of free cells
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const double cx = 0.5 * (xs[i] + xs[i + 1]);
      bool free = true;
      for (const auto& h : holes) free = free && !(cx > h.x0 && cx < h.x1 && cy > h.y0 && cy < h.y1);
      if (free && run == xs.size()) run = i;
      const bool last = i + 2 == xs.size();
      if (run != xs.size() && (!free || last)) {
        out.push_back({xs[run], ys[j], free ? xs[i + 1] : xs[i], ys[j + 1]});
        run = xs.size();
      }
    }
  }
  return out;
}

/// Horizontal surface at height z covering `outer` minus `holes`, facing up or down.
inline void addHorizontal(TriangleMesh& m, const Rect& outer, const std::vector<Rect>& holes, double z,
                          bool up) {
  for (const Rect& c : freeCells(outer, holes)) {
    const Ring r = rectZ(c.x0, c.y0, c.x1, c.y1, z);
    addPolygon(m, up ? r : Ring(r.rbegin(), r.rend()));
  }
}

/// A vertical wall plane: a point is origin + s·along + z·up + d·out, with `out` the horizontal outward
/// normal and along = up × out (s grows to the right of a viewer outside).
struct WallFrame {
  Eigen::Vector3d origin;
  Eigen::Vector3d along;
  Eigen::Vector3d out;
  [[nodiscard]] Eigen::Vector3d at(double s, double z, double d = 0.0) const {
    return origin + s * along + d * out + Eigen::Vector3d(0.0, 0.0, z);
  }
};

/// A rectangular opening in a wall, in the wall's (s, z) coordinates (x0..x1 along, y0..y1 up),
/// recessed `depth` into it: a window or a door.
struct WallOpening {
  Rect r;
  double depth = 0.2;
  bool sill = true;  ///< false for a door on the ground, whose sill would be the ground itself
};

/// The outward face of the wall panel `panel` ((s, z) coordinates) of frame f, minus `covered`
/// rectangles (where something stands against the wall: the contact is no surface) and the openings,
/// each with its back face and reveals (jambs, head and, when it has one, sill), all facing the outside.
inline void addWall(TriangleMesh& m, const WallFrame& f, const Rect& panel, const std::vector<Rect>& covered,
                    const std::vector<WallOpening>& openings) {
  std::vector<Rect> holes = covered;
  for (const auto& o : openings) holes.push_back(o.r);
  for (const Rect& c : freeCells(panel, holes))
    addQuad(m, f.at(c.x0, c.y0), f.at(c.x1, c.y0), f.at(c.x1, c.y1), f.at(c.x0, c.y1));
  for (const auto& o : openings) {
    const double s0 = o.r.x0, s1 = o.r.x1, z0 = o.r.y0, z1 = o.r.y1, d = -o.depth;
    addQuad(m, f.at(s0, z0, d), f.at(s1, z0, d), f.at(s1, z1, d), f.at(s0, z1, d));  // back
    addQuad(m, f.at(s0, z0), f.at(s0, z0, d), f.at(s0, z1, d), f.at(s0, z1));        // left jamb
    addQuad(m, f.at(s1, z0, d), f.at(s1, z0), f.at(s1, z1), f.at(s1, z1, d));        // right jamb
    addQuad(m, f.at(s0, z1, d), f.at(s1, z1, d), f.at(s1, z1), f.at(s0, z1));        // head
    if (o.sill) addQuad(m, f.at(s0, z0), f.at(s1, z0), f.at(s1, z0, d), f.at(s0, z0, d));
  }
}

}  // namespace vantage::detail
