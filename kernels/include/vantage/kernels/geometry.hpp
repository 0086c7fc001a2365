// Small geometric value types shared by every layer: axis-aligned boxes, planar robot poses and
// triangle meshes. Plain data, no behaviour beyond validation helpers.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vantage {

/// Axis-aligned box [min, max] in metres, map frame.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();

  [[nodiscard]] bool valid() const noexcept {
    return (min.array() <= max.array()).all() && min.allFinite() && max.allFinite();
  }
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const noexcept {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  [[nodiscard]] Eigen::Vector3d size() const noexcept { return max - min; }
  [[nodiscard]] Eigen::Vector3d center() const noexcept { return 0.5 * (min + max); }
  [[nodiscard]] Aabb inflated(double margin) const noexcept {
    return {min.array() - margin, max.array() + margin};
  }
};

/// A robot pose on the ground: position (x, y) in metres and heading yaw in radians (SE(2)).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Indexed triangle mesh in metres, map frame, Z up.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices, counter-clockwise

  [[nodiscard]] bool empty() const noexcept { return triangles.empty(); }
  /// Bounding box of the referenced vertices; an empty mesh gives a zero box.
  [[nodiscard]] Aabb bounds() const;
  /// Total surface area in m².
  [[nodiscard]] double area() const;
  /// Appends another mesh (indices are offset).
  void append(const TriangleMesh& other);
};

/// A point cloud in metres, map frame (float, as OctoMap's Pointcloud).
using PointCloud = std::vector<Eigen::Vector3f>;

/// One scan action's data in the map frame (SPEC §1 step 1): the returns of every revolution of the
/// roll, all from one sensor origin at the standing pose, and the directions of the void rays
/// (no return within range).
struct Sweep {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  PointCloud points;                             ///< returns
  std::vector<Eigen::Vector3f> void_directions;  ///< unit directions of rays with no return
};

}  // namespace vantage
