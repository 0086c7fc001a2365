// Scenes: scene-file parsing and its errors, built-in scene sanity, ground heights, export round trip.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "test_util.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/io/mesh_io.hpp"
#include "vantage/io/scene_file.hpp"
#include "vantage/kernels/error.hpp"

using vantage::Scene;
namespace fs = std::filesystem;

namespace {

std::string inputError(const std::function<void()>& f) {
  try {
    f();
  } catch (const vantage::InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

/// Triangle corners by position (independent of how vertices are shared).
std::vector<Eigen::Vector3f> corners(const vantage::TriangleMesh& m) {
  std::vector<Eigen::Vector3f> c;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) c.push_back(m.vertices[static_cast<std::size_t>(t[k])]);
  return c;
}

fs::path fixtureSceneDir(const std::string& name) {
  const auto dir = vantage::test::scratchDir(name);
  fs::copy_file(vantage::test::dataDir() / "car_suv/suv.obj", dir / "suv.obj");
  return dir;
}

}  // namespace

TEST_CASE("a scene file places the SUV fixture as Gazebo does", "[integration]") {
  const auto dir = fixtureSceneDir("scene_suv");
  vantage::test::writeFile(dir / "suv.yaml",
                           "name: my_suv\n"
                           "object:\n  mesh: suv.obj\n  scale: 0.06          # model.sdf <scale>\n"
                           "  position: [10, 0, 0.5]\n  rpy: [0, 0, -1.5707963267948966]\n"
                           "roi_margin: 0.5\nstart: [4, 0, 0]\n");
  const Scene s = Scene::fromFile((dir / "suv.yaml").string());
  CHECK(s.name() == "my_suv");
  const auto b = s.objectBounds();
  // Yaw -90°: (x, y) -> (y, -x); PROVENANCE bbox x [-1.336, 1.268], y [-2.443, 2.577], z [-0.008, 2.148].
  CHECK(b.min.x() == Approx(10.0 - 2.443).margin(2e-3));
  CHECK(b.max.x() == Approx(10.0 + 2.577).margin(2e-3));
  CHECK(b.min.y() == Approx(-1.268).margin(2e-3));
  CHECK(b.max.y() == Approx(1.336).margin(2e-3));
  CHECK(b.min.z() == Approx(0.5 - 0.008).margin(2e-3));
  CHECK(s.roi().min.x() == Approx(b.min.x() - 0.5));
  CHECK(s.roi().max.z() == Approx(b.max.z() + 0.5));
  CHECK(s.groundHeight(4.0, 0.0) == 0.0);  // default ground: plane at 0
  CHECK(s.startPose().x == 4.0);
}

TEST_CASE("scene file errors are one line naming the key or file", "[unit]") {
  const auto dir = fixtureSceneDir("scene_errors");
  auto check = [&](const std::string& text, const std::string& needle) {
    vantage::test::writeFile(dir / "s.yaml", text);
    const std::string what = inputError([&] { (void)vantage::io::readSceneFile((dir / "s.yaml").string()); });
    INFO(text << " -> " << what);
    CHECK_THAT(what, Catch::Contains(needle));
    CHECK_THAT(what, Catch::Contains("s.yaml"));
    CHECK(what.find('\n') == std::string::npos);
  };
  check("", "is empty");
  check("start: [0, 0, 0]\n", "key 'object' is missing");
  check("object: {mesh: suv.obj}\n", "key 'start' is missing");
  check("object: {mesh: nope.obj}\nstart: [0, 0, 0]\n", "object.mesh");
  check("object: {mesh: suv.obj, scale: big}\nstart: [0, 0, 0]\n", "object.scale");
  check("object: {mesh: suv.obj, scale: -1}\nstart: [0, 0, 0]\n", "must be positive");
  check("object: {mesh: suv.obj, position: [1, 2]}\nstart: [0, 0, 0]\n", "object.position");
  check("object: {mesh: suv.obj}\nstart: [0, 0]\n", "key 'start'");
  check("object: {mesh: suv.obj}\nstart: [0, 0, .nan]\n", "finite");
  check("object: {mesh: suv.obj}\nroi_margin: -1\nstart: [0, 0, 0]\n", "roi_margin");
  check("object: {mesh: suv.obj}\nground: {}\nstart: [0, 0, 0]\n", "ground");
  check("object: {mesh: suv.obj}\nsurroundings: {mesh: suv.obj}\nstart: [0, 0, 0]\n", "surroundings");
  check("object: {mesh: suv.obj}\nsurroundings:\n  - {mesh: suv.obj, walkable: maybe}\nstart: [0, 0, 0]\n",
        "surroundings[0].walkable");
  check("object: {mesh: suv.obj}\nstart: [0, 0, 0]\ncolour: red\n", "'colour' is not a known key");
  check("object: {mesh: suv.obj\nstart: [0, 0, 0]\n", "not valid YAML");
  CHECK_THROWS_AS(vantage::io::readSceneFile((dir / "missing.yaml").string()), vantage::FileError);
  // A mesh that exists but is broken: the mesh loader's error names the file.
  vantage::test::writeFile(dir / "bad.obj", "");
  vantage::test::writeFile(dir / "s.yaml", "object: {mesh: bad.obj}\nstart: [0, 0, 0]\n");
  CHECK_THAT(inputError([&] { (void)Scene::fromFile((dir / "s.yaml").string()); }),
             Catch::Contains("bad.obj"));
  // No ground under the start pose.
  vantage::test::writeFile(
      dir / "s.yaml", "object: {mesh: suv.obj, scale: 0.06}\nground: {mesh: suv.obj}\nstart: [500, 0, 0]\n");
  CHECK_THAT(inputError([&] { (void)Scene::fromFile((dir / "s.yaml").string()); }),
             Catch::Contains("no ground under"));
  CHECK_THAT(inputError([] { (void)vantage::loadScene("atlantis"); }), Catch::Contains("helicopter"));
}

TEST_CASE("built-in scenes have the paper's sizes and a free, flat start", "[integration]") {
  struct Want {
    const char* name;
    Eigen::Vector3d size;
    double tol;
  };
  for (const Want& w :
       {Want{"car", {4.5, 1.8, 1.5}, 1e-6}, Want{"house", {10.6, 9.1, 5.7}, 1e-5},
        Want{"facade", {35.0, 2.95, 4.0}, 1e-5}, Want{"helicopter", {8.0, 3.0, 3.0}, 1e-5},
        Want{"suv", {5.020, 2.604, 2.157}, 2e-3}, Want{"house1", {16.49, 12.931, 7.687}, 2e-3},
        Want{"water_tower", {6.239, 6.239, 23.33}, 2e-3}, Want{"hall", {36.7, 18.8, 14.0}, 1e-5}}) {
    INFO(w.name);
    const Scene s = vantage::builtinScene(w.name);
    CHECK(s.name() == w.name);
    const auto size = s.objectBounds().size();
    for (int i = 0; i < 3; ++i) CHECK(size[i] == Approx(w.size[i]).margin(w.tol));
    CHECK(s.roi().size().x() == Approx(size.x() + 2.0));  // default margin 1 m
    // The start pose stands on flat ground outside the object's box, with a robot-sized clearance.
    const auto st = s.startPose();
    const double g = s.groundHeight(st.x, st.y);
    REQUIRE(std::isfinite(g));
    for (double dx : {-0.45, 0.0, 0.45})
      for (double dy : {-0.45, 0.0, 0.45})
        CHECK(s.groundHeight(st.x + dx, st.y + dy) == Approx(g).margin(1e-6));
    const auto ob = s.objectBounds().inflated(0.45);
    CHECK_FALSE((st.x > ob.min.x() && st.x < ob.max.x() && st.y > ob.min.y() && st.y < ob.max.y()));
    // The walkable ground reaches round the object's box at the start's height (1 m beyond it).
    const auto r = s.objectBounds().inflated(1.0);
    for (double x : {r.min.x(), r.max.x()})
      for (double y : {r.min.y(), r.max.y()}) CHECK(s.groundHeight(x, y) == Approx(g).margin(1e-6));
  }
}

TEST_CASE("built-in scenes are deterministic", "[determinism]") {
  for (const auto& name : vantage::builtinSceneNames()) {
    INFO(name);
    const Scene a = vantage::builtinScene(name), b = vantage::builtinScene(name);
    CHECK(a.object().vertices == b.object().vertices);
    CHECK(a.object().triangles == b.object().triangles);
    CHECK(a.environment().vertices == b.environment().vertices);
    CHECK(a.environment().triangles == b.environment().triangles);
  }
}

TEST_CASE("hall: larger than the elevation window, a free ring round it, nothing under the ground",
          "[unit]") {
  const Scene s = vantage::builtinScene("hall");
  // The building's walls span 33 x 17 m; balcony, canopy, stair and pilasters stand out of them.
  const auto b = s.objectBounds();
  CHECK(b.min.x() == Approx(-17.7));  // balcony
  CHECK(b.max.x() == Approx(19.0));   // loading-dock canopy
  CHECK(b.min.y() == Approx(-8.75));  // pilasters
  CHECK(b.max.y() == Approx(10.05));  // staircase landing
  CHECK(b.min.z() == 0.0);
  CHECK(b.max.z() == Approx(14.0));  // tower
  CHECK(s.roiMargin() == 1.0);
  // Several times the robot-centred 12 m elevation window.
  CHECK(b.size().x() > 3.0 * 12.0);
  CHECK(b.size().y() > 1.5 * 12.0);
  // The same triangles as when the scene was made (a change to the geometry must be deliberate).
  CHECK(s.object().triangles.size() == 2346);
  REQUIRE(s.surroundings().size() == 3);
  CHECK(s.surroundings()[0].name == "roof");
  CHECK_FALSE(s.surroundings()[0].walkable);
  CHECK(s.surroundings()[2].name == "kerbs");
  CHECK(s.surroundings()[2].walkable);
  // Nothing below the ground at z = 0.
  for (const auto* m : {&s.object(), &s.environment()})
    for (const auto& v : m->vertices) REQUIRE(v.z() >= 0.0f);
  // Distance in the plan from a box to the walls' footprint [-16.5, 16.5] x [-8.5, 8.5].
  auto distance = [](double x0, double y0, double x1, double y1) {
    const double dx = std::max({0.0, x0 - 16.5, -16.5 - x1}), dy = std::max({0.0, y0 - 8.5, -8.5 - y1});
    return std::hypot(dx, dy);
  };
  auto triangleBox = [](const vantage::TriangleMesh& m, const Eigen::Vector3i& t) {
    Eigen::Vector3f lo = m.vertices[static_cast<std::size_t>(t[0])], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(m.vertices[static_cast<std::size_t>(t[k])]);
      hi = hi.cwiseMax(m.vertices[static_cast<std::size_t>(t[k])]);
    }
    return std::pair{lo, hi};
  };
  // The object stays within 3 m of the walls, the surroundings beyond 8 m (but the roof, on them).
  for (const auto& t : s.object().triangles) {
    const auto [lo, hi] = triangleBox(s.object(), t);
    REQUIRE(distance(lo.x(), lo.y(), hi.x(), hi.y()) <= 2.5 + 1e-6);
  }
  for (std::size_t p = 1; p < s.surroundings().size(); ++p) {
    INFO(s.surroundings()[p].name);
    const auto& m = s.surroundings()[p].mesh;
    for (const auto& t : m.triangles) {
      const auto [lo, hi] = triangleBox(m, t);
      REQUIRE(distance(lo.x(), lo.y(), hi.x(), hi.y()) > 8.0);
    }
  }
  for (const auto& t : s.surroundings()[0].mesh.triangles) {
    const auto [lo, hi] = triangleBox(s.surroundings()[0].mesh, t);
    REQUIRE(distance(lo.x(), lo.y(), hi.x(), hi.y()) == 0.0);
    REQUIRE(lo.z() >= 5.0f);  // the canopy's top, the deck, parapet and tower
  }
  // So the ring 3-8 m round the walls is flat ground at 0, all the way round: along the sides and round
  // the corners.
  for (double d : {3.0, 5.5, 8.0}) {
    for (double x = -16.5; x <= 16.5; x += 0.25)
      for (double y : {-8.5 - d, 8.5 + d}) REQUIRE(s.groundHeight(x, y) == 0.0);
    for (double y = -8.5; y <= 8.5; y += 0.25)
      for (double x : {-16.5 - d, 16.5 + d}) REQUIRE(s.groundHeight(x, y) == 0.0);
    for (int i = 0; i < 90; ++i) {
      const double a = 0.5 * 3.14159265358979323846 * i / 89.0;
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0})
          REQUIRE(s.groundHeight(sx * (16.5 + d * std::cos(a)), sy * (8.5 + d * std::sin(a))) == 0.0);
    }
  }
  // The kerbs are walkable steps; the start is a few metres off the south-west corner, in the ring,
  // facing east along the south side.
  CHECK(s.groundHeight(27.1, 0.0) == Approx(0.12));
  const auto st = s.startPose();
  CHECK(distance(st.x, st.y, st.x, st.y) == Approx(std::hypot(4.0, 4.0)));
  CHECK(st.x < -16.5);
  CHECK(st.y < -8.5);
  CHECK(st.yaw == 0.0);
}

