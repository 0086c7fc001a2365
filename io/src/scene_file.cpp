// Scene file parsing and writing with yaml-cpp.
#include "vantage/io/scene_file.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "vantage/io/atomic_file.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

class Parser {
 public:
  Parser(std::string file, fs::path dir) : file_(std::move(file)), dir_(std::move(dir)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError("scene file '" + file_ + "': " + (key.empty() ? "" : "key '" + key + "' ") + what);
  }

  void allowOnly(const YAML::Node& map, const std::string& where, const std::set<std::string>& keys) const {
    if (!map.IsMap()) fail(where, "must be a mapping");
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(where, "has a key that is a list or a mapping, expected a name");
      const std::string k = kv.first.Scalar();
      if (keys.count(k) == 0) fail(where.empty() ? k : where + "." + k, "is not a known key");
    }
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(n, v)) fail(key, "must be a number (got '" + n.Scalar() + "')");
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a string");
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, "must be true or false");
    return v;
  }

  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(key, "must be a list of 3 numbers");
    return {number(n[0], key + "[0]"), number(n[1], key + "[1]"), number(n[2], key + "[2]")};
  }

  MeshPlacement placement(const YAML::Node& n, const std::string& key, bool allow_walkable) const {
    if (!n || n.IsNull()) fail(key, "is missing");
    std::set<std::string> keys{"mesh", "scale", "position", "rpy"};
    if (allow_walkable) keys.insert("walkable");
    allowOnly(n, key, keys);
    MeshPlacement p;
    if (!n["mesh"]) fail(key + ".mesh", "is missing");
    const std::string rel = string(n["mesh"], key + ".mesh");
    if (rel.empty()) fail(key + ".mesh", "is empty");
    fs::path path(rel);
    if (path.is_relative()) path = dir_ / path;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      fail(key + ".mesh", "names a mesh file that does not exist: '" + path.string() + "'");
    p.mesh = path.lexically_normal().string();
    if (const auto s = n["scale"]) {
      if (s.IsSequence())
        p.scale = vec3(s, key + ".scale");
      else
        p.scale = Eigen::Vector3d::Constant(number(s, key + ".scale"));
      if ((p.scale.array() <= 0.0).any()) fail(key + ".scale", "must be positive");
    }
    if (const auto s = n["position"]) p.position = vec3(s, key + ".position");
    if (const auto s = n["rpy"]) p.rpy = vec3(s, key + ".rpy");
    if (const auto s = n["walkable"]) p.walkable = boolean(s, key + ".walkable");
    return p;
  }

  SceneDescription parse(const YAML::Node& root) const {
    if (!root || root.IsNull()) fail("", "is empty");
    allowOnly(root, "", {"name", "attribution", "object", "surroundings", "ground", "roi_margin", "start"});
    SceneDescription d;
    d.name = root["name"] ? string(root["name"], "name") : fs::path(file_).stem().string();
    if (d.name.empty()) fail("name", "is empty");
    if (root["attribution"]) d.attribution = string(root["attribution"], "attribution");
    d.object = placement(root["object"], "object", false);
    if (const auto s = root["surroundings"]) {
      if (!s.IsSequence()) fail("surroundings", "must be a list");
      for (std::size_t i = 0; i < s.size(); ++i)
        d.surroundings.push_back(placement(s[i], "surroundings[" + std::to_string(i) + "]", true));
    }
    if (const auto g = root["ground"]) {
      allowOnly(g, "ground", {"height", "mesh", "scale", "position", "rpy"});
      d.ground_height.reset();
      if (g["height"]) d.ground_height = number(g["height"], "ground.height");
      if (g["mesh"]) {
        YAML::Node t;
        for (const char* k : {"mesh", "scale", "position", "rpy"})
          if (g[k]) t[k] = g[k];
        d.terrain = placement(t, "ground", false);
        d.terrain->walkable = true;
      } else if (g["scale"] || g["position"] || g["rpy"]) {
        fail("ground", "has a mesh placement but no 'mesh'");
      }
      if (!d.ground_height && !d.terrain) fail("ground", "needs 'height' (a plane) or 'mesh' (a terrain)");
    }
    if (root["roi_margin"]) {
      d.roi_margin = number(root["roi_margin"], "roi_margin");
      if (d.roi_margin < 0.0) fail("roi_margin", "must not be negative");
    }
    if (!root["start"]) fail("start", "is missing");
    const Eigen::Vector3d s = vec3(root["start"], "start");
    d.start = {s[0], s[1], s[2]};
    return d;
  }

 private:
  std::string file_;
  fs::path dir_;
};

