// Scene assembly: placing meshes, the ground plane square, the ROI, ground-height queries, export.
#include "vantage/engine/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "procedural_mesh.hpp"
#include "vantage/io/mesh_io.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage {
namespace {
namespace fs = std::filesystem;

bool finitePose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

}  // namespace

Scene::Scene(std::string name, TriangleMesh object, std::vector<ScenePart> surroundings,
             std::optional<double> ground_plane_height, std::optional<TriangleMesh> terrain,
             double roi_margin, Pose2 start, std::string attribution)
    : name_(std::move(name)),
      attribution_(std::move(attribution)),
      object_(std::move(object)),
      surroundings_(std::move(surroundings)),
      plane_(ground_plane_height),
      terrain_(std::move(terrain)),
      roi_margin_(roi_margin),
      start_(start) {
  const std::string where = "scene '" + name_ + "': ";
  if (object_.empty()) throw InputError(where + "the object mesh has no triangles");
  if (!std::isfinite(roi_margin_) || roi_margin_ < 0.0)
    throw InputError(where + "ROI margin must be finite and >= 0");
  if (plane_ && !std::isfinite(*plane_)) throw InputError(where + "ground height must be finite");
  if (!plane_ && (!terrain_ || terrain_->empty()))
    throw InputError(where + "needs a ground plane or a terrain mesh");
  if (!finitePose(start_)) throw InputError(where + "start pose must be finite");
  object_bounds_ = object_.bounds();
  if (!object_bounds_.valid()) throw InputError(where + "the object mesh has non-finite vertices");

  for (const auto& part : surroundings_) environment_.append(part.mesh);
  if (terrain_) environment_.append(*terrain_);
  if (plane_) {
    const Aabb r = roi().inflated(kGroundPlaneReach);
    TriangleMesh plane;
    detail::addPolygon(plane, detail::rectZ(r.min.x(), r.min.y(), r.max.x(), r.max.y(), *plane_));
    environment_.append(plane);
  }
  buildGroundIndex();
  if (!std::isfinite(groundHeight(start_.x, start_.y)))
    throw InputError(where + "there is no ground under the start pose (" + std::to_string(start_.x) + ", " +
                     std::to_string(start_.y) + ")");
}

