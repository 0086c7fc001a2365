// Mesh loading: the Gazebo fixtures at their stated sizes, and one-line errors for bad files.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "test_util.hpp"
#include "vantage/io/mesh_io.hpp"
#include "vantage/io/scene_file.hpp"
#include "vantage/kernels/error.hpp"

using vantage::InputError;
using vantage::TriangleMesh;
using vantage::io::readMesh;
namespace fs = std::filesystem;

namespace {

struct Expected {
  std::size_t triangles;
  Eigen::Vector3d min, max;
  double area;
};

void checkMesh(const TriangleMesh& m, const Expected& e) {
  const auto b = m.bounds();
  INFO("min " << b.min.transpose() << " max " << b.max.transpose() << " area " << m.area());
  CHECK(m.triangles.size() == e.triangles);
  for (int i = 0; i < 3; ++i) {
    CHECK(b.min[i] == Approx(e.min[i]).margin(1.5e-3));
    CHECK(b.max[i] == Approx(e.max[i]).margin(1.5e-3));
  }
  CHECK(m.area() == Approx(e.area).epsilon(2e-3));
}

TriangleMesh scaled(const TriangleMesh& m, double s) {
  vantage::io::MeshPlacement p;
  p.scale = Eigen::Vector3d::Constant(s);
  return vantage::io::placeMesh(m, p);
}

std::string oneLineError(const std::string& path) {
  try {
    (void)readMesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

}  // namespace

TEST_CASE("fixture meshes load at the sizes their PROVENANCE states", "[integration]") {
  const auto dir = vantage::test::dataDir();
  SECTION("SUV (OBJ, x0.06 from model.sdf)") {
    const auto m = readMesh((dir / "car_suv/suv.obj").string());
    CHECK(m.vertices.size() == 817);
    checkMesh(scaled(m, 0.06), {1514, {-1.336, -2.443, -0.008}, {1.268, 2.577, 2.148}, 53.6});
  }
  SECTION("House 1 (Collada, inch units, node matrix, x1.5 from model.sdf)") {
    const auto m = readMesh((dir / "house_1/house_1.dae").string());
    checkMesh(scaled(m, 1.5), {1884, {-8.642, -6.84, 0.0}, {7.848, 6.09, 7.687}, 1067.9});
    // Native size (before the SDF scale) is 10.99 x 8.62 x 5.12 m.
    CHECK(m.bounds().size()[0] == Approx(10.99).margin(0.01));
  }
  SECTION("Water tower (Collada, inch units, node matrix)") {
    const auto m = readMesh((dir / "industrial_water_tower/water_tower.dae").string());
    checkMesh(m, {1564, {-3.12, -3.12, -0.112}, {3.12, 3.12, 23.219}, 314.4});
  }
}

TEST_CASE("PLY mesh writer round-trips exactly", "[unit]") {
  TriangleMesh m;
  m.vertices = {{0.f, 0.f, 0.f}, {1.25f, 0.f, 0.1f}, {0.f, 2.5f, -0.3f}, {1.f, 1.f, 1.f / 3.f}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  const auto path = (vantage::test::scratchDir("mesh_ply") / "m.ply").string();
  vantage::io::writeMeshPly(path, m);
  const auto r = readMesh(path);
  REQUIRE(r.vertices.size() == m.vertices.size());
  REQUIRE(r.triangles.size() == m.triangles.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) CHECK(r.vertices[i] == m.vertices[i]);
  for (std::size_t i = 0; i < m.triangles.size(); ++i) CHECK(r.triangles[i] == m.triangles[i]);
}

TEST_CASE("mesh loaders reject empty, truncated, corrupt and wrong-format files in one line", "[unit]") {
  const auto dir = vantage::test::scratchDir("mesh_errors");
  const auto data = vantage::test::dataDir();
  auto write = [&](const std::string& name, const std::string& bytes) {
    vantage::test::writeFile(dir / name, bytes);
    return (dir / name).string();
  };
  auto truncated = [&](const fs::path& src, const std::string& name, double fraction) {
    const std::string all = vantage::test::readFile(src);
    return write(name, all.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(all.size()))));
  };
  // A valid binary PLY and binary STL to truncate.
  TriangleMesh tri;
  tri.vertices = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {1.f, 1.f, 0.f}};
  tri.triangles = {{0, 1, 2}, {1, 3, 2}};
  vantage::io::writeMeshPly((dir / "ok.ply").string(), tri);
  std::string stl(80, ' ');
  const std::uint32_t n = 2;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tri.triangles) {
    const float normal[3] = {0.f, 0.f, 1.f};
    stl.append(reinterpret_cast<const char*>(normal), 12);
    for (int c = 0; c < 3; ++c)
      stl.append(reinterpret_cast<const char*>(tri.vertices[static_cast<std::size_t>(t[c])].data()), 12);
    stl.append(2, '\0');
  }
  write("ok.stl", stl);

  const std::vector<std::pair<std::string, std::string>> cases = {
      {write("empty.obj", ""), "empty"},
      {write("empty.ply", ""), "empty"},
      {write("empty.stl", ""), "empty"},
      {write("empty.dae", ""), "empty"},
      {truncated(dir / "ok.ply", "trunc.ply", 0.5), "truncated or corrupt PLY header"},
      {truncated(dir / "ok.ply", "trunc_body.ply", 0.9), "trunc_body.ply"},
      {truncated(dir / "ok.stl", "trunc.stl", 0.7), "truncated"},
      {truncated(data / "house_1/house_1.dae", "trunc.dae", 0.5), "trunc.dae"},
      {write("trunc.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n"), "trunc.obj"},
      {write("corrupt.ply", "ply\nformat binary_little_endian 1.0\nelement vertex banana\nend_header\n"),
       "corrupt.ply"},
      {write("corrupt.dae", "<?xml version=\"1.0\"?><COLLADA><library_geometries><geometry><mesh></COLLADA>"),
       "corrupt.dae"},
      {write("corrupt.obj", "v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n"), "corrupt.obj"},
      {write("words.obj", "this is a shopping list\nmilk\n"), "no triangles"},
      {write("png.obj", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)), "not a Wavefront OBJ"},
      {write("text.stl", "hello, this is not a mesh\n"), "STL"},
      {write("obj.ply", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "not a PLY"},
      {write("json.dae", "{\"mesh\": [1, 2, 3]}"), "not a Collada"},
      {write("mesh.xyz", "1 2 3\n"), "unsupported extension"},
      {write("plain.obj.bz2", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "not bzip2 data"},
      {truncated(data.parent_path().parent_path() / "scenes/models/bus/bus.obj.bz2", "trunc.obj.bz2", 0.5),
       "corrupt or truncated bzip2"},
      {write("garbled.dae.bz2", std::string("BZh91AY&SY") + std::string(200, 'x')), "corrupt or truncated bzip2"},
      {write("noformat.bz2", "BZh9"), "corrupt or truncated bzip2"},
  };
  for (const auto& [path, needle] : cases) {
    const std::string what = oneLineError(path);
    INFO(path << " -> " << what);
    CHECK_THAT(what, Catch::Contains(needle));
    CHECK(what.find('\n') == std::string::npos);
    CHECK(what != "<no InputError>");
  }
  CHECK_THROWS_AS(readMesh((dir / "missing.obj").string()), vantage::FileError);
  CHECK(readMesh((dir / "ok.stl").string()).triangles.size() == 2);  // the untruncated STL is fine
}