TEST_CASE("yard: a plant-sized site on uneven ground, lanes free, nothing of the object under it",
          "[unit]") {
  const Scene s = vantage::builtinScene("yard");
  // About 100 x 65 m in plan, 40 m high: the rack's pipes end at x = +-49.5, the tank farm's ladders
  // reach y = 32.47, the south shed's slab is at y = -31.8 and the shed starts at -31.5.
  const auto b = s.objectBounds();
  CHECK(b.min.x() == Approx(-49.5));
  CHECK(b.max.x() == Approx(49.5));
  CHECK(b.min.y() == Approx(-31.5));
  CHECK(b.max.y() == Approx(32.47));
  CHECK(b.size().x() > 95.0);
  CHECK(b.size().x() < 105.0);
  CHECK(b.size().y() > 60.0);
  CHECK(b.size().y() < 70.0);
  // The tallest column's ladder: 40 m above its footing, which stands 0.15–0.5 m above the relief.
  const double column_ground = s.groundHeight(-8.0, 25.0);
  CHECK(b.max.z() - column_ground > 40.1);
  CHECK(b.max.z() - column_ground < 40.5);
  CHECK(s.roiMargin() == 1.0);
  // The same triangles as when the scene was made (a change to the geometry must be deliberate), and
  // a count a LiDAR's BVH builds in milliseconds.
  CHECK(s.object().triangles.size() == 13228);
  CHECK(s.environment().triangles.size() == 52178);
  REQUIRE(s.surroundings().size() == 3);
  CHECK(s.surroundings()[0].name == "roofs");
  CHECK(s.surroundings()[1].name == "footings");
  CHECK(s.surroundings()[2].name == "vehicles");
  for (const auto& p : s.surroundings()) CHECK_FALSE(p.walkable);

  // Uneven ground: a relief between 0 and 1.2 m, fading to the plane at z = 0, no slope steeper than
  // 12 degrees; the walkable surface is the terrain everywhere on it.
  REQUIRE(s.terrain().has_value());
  REQUIRE(s.groundPlaneHeight() == std::optional<double>(0.0));
  const auto& terrain = *s.terrain();
  float lowest = 1e9f, highest = -1e9f;
  double steepest = 0.0;
  for (const auto& t : terrain.triangles) {
    const Eigen::Vector3f a = terrain.vertices[static_cast<std::size_t>(t[0])],
                          bb = terrain.vertices[static_cast<std::size_t>(t[1])],
                          c = terrain.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3f n = (bb - a).cross(c - a).normalized();
    REQUIRE(n.z() > 0.0f);  // facing up
    steepest = std::max(steepest, std::acos(static_cast<double>(n.z())));
    for (const auto& v : {a, bb, c}) {
      lowest = std::min(lowest, v.z());
      highest = std::max(highest, v.z());
    }
  }
  CHECK(lowest >= 0.0f);
  CHECK(highest <= 1.2f);
  CHECK(highest - lowest > 0.9f);  // uneven, not flat
  CHECK(steepest < 12.0 * 3.14159265358979323846 / 180.0);
  CHECK(s.groundHeight(0.0, 0.0) > 0.0);
  CHECK(s.groundHeight(200.0, 0.0) == 0.0);  // beyond the terrain, the plane
  // The ground inside the ROI lies above its floor, so the map holds all of it.
  for (double x = -50.0; x <= 50.0; x += 0.5)
    for (double y = -32.0; y <= 33.0; y += 0.5) REQUIRE(s.groundHeight(x, y) >= s.roi().min.z());

  // No face of the object lies under the ground: every vertex is on or above the terrain (the
  // footings, surroundings, reach below it).
  for (const auto& v : s.object().vertices)
    REQUIRE(static_cast<double>(v.z()) >= s.groundHeight(v.x(), v.y()) - 1e-4);

  // The lanes (the spine |y| <= 2.5 and the cross lanes |x -+ 17| <= 2.5, from the perimeter across the
  // site) are free of everything but the ground up to 4 m above its highest point: only the rack and
  // the pipe bridge cross them, overhead.
  struct Lane {
    double x0, y0, x1, y1;
  };
  const std::vector<Lane> lanes{{-58.0, -2.5, 58.0, 2.5}, {-19.5, -40.0, -14.5, 40.0}, {14.5, -40.0, 19.5, 40.0}};
  auto checkFree = [&](const vantage::TriangleMesh& m, const char* what) {
    INFO(what);
    std::size_t overhead = 0;
    for (const auto& t : m.triangles) {
      Eigen::Vector3f lo = m.vertices[static_cast<std::size_t>(t[0])], hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(m.vertices[static_cast<std::size_t>(t[k])]);
        hi = hi.cwiseMax(m.vertices[static_cast<std::size_t>(t[k])]);
      }
      for (const Lane& l : lanes) {
        if (hi.x() <= l.x0 || lo.x() >= l.x1 || hi.y() <= l.y0 || lo.y() >= l.y1) continue;
        INFO("triangle " << lo.transpose() << " .. " << hi.transpose());
        REQUIRE(lo.z() >= highest + 4.0f);
        ++overhead;
      }
    }
    return overhead;
  };
  CHECK(checkFree(s.object(), "object") > 0);  // the rack and the bridge
  for (const auto& p : s.surroundings()) CHECK(checkFree(p.mesh, p.name.c_str()) == 0);

  // The start stands on the relief 4 m off the south-west corner of the object's box, facing east,
  // with nothing but the ground within 3 m.
  const auto st = s.startPose();
  CHECK(st.x == Approx(b.min.x() - 4.0));
  CHECK(st.y == Approx(b.min.y() - 4.5));
  CHECK(st.yaw == 0.0);
  CHECK(s.groundHeight(st.x, st.y) > 0.0);
  for (const auto* m : {&s.object(), &s.surroundings()[1].mesh, &s.surroundings()[2].mesh})
    for (const auto& v : m->vertices) REQUIRE(std::hypot(v.x() - st.x, v.y() - st.y) > 3.0);
}

