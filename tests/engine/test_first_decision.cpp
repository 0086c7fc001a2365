// The first decision of a mission from many start poses: on every built-in scene and on the held-out
// scene files, a robot standing 3–4 m from the object's box, at bearings all round it and facing the
// object, away from it or sideways, must get a goal and a path from its first scan (SPEC §1 steps 4–9).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/engine/scene.hpp"

using vantage::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Nearest point of the object's box to (x, y), in the ground plane.
Eigen::Vector2d nearestOnBox(const vantage::Aabb& box, double x, double y) {
  return {std::clamp(x, box.min.x(), box.max.x()), std::clamp(y, box.min.y(), box.max.y())};
}

/// The point at ground distance `d` from the box along the ray from the box's centre at `bearing`
/// (bisection on the distance, which grows along the ray).
Eigen::Vector2d atDistance(const vantage::Aabb& box, double bearing, double d) {
  const Eigen::Vector2d c = box.center().head<2>(), u(std::cos(bearing), std::sin(bearing));
  double lo = 0.0, hi = 1000.0;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.5 * (lo + hi);
    const Eigen::Vector2d p = c + t * u;
    ((p - nearestOnBox(box, p.x(), p.y())).norm() < d ? lo : hi) = t;
  }
  return c + lo * u;
}

enum class Heading { kFacing, kAway, kLeft, kRight };

/// Facing the nearest point of the box, away from it, or turned a quarter left / right from facing it.
/// Computed with atan2 as a user would, so a robot east of the box facing it (or west of it facing
/// away) has the heading +pi exactly.
double heading(const vantage::Aabb& box, const Eigen::Vector2d& p, Heading h) {
  const Eigen::Vector2d n = nearestOnBox(box, p.x(), p.y());
  const double facing = std::atan2(n.y() - p.y(), n.x() - p.x());
  switch (h) {
    case Heading::kFacing:
      return facing;
    case Heading::kAway:
      return std::atan2(p.y() - n.y(), p.x() - n.x());
    case Heading::kLeft:
      return facing + kPi / 2;
    case Heading::kRight:
      return facing - kPi / 2;
  }
  return facing;
}

/// Eight start poses round the scene's object: bearings every 45° from +x, ground distances of 3, 3.5
/// and 4 m from the object's box in turn, headings facing, away, sideways. The facade's object is the
/// front of a building whose rest stands behind it, so its poses are along the front (3.2–3.4 m out,
/// clear of the step 7 m in front and the kerbs at the ends). The helicopter's poses are on its deck.
std::vector<Pose2> startPoses(const vantage::Scene& scene) {
  const vantage::Aabb box = scene.objectBounds();
  std::array<Heading, 8> headings{Heading::kFacing, Heading::kAway,  Heading::kLeft,   Heading::kFacing,
                                  Heading::kAway,   Heading::kRight, Heading::kFacing, Heading::kAway};
  // Along the facade's front, facing it is +pi/2 and the heading +pi is sideways (pose 4).
  if (scene.name() == "facade") std::swap(headings[2], headings[4]);
  std::vector<Eigen::Vector2d> points;
  if (scene.name() == "facade") {
    for (const double x : {-19.5, -14.0, -7.5, -1.5, 2.5, 8.0, 13.5, 19.5})
      points.emplace_back(x, std::abs(x) > 17.5 ? -5.2 : -6.0);
  } else {
    for (int k = 0; k < 8; ++k) points.push_back(atDistance(box, k * kPi / 4, 3.0 + 0.5 * (k % 3)));
  }
  std::vector<Pose2> poses;
  for (std::size_t k = 0; k < points.size(); ++k)
    poses.push_back({points[k].x(), points[k].y(), heading(box, points[k], headings[k])});
  return poses;
}

struct Settings {
  vantage::MissionOptions mission;
  vantage::LidarOptions lidar;
};

/// The defaults of `vantage simulate`, on all threads.
Settings defaultSettings() {
  Settings s;
  s.mission.threads = 0;
  s.mission.sensor_height = s.lidar.mount_height;
  return s;
}

/// A cheaper first decision (a tenth of the roll's revolutions, 10 candidates, 6° rays, 50 RRT*
/// iterations): the terrain, the standing pose, the RRT's start and the path are handled the same way.
Settings lightSettings() {
  Settings s = defaultSettings();
  s.mission.ig.rays.angular_step_deg = 6.0;
  s.mission.planning.candidates = 10;
  s.mission.planning.path_iterations = 50;
  s.lidar.revolutions = 4;
  return s;
}

