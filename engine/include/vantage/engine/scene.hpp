// The simulated world (SPEC §1, §4): the object of interest (whose surface is the coverage ground
// truth), its surroundings, the ground, the region of interest and the robot's start pose, with
// every mesh loaded, placed in the map frame and merged. Built from a scene file or built in.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vantage/io/scene_file.hpp"
#include "vantage/kernels/geometry.hpp"

namespace vantage {

/// One piece of the surroundings, in the map frame.
struct ScenePart {
  std::string name;  ///< for export ("deck", "kerbs", the mesh file's stem …)
  TriangleMesh mesh;
  bool walkable = false;  ///< the robot may stand on its upward faces (a deck, a ramp, a kerb)
};

/// A simulated world. The LiDAR sees object() and environment(); groundHeight() places the robot.
///
/// The ROI is the object's bounding box inflated by the margin (SPEC §1 step 3, default 1.0 m). A
/// ground plane, when present, is part of environment() as a square reaching kGroundPlaneReach
/// beyond the ROI on every side.
/// \note Threading guarantees: immutable after construction; all const members may be called
/// concurrently.
class Scene {
 public:
  /// How far the ground plane reaches beyond the ROI, m: twice the VLP-16's 100 m range, so every
  /// downward beam of a scan taken inside the ROI lands on it.
  static constexpr double kGroundPlaneReach = 200.0;

  /// Assembles a world from meshes already in the map frame. A terrain is walkable. Throws
  /// vantage::InputError for an empty object mesh, no ground at all, a negative or non-finite margin,
  /// a non-finite start pose or a start pose with no ground under it.
  Scene(std::string name, TriangleMesh object, std::vector<ScenePart> surroundings,
        std::optional<double> ground_plane_height, std::optional<TriangleMesh> terrain, double roi_margin,
        Pose2 start, std::string attribution = {});

  /// Loads the meshes a description names and places them. Errors as io::readMesh() and the constructor.
  [[nodiscard]] static Scene fromDescription(const io::SceneDescription& description);
  /// Reads a scene file (io::readSceneFile()) and loads it.
  [[nodiscard]] static Scene fromFile(const std::string& path);

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::string& attribution() const noexcept { return attribution_; }
  /// The object of interest: the coverage ground truth (SPEC §4).
  [[nodiscard]] const TriangleMesh& object() const noexcept { return object_; }
  [[nodiscard]] const std::vector<ScenePart>& surroundings() const noexcept { return surroundings_; }
  [[nodiscard]] const std::optional<TriangleMesh>& terrain() const noexcept { return terrain_; }
  [[nodiscard]] std::optional<double> groundPlaneHeight() const noexcept { return plane_; }
  /// Everything but the object: surroundings, terrain and the ground plane square, merged.
  [[nodiscard]] const TriangleMesh& environment() const noexcept { return environment_; }
  [[nodiscard]] Aabb objectBounds() const noexcept { return object_bounds_; }
  /// Object bounding box + roiMargin() on every side.
  [[nodiscard]] Aabb roi() const noexcept { return object_bounds_.inflated(roi_margin_); }
  [[nodiscard]] double roiMargin() const noexcept { return roi_margin_; }
  [[nodiscard]] Pose2 startPose() const noexcept { return start_; }

  /// Height of the surface the robot stands on at (x, y): the highest walkable surface (terrain,
  /// walkable surroundings such as a deck, a ramp or a kerb) or the ground plane, whichever is
  /// higher; NaN where there is none (off the terrain with no plane). Vertical faces are ignored; a
  /// point on an edge shared by two faces gets the higher one.
  [[nodiscard]] double groundHeight(double x, double y) const;

  /// The scene as a description whose meshes are the given files (object first, then one per
  /// surrounding part, then the terrain), all placed with the identity transform; see exportScene().
  [[nodiscard]] io::SceneDescription describe(const std::vector<std::string>& mesh_files) const;

 private:
  struct GroundIndex {
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double cell = 1.0;
    int nx = 0, ny = 0;
    std::vector<int> cell_start;        ///< CSR offsets, nx*ny + 1
    std::vector<int> cell_tris;         ///< triangle indices into tris
    std::vector<Eigen::Matrix3d> tris;  ///< columns are the vertices
  };
  void buildGroundIndex();

  std::string name_;
  std::string attribution_;
  TriangleMesh object_;
  std::vector<ScenePart> surroundings_;
  std::optional<double> plane_;
  std::optional<TriangleMesh> terrain_;
  double roi_margin_ = 1.0;
  Pose2 start_;
  TriangleMesh environment_;
  Aabb object_bounds_;
  GroundIndex ground_;
};

/// Names of the built-in scenes: "car", "house", "facade", "helicopter" (procedural, modelled on
/// the paper's test sites), "suv", "house1", "water_tower" (the Gazebo models shipped inside the
/// library), "hall" (procedural, an industrial building several times the elevation window) and
/// "yard" (procedural, a 99 × 64 m plant with structures up to 40 m on uneven ground, placing copies of
/// the other meshes: the scale benchmarks' site).
[[nodiscard]] std::vector<std::string> builtinSceneNames();

/// Builds a built-in scene; deterministic (the same triangles every call). Throws
/// vantage::InputError for an unknown name (the message lists the known ones).
[[nodiscard]] Scene builtinScene(const std::string& name);

/// The directory of the scene collections: $VANTAGE_SCENES when set, else the source tree's
/// scenes/ (a build tree's program), else the installed share/vantage/scenes. Each collection is a
/// subdirectory of scene files: "corpus" (twelve real Gazebo models, each alone on flat ground) and
/// "held_out" (procedural objects no default was chosen on).
[[nodiscard]] std::string sceneLibraryDirectory();

/// The names of the scene collections in sceneLibraryDirectory() ("corpus", "held_out"), sorted;
/// none when the directory is missing.
[[nodiscard]] std::vector<std::string> sceneCollectionNames();

/// The scenes of a collection as "<collection>/<stem>" (loadScene() takes them), sorted by name.
/// Throws vantage::InputError for a collection that does not exist (the message lists those that do).
[[nodiscard]] std::vector<std::string> sceneCollection(const std::string& collection);

/// A built-in scene by name, a collection's scene by "<collection>/<stem>" (sceneCollection()), or
/// else a scene file by path (anything ending in .yaml/.yml or naming an existing file). Throws
/// vantage::InputError naming the known scenes when it is none of these.
[[nodiscard]] Scene loadScene(const std::string& name_or_file);

/// Writes `scene` as a scene file at yaml_path with its meshes as binary PLY files beside it
/// (<stem>_object.ply, <stem>_<part>.ply, <stem>_terrain.ply), in map-frame metres. Returns the
/// files written. Throws vantage::FileError when they cannot be written.
std::vector<std::string> exportScene(const Scene& scene, const std::string& yaml_path);

}  // namespace vantage