void emitVec(YAML::Emitter& e, const Eigen::Vector3d& v) {
  e << YAML::Flow << YAML::BeginSeq << v[0] << v[1] << v[2] << YAML::EndSeq;
}

std::string relativeTo(const fs::path& dir, const std::string& mesh) {
  const fs::path m = fs::absolute(mesh).lexically_normal();
  const fs::path rel = m.lexically_relative(fs::absolute(dir).lexically_normal());
  if (!rel.empty() && rel.native().rfind("..", 0) != 0) return rel.string();
  return m.string();
}

void emitPlacementBody(YAML::Emitter& e, const fs::path& dir, const MeshPlacement& p) {
  e << YAML::Key << "mesh" << YAML::Value << relativeTo(dir, p.mesh);
  if (p.scale != Eigen::Vector3d::Ones()) {
    e << YAML::Key << "scale" << YAML::Value;
    if (p.scale[0] == p.scale[1] && p.scale[1] == p.scale[2])
      e << p.scale[0];
    else
      emitVec(e, p.scale);
  }
  if (!p.position.isZero(0.0)) {
    e << YAML::Key << "position" << YAML::Value;
    emitVec(e, p.position);
  }
  if (!p.rpy.isZero(0.0)) {
    e << YAML::Key << "rpy" << YAML::Value;
    emitVec(e, p.rpy);
  }
}

}  // namespace

SceneDescription readSceneFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw FileError("cannot open scene file '" + path + "'");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open scene file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError("scene file '" + path + "' is not valid YAML: " + e.msg + " (line " +
                     std::to_string(e.mark.line + 1) + ")");
  }
  const Parser parser(path, fs::path(path).parent_path());
  try {
    return parser.parse(root);
  } catch (const YAML::Exception& e) {
    throw InputError("scene file '" + path + "': " + e.msg);
  }
}

void writeSceneFile(const std::string& path, const SceneDescription& d) {
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  YAML::Emitter e;
  e.SetDoublePrecision(17);  // round-trips every double exactly
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << d.name;
  if (!d.attribution.empty()) e << YAML::Key << "attribution" << YAML::Value << d.attribution;
  e << YAML::Key << "object" << YAML::Value << YAML::BeginMap;
  emitPlacementBody(e, dir, d.object);
  e << YAML::EndMap;
  if (!d.surroundings.empty()) {
    e << YAML::Key << "surroundings" << YAML::Value << YAML::BeginSeq;
    for (const auto& s : d.surroundings) {
      e << YAML::BeginMap;
      emitPlacementBody(e, dir, s);
      if (s.walkable) e << YAML::Key << "walkable" << YAML::Value << true;
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::Key << "ground" << YAML::Value << YAML::BeginMap;
  if (d.ground_height) e << YAML::Key << "height" << YAML::Value << *d.ground_height;
  if (d.terrain) emitPlacementBody(e, dir, *d.terrain);
  e << YAML::EndMap;
  e << YAML::Key << "roi_margin" << YAML::Value << d.roi_margin;
  e << YAML::Key << "start" << YAML::Value;
  emitVec(e, {d.start.x, d.start.y, d.start.yaw});
  e << YAML::EndMap;
  AtomicFile file(path);
  file.stream() << "# Vantage scene file (metres, radians; mesh paths relative to this file)\n" << e.c_str()
                << '\n';
  file.commit();
}

TriangleMesh placeMesh(const TriangleMesh& mesh, const MeshPlacement& p) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(p.rpy[2], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(p.rpy[1], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(p.rpy[0], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices)
    out.vertices.push_back((p.position + r * p.scale.cwiseProduct(v.cast<double>())).cast<float>());
  return out;
}

}  // namespace vantage::io