/// The built-in scenes but the yard. Decisions over the yard's site-sized ROI (101 × 66 × 44 m) cost
/// more than all the other scenes' together (with the light settings, its two took 13 s where the
/// other sixteen took 9 s; with the defaults, 56 s and 2.4 GB), so the yard's first decisions have a
/// test of their own, labelled slow.
std::vector<std::string> missionScenes() {
  std::vector<std::string> names;
  for (const auto& name : vantage::builtinSceneNames())
    if (name != "yard") names.push_back(name);
  return names;
}

/// Runs the first scan and decision at the start poses `which` (indices into startPoses()) of each
/// scene (a built-in scene's name or a scene file); checks each.
void checkFirstDecisions(const std::vector<std::string>& scenes, const std::vector<std::size_t>& which,
                         const Settings& options) {
  for (const auto& name : scenes) {
    const vantage::Scene scene = vantage::loadScene(name);
    const vantage::LidarSimulator lidar(scene, options.lidar, options.mission.threads);
    const auto all = startPoses(scene);
    REQUIRE(all.size() == 8);
    int with_pi = 0;
    for (const std::size_t k : which) {
      const Pose2 pose = all.at(k);
      INFO(name << " start " << pose.x << ", " << pose.y << ", yaw " << pose.yaw);
      // Standing on open ground (or on the deck), 3–4 m from the object's box.
      const double ground = scene.groundHeight(pose.x, pose.y);
      REQUIRE(std::isfinite(ground));
      const auto n = nearestOnBox(scene.objectBounds(), pose.x, pose.y);
      const double d = std::hypot(pose.x - n.x(), pose.y - n.y());
      CHECK(d >= 3.0 - 1e-6);
      CHECK(d <= 4.0 + 1e-6);
      with_pi += pose.yaw == kPi ? 1 : 0;

      vantage::Mission mission(options.mission, scene.roi());
      const vantage::Sweep sweep = lidar.simulate(pose, options.mission.seed, 0);
      const vantage::MissionStep step = mission.addScan(sweep, pose);
      CHECK(vantage::outcomeName(step.outcome) == "goal");
      CHECK(step.record.decided);
      CHECK(step.record.candidates > 0);
      CHECK(step.candidates.size() == step.record.candidates);
      CHECK(step.path.size() >= 2);
      if (step.path.empty()) continue;
      CHECK(std::hypot(step.path.front().x - pose.x, step.path.front().y - pose.y) <= 1e-9);
      CHECK(step.path.back().x == step.goal.x);
      CHECK(step.path.back().y == step.goal.y);
      CHECK(step.record.path_length > 0.0);
    }
    CHECK(with_pi >= 1);  // a start heading of exactly +pi is among them
  }
}

}  // namespace

TEST_CASE("every built-in scene plans its first decision from eight start poses round the object",
          "[integration][slow]") {
  checkFirstDecisions(missionScenes(), {0, 1, 2, 3, 4, 5, 6, 7}, defaultSettings());
}

TEST_CASE("every built-in scene plans its first decision at a heading of +pi (light settings)",
          "[integration]") {
  // Poses 0 and 4: east of the object facing it and west of it facing away (on the facade, pose 4 is
  // sideways along the front), so every scene has a start heading of exactly +pi among them.
  checkFirstDecisions(missionScenes(), {0, 4}, lightSettings());
}

TEST_CASE("the held-out scene files plan their first decision from eight start poses (light settings)",
          "[integration]") {
  // Objects no default was chosen on (scenes/held_out/): a process skid, and a pipe rack longer than
  // the elevation window.
  const auto dir = vantage::test::dataDir().parent_path().parent_path() / "scenes" / "held_out";
  checkFirstDecisions({(dir / "process_skid.yaml").string(), (dir / "pipe_rack.yaml").string()},
                      {0, 1, 2, 3, 4, 5, 6, 7}, lightSettings());
}

TEST_CASE("the yard plans its first decision east and west of the site with default settings",
          "[integration][slow]") {
  checkFirstDecisions({"yard"}, {0, 4}, defaultSettings());
}

TEST_CASE("every corpus scene plans its first decision east and west of the object (light settings)",
          "[integration]") {
  // The twelve real objects of scenes/corpus/, loaded by name from the scene library.
  const auto corpus = vantage::sceneCollection("corpus");
  REQUIRE(corpus.size() == 12);
  checkFirstDecisions(corpus, {0, 4}, lightSettings());
}