TEST_CASE("helicopter deck: stairwells and edges are drops, the ramp climbs", "[unit]") {
  const Scene s = vantage::builtinScene("helicopter");
  CHECK(s.groundHeight(0.0, -5.0) == Approx(1.2));  // on the deck
  CHECK(s.groundHeight(-8.5, 5.5) == Approx(0.0));  // in a stairwell opening
  CHECK(s.groundHeight(8.5, -5.5) == Approx(0.0));
  CHECK(s.groundHeight(0.0, -9.5) == Approx(0.0));   // off the south (open) edge
  CHECK(s.groundHeight(-15.0, 0.0) == Approx(0.6));  // half way up the ramp
  CHECK(s.groundHeight(-15.0, 2.0) == Approx(0.0));  // beside the ramp: the ground
  const Scene f = vantage::builtinScene("facade");
  CHECK(f.groundHeight(0.0, -5.0) == Approx(0.0));
  CHECK(f.groundHeight(0.0, -8.0) == Approx(-0.15));  // below the step
  CHECK(f.groundHeight(-21.1, 0.0) == Approx(0.12));  // on a kerb
  CHECK(std::isnan(f.groundHeight(100.0, 0.0)));      // off the terrain, no plane
}

TEST_CASE("scene export writes a scene file that loads back the same world", "[integration]") {
  const auto dir = vantage::test::scratchDir("scene_export");
  for (const std::string name : {"helicopter", "facade"}) {
    const Scene a = vantage::builtinScene(name);
    const auto files = vantage::exportScene(a, (dir / (name + ".yaml")).string());
    CHECK(files.size() == 2 + a.surroundings().size() + (a.terrain() ? 1 : 0));
    const Scene b = Scene::fromFile((dir / (name + ".yaml")).string());
    CHECK(b.name() == a.name());
    CHECK(corners(b.object()) == corners(a.object()));
    CHECK(corners(b.environment()) == corners(a.environment()));
    CHECK(b.roi().min == a.roi().min);
    CHECK(b.startPose().yaw == a.startPose().yaw);
    CHECK(b.groundHeight(-15.0, 0.0) == a.groundHeight(-15.0, 0.0));
  }
}

TEST_CASE("vantage scene info and export", "[integration]") {
  auto r = vantage::test::runCli("scene info helicopter", "scene-info");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("\"name\": \"helicopter\""));
  CHECK_THAT(r.out, Catch::Contains("\"roi\""));
  CHECK_THAT(r.out, Catch::Contains("\"object\": 98"));  // the skirt has no top cap
  const auto dir = vantage::test::scratchDir("scene_cli");
  r = vantage::test::runCli("scene export suv --out " + (dir / "suv.yaml").string(), "scene-export");
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "suv_object.ply"));
  r = vantage::test::runCli("scene info " + (dir / "suv.yaml").string(), "scene-info-file");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("\"object\": 1514"));
  CHECK_THAT(r.out, Catch::Contains("CC-BY-3.0"));
  r = vantage::test::runCli("scene info nowhere", "scene-info-bad");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("vantage: error: unknown scene 'nowhere'"));
}
