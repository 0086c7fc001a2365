// Scene files (YAML): what a simulated world is made of — the object of interest, its surroundings,
// the ground, the ROI margin and the robot's start pose — as a plain description; the engine's
// vantage::Scene loads and assembles the meshes it names.
//
// Format (all lengths in metres, angles in radians; paths relative to the scene file):
//
//   name: suv                      # optional; default: the file's stem
//   attribution: "..."             # optional: credit for third-party meshes, kept by `scene export`
//   object:                        # required: its surface is the coverage ground truth (SPEC §4)
//     mesh: suv.obj                # required
//     scale: 0.06                  # optional: one factor or [sx, sy, sz]; default 1. This is Gazebo's
//                                  #   model.sdf <mesh><scale>, which the mesh file itself does not carry.
//     position: [0, 0, 0]          # optional, default [0, 0, 0]
//     rpy: [0, 0, 0]               # optional roll, pitch, yaw (extrinsic X, then Y, then Z, as SDF
//                                  #   <pose>), default [0, 0, 0]
//   surroundings:                  # optional list of obstacle / structure meshes, same keys as object
//     - mesh: deck.ply
//       walkable: true             # optional, default false: the robot can stand on its upward faces
//   ground:                        # optional; default: a plane at height 0
//     height: 0.0                  # a horizontal ground plane at this height, and/or
//     mesh: terrain.ply            # a terrain mesh (same keys as object; always walkable)
//   roi_margin: 1.0                # optional, default 1.0 m (SPEC §1 step 3)
//   start: [x, y, yaw]             # required: the robot's start pose on the ground
//
// Each mesh is transformed as  p' = position + R(rpy) · (scale ⊙ p)  (Gazebo's order: scale, then pose).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage::io {

/// A mesh file placed in the world.
struct MeshPlacement {
  std::string mesh;                                    ///< absolute or relative-to-cwd path (resolved)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();     ///< per-axis factor (Gazebo <scale>)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< roll, pitch, yaw in rad
  bool walkable = false;                               ///< the robot may stand on it (surroundings only)
};

/// What a scene file says, with every mesh path resolved against the file's directory.
struct SceneDescription {
  std::string name;
  std::string attribution;
  MeshPlacement object;
  std::vector<MeshPlacement> surroundings;
  std::optional<double> ground_height = 0.0;  ///< a ground plane at this height, or none
  std::optional<MeshPlacement> terrain;       ///< a terrain mesh, or none
  double roi_margin = 1.0;                    ///< SPEC §1 step 3 default
  Pose2 start;
};

/// Parses a scene file. Throws vantage::FileError when it cannot be read, vantage::InputError (one
/// line naming the file and the key) for malformed YAML, missing keys, values of the wrong type,
/// non-finite numbers, a negative margin, a non-positive scale, unknown keys or mesh files that do
/// not exist.
[[nodiscard]] SceneDescription readSceneFile(const std::string& path);

/// Writes a scene file; mesh paths are written relative to the file's directory when they lie
/// under it. Throws vantage::FileError on failure.
void writeSceneFile(const std::string& path, const SceneDescription& scene);

/// The rigid transform + scale of a placement applied to a mesh: p' = position + R(rpy)·(scale ⊙ p).
[[nodiscard]] TriangleMesh placeMesh(const TriangleMesh& mesh, const MeshPlacement& placement);

}  // namespace vantage::io
