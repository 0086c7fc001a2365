// Triangle mesh helpers.
#include "vantage/kernels/geometry.hpp"

#include <Eigen/Geometry>
#include <limits>

namespace vantage {

Aabb TriangleMesh::bounds() const {
  if (vertices.empty()) return {};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v.cast<double>());
    hi = hi.cwiseMax(v.cast<double>());
  }
  return {lo, hi};
}

double TriangleMesh::area() const {
  double a = 0.0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d p0 = vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d p1 = vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d p2 = vertices[static_cast<std::size_t>(t[2])].cast<double>();
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t.array() + offset);
}

}  // namespace vantage