void Scene::buildGroundIndex() {
  auto& g = ground_;
  auto addMesh = [&g](const TriangleMesh& m) {
    for (const auto& t : m.triangles) {
      Eigen::Matrix3d tri;
      for (int c = 0; c < 3; ++c) tri.col(c) = m.vertices[static_cast<std::size_t>(t[c])].cast<double>();
      const Eigen::Vector2d e1 = tri.col(1).head<2>() - tri.col(0).head<2>();
      const Eigen::Vector2d e2 = tri.col(2).head<2>() - tri.col(0).head<2>();
      if (std::abs(e1.x() * e2.y() - e1.y() * e2.x()) < 1e-12) continue;  // vertical or degenerate
      g.tris.push_back(tri);
    }
  };
  for (const auto& part : surroundings_)
    if (part.walkable) addMesh(part.mesh);
  if (terrain_) addMesh(*terrain_);
  if (g.tris.empty()) return;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& t : g.tris)
    for (int c = 0; c < 3; ++c) {
      lo = lo.cwiseMin(t.col(c).head<2>());
      hi = hi.cwiseMax(t.col(c).head<2>());
    }
  // About 4 triangles a cell on average, at least 0.25 m; bounded so a huge terrain stays small.
  const Eigen::Vector2d ext = (hi - lo).cwiseMax(1e-3);
  g.cell = std::max(0.25, std::sqrt(ext.x() * ext.y() * 4.0 / static_cast<double>(g.tris.size())));
  g.nx = std::min(4096, static_cast<int>(std::ceil(ext.x() / g.cell)) + 1);
  g.ny = std::min(4096, static_cast<int>(std::ceil(ext.y() / g.cell)) + 1);
  g.cell = std::max(ext.x() / (g.nx - 1), ext.y() / (g.ny - 1));
  g.origin = lo;
  auto cellRange = [&g](const Eigen::Matrix3d& t, int& i0, int& i1, int& j0, int& j1) {
    const Eigen::Vector2d a = t.rowwise().minCoeff().head<2>(), b = t.rowwise().maxCoeff().head<2>();
    i0 = std::clamp(static_cast<int>(std::floor((a.x() - g.origin.x()) / g.cell)), 0, g.nx - 1);
    i1 = std::clamp(static_cast<int>(std::floor((b.x() - g.origin.x()) / g.cell)), 0, g.nx - 1);
    j0 = std::clamp(static_cast<int>(std::floor((a.y() - g.origin.y()) / g.cell)), 0, g.ny - 1);
    j1 = std::clamp(static_cast<int>(std::floor((b.y() - g.origin.y()) / g.cell)), 0, g.ny - 1);
  };
  std::vector<int> count(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny) + 1, 0);
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  for (const auto& t : g.tris) {
    cellRange(t, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++count[static_cast<std::size_t>(j * g.nx + i) + 1];
  }
  for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  g.cell_start = count;
  g.cell_tris.assign(static_cast<std::size_t>(count.back()), 0);
  for (std::size_t k = 0; k < g.tris.size(); ++k) {
    cellRange(g.tris[k], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        g.cell_tris[static_cast<std::size_t>(count[static_cast<std::size_t>(j * g.nx + i)]++)] =
            static_cast<int>(k);
  }
}

double Scene::groundHeight(double x, double y) const {
  double best = plane_ ? *plane_ : -std::numeric_limits<double>::infinity();
  const auto& g = ground_;
  if (!g.tris.empty()) {
    const double fi = std::floor((x - g.origin.x()) / g.cell), fj = std::floor((y - g.origin.y()) / g.cell);
    // Points on the far border of the index belong to the last cell.
    const int i = fi == g.nx ? g.nx - 1 : static_cast<int>(fi),
              j = fj == g.ny ? g.ny - 1 : static_cast<int>(fj);
    if (fi >= 0 && fj >= 0 && i < g.nx && j < g.ny) {
      const std::size_t c = static_cast<std::size_t>(j * g.nx + i);
      for (int k = g.cell_start[c]; k < g.cell_start[c + 1]; ++k) {
        const Eigen::Matrix3d& t = g.tris[static_cast<std::size_t>(g.cell_tris[static_cast<std::size_t>(k)])];
        // Barycentric coordinates in the xy-projection, inclusive of edges (tolerance 1e-9).
        const Eigen::Vector2d a = t.col(0).head<2>(), b = t.col(1).head<2>(), cc = t.col(2).head<2>();
        const double det = (b.x() - a.x()) * (cc.y() - a.y()) - (cc.x() - a.x()) * (b.y() - a.y());
        const double u = ((x - a.x()) * (cc.y() - a.y()) - (cc.x() - a.x()) * (y - a.y())) / det;
        const double v = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        const double eps = 1e-9;
        if (u < -eps || v < -eps || u + v > 1.0 + eps) continue;
        best = std::max(best, t(2, 0) + u * (t(2, 1) - t(2, 0)) + v * (t(2, 2) - t(2, 0)));
      }
    }
  }
  return std::isfinite(best) ? best : std::numeric_limits<double>::quiet_NaN();
}

Scene Scene::fromDescription(const io::SceneDescription& d) {
  TriangleMesh object = io::placeMesh(io::readMesh(d.object.mesh), d.object);
  std::vector<ScenePart> parts;
  for (const auto& s : d.surroundings)
    parts.push_back({fs::path(s.mesh).stem().string(), io::placeMesh(io::readMesh(s.mesh), s), s.walkable});
  std::optional<TriangleMesh> terrain;
  if (d.terrain) terrain = io::placeMesh(io::readMesh(d.terrain->mesh), *d.terrain);
  return Scene(d.name, std::move(object), std::move(parts), d.ground_height, std::move(terrain), d.roi_margin,
               d.start, d.attribution);
}

Scene Scene::fromFile(const std::string& path) {
  return fromDescription(io::readSceneFile(path));
}

io::SceneDescription Scene::describe(const std::vector<std::string>& files) const {
  const std::size_t need = 1 + surroundings_.size() + (terrain_ ? 1 : 0);
  if (files.size() != need)
    throw InputError("scene '" + name_ + "': describe() needs " + std::to_string(need) + " mesh file names");
  io::SceneDescription d;
  d.name = name_;
  d.attribution = attribution_;
  d.object.mesh = files[0];
  for (std::size_t i = 0; i < surroundings_.size(); ++i) {
    io::MeshPlacement p;
    p.mesh = files[1 + i];
    p.walkable = surroundings_[i].walkable;
    d.surroundings.push_back(p);
  }
  if (terrain_) {
    d.terrain = io::MeshPlacement{};
    d.terrain->mesh = files.back();
    d.terrain->walkable = true;
  }
  d.ground_height = plane_;
  d.roi_margin = roi_margin_;
  d.start = start_;
  return d;
}

std::vector<std::string> exportScene(const Scene& scene, const std::string& yaml_path) {
  const fs::path yaml(yaml_path);
  const fs::path dir = yaml.parent_path();
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  const std::string stem = yaml.stem().string();
  auto file = [&](const std::string& part) { return (dir / (stem + "_" + part + ".ply")).string(); };
  std::vector<std::string> files{file("object")};
  io::writeMeshPly(files[0], scene.object());
  for (std::size_t i = 0; i < scene.surroundings().size(); ++i) {
    const auto& part = scene.surroundings()[i];
    files.push_back(file(std::to_string(i) + "_" + part.name));
    io::writeMeshPly(files.back(), part.mesh);
  }
  if (scene.terrain()) {
    files.push_back(file("terrain"));
    io::writeMeshPly(files.back(), *scene.terrain());
  }
  io::writeSceneFile(yaml_path, scene.describe(files));
  files.push_back(yaml_path);
  return files;
}

std::string sceneLibraryDirectory() {
  if (const char* env = std::getenv("VANTAGE_SCENES"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  for (const char* dir : {VANTAGE_SOURCE_SCENES_DIR, VANTAGE_INSTALLED_SCENES_DIR})
    if (fs::is_directory(dir, ec)) return dir;
  return VANTAGE_INSTALLED_SCENES_DIR;
}

std::vector<std::string> sceneCollectionNames() {
  std::vector<std::string> names;
  std::error_code ec;
  const fs::path root = sceneLibraryDirectory();
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec)) continue;
    bool has_scene = false;
    for (const auto& f : fs::directory_iterator(it->path(), ec)) has_scene |= f.path().extension() == ".yaml";
    if (has_scene) names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> sceneCollection(const std::string& collection) {
  const auto known = sceneCollectionNames();
  if (std::find(known.begin(), known.end(), collection) == known.end()) {
    std::string list;
    for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown scene collection '" + collection + "' in " + sceneLibraryDirectory() +
                     " (collections: " + (list.empty() ? "none" : list) + ")");
  }
  std::vector<std::string> scenes;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(fs::path(sceneLibraryDirectory()) / collection, ec))
    if (f.path().extension() == ".yaml") scenes.push_back(collection + "/" + f.path().stem().string());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

Scene loadScene(const std::string& name_or_file) {
  const auto names = builtinSceneNames();
  if (std::find(names.begin(), names.end(), name_or_file) != names.end()) return builtinScene(name_or_file);
  const std::string ext = fs::path(name_or_file).extension().string();
  std::error_code ec;
  if (ext == ".yaml" || ext == ".yml" || fs::exists(name_or_file, ec)) return Scene::fromFile(name_or_file);
  // "<collection>/<stem>": a scene of the library.
  if (const auto slash = name_or_file.find('/'); slash != std::string::npos && ext.empty()) {
    const fs::path file = fs::path(sceneLibraryDirectory()) / (name_or_file + ".yaml");
    if (fs::is_regular_file(file, ec)) return Scene::fromFile(file.string());
    const auto scenes = sceneCollection(name_or_file.substr(0, slash));  // throws for an unknown collection
    std::string list;
    for (const auto& n : scenes) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown scene '" + name_or_file + "' (" + list + ")");
  }
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown scene '" + name_or_file + "' (built-in scenes: " + known +
                   "; a collection's scene as collection/name, `vantage scene list`; or a .yaml scene file)");
}

}  // namespace vantage
