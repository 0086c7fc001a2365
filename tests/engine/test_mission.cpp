// The mission loop end to end (SPEC §1, §4, §5): a short simulated mission on the car scene raises
// coverage and ends by itself; the same seed gives the same scans, paths and map for any thread
// count and for missions run one after the other in one process; configuration files; bad input.
#include <octomap/OcTree.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/simulation.hpp"
#include "vantage/engine/terrain_occlusion.hpp"
#include "vantage/kernels/error.hpp"

using vantage::MissionConfig;
using vantage::MissionResult;
using vantage::Pose2;
using vantage::ScanRecord;

namespace {

/// A cheaper mission than the defaults (3° rays, 40 candidates, a coarser LiDAR roll) so a test runs
/// in seconds; the loop, costs and decision rules are the same.
MissionConfig smallConfig(int max_scans, int threads) {
  MissionConfig c;
  c.mission.max_scans = max_scans;
  c.mission.threads = threads;
  c.mission.seed = 11;
  c.mission.ig.rays.angular_step_deg = 3.0;
  c.mission.planning.candidates = 40;
  c.mission.planning.path_iterations = 200;
  c.lidar.revolutions = 10;
  c.lidar.firings_per_revolution = 900;
  return c;
}

MissionResult runCar(const MissionConfig& c, std::string* map_bytes = nullptr) {
  const vantage::Scene car = vantage::builtinScene("car");
  vantage::SimulatedMission sim(car, c.mission, c.lidar);
  MissionResult r = sim.run();
  if (map_bytes) {
    const auto dir = vantage::test::scratchDir("mission-map-" + std::to_string(c.mission.threads));
    sim.mission().map().save((dir / "map.ot").string());
    *map_bytes = vantage::test::readFile(dir / "map.ot");
  }
  return r;
}

/// Everything of a scan record but the measured times.
std::string describe(const ScanRecord& s) {
  std::ostringstream o;
  o.precision(17);
  o << s.index << ' ' << s.pose.x << ' ' << s.pose.y << ' ' << s.pose.yaw << ' ' << s.coverage << ' '
    << s.returns << ' ' << s.processed << ' ' << s.object_voxels << ' ' << s.surface_cells << ' '
    << s.new_surface_cells << ' ' << s.decided << ' ' << s.candidates << ' ' << s.u_best << ' ' << s.gain
    << ' ' << s.position_cost << ' ' << s.traversal_cost << ' ' << s.next.x << ' ' << s.next.y << ' '
    << s.next.yaw << ' ' << s.path_length << ' ' << s.transit << ' ' << s.rule_held << ' ' << s.spread << ' '
    << s.stalled << ' ' << s.stall_view;
  return o.str();
}

std::vector<std::string> describe(const MissionResult& r) {
  std::vector<std::string> out;
  for (const auto& s : r.scans) out.push_back(describe(s));
  std::ostringstream p;
  p.precision(17);
  for (const auto& q : r.path) p << q.x << ' ' << q.y << ' ' << q.yaw << ';';
  out.push_back(p.str());
  out.push_back(r.terminated_by);
  return out;
}

/// Two missions that differ in one option: `base` to its budget, and `variant` up to one scan past
/// base's first transit decision. Checks that the two are the same mission before that decision and
/// returns its index (k: base.scans[k] is the transit).
std::size_t runToFirstTransit(const MissionConfig& base, MissionConfig variant, MissionResult& a, MissionResult& b) {
  a = runCar(base);
  const auto first = std::find_if(a.scans.begin(), a.scans.end(), [](const ScanRecord& s) { return s.transit; });
  REQUIRE(first != a.scans.end());
  const std::size_t k = static_cast<std::size_t>(first - a.scans.begin());
  variant.mission.max_scans = static_cast<int>(k) + 2;
  b = runCar(variant);
  REQUIRE(b.scans.size() == k + 2);
  for (std::size_t i = 0; i < k; ++i) CHECK(describe(b.scans[i]) == describe(a.scans[i]));
  return k;
}

}  // namespace

TEST_CASE("a short mission on the car raises coverage, walks valid paths and ends by itself",
          "[integration]") {
  const MissionResult r = runCar(smallConfig(4, 0));
  REQUIRE(r.scans.size() == 4);
  CHECK(r.terminated_by == "scan_budget");
  // Every scan adds to the accumulated cloud, so c_p never falls and the second view adds a side.
  for (std::size_t k = 1; k < r.scans.size(); ++k) CHECK(r.scans[k].coverage >= r.scans[k - 1].coverage);
  CHECK(r.scans[0].coverage > 0.02);
  CHECK(r.scans.back().coverage > r.scans[0].coverage + 0.05);
  // The surface found: a union of cells, so it never shrinks, and each scan's new cells are the step.
  CHECK(r.scans[0].object_voxels > 0);
  CHECK(r.scans[0].new_surface_cells == r.scans[0].surface_cells);
  for (std::size_t k = 1; k < r.scans.size(); ++k)
    CHECK(r.scans[k].surface_cells == r.scans[k - 1].surface_cells + r.scans[k].new_surface_cells);
  CHECK(r.scans.back().surface_cells > r.scans[0].surface_cells);
  CHECK(r.coverage == r.scans.back().coverage);
  // The walked path, checked against the car's mesh every 5 cm, keeps the body clear of it.
  CHECK(r.path_states > r.path.size());
  CHECK(r.collisions == 0);
  CHECK(r.min_clearance_m > 0.0);
  // Decisions: each chose a candidate with a finite utility and a path of positive length to it.
  double walked = 0.0;
  for (std::size_t k = 0; k + 1 < r.scans.size(); ++k) {
    const auto& s = r.scans[k];
    INFO("scan " << s.index);
    CHECK(s.decided);
    CHECK(s.candidates == 40);
    CHECK(std::isfinite(s.u_best));
    CHECK(s.u_best > 0.0);
    CHECK(s.u_best == Approx(s.gain * (1 - s.position_cost) * (1 - s.traversal_cost)));
    CHECK(s.path_length > 0.0);
    CHECK(r.scans[k + 1].pose.x == s.next.x);  // the robot scans where it decided to go
    CHECK(r.scans[k + 1].pose.y == s.next.y);
    walked += s.path_length;
  }
  CHECK_FALSE(r.scans.back().decided);
  CHECK(r.distance_m == Approx(walked));
  // The walked path never enters the car's footprint (inflated by the robot's radius, 0.45 m).
  for (const auto& q : r.path) CHECK_FALSE((std::abs(q.x) < 2.25 + 0.45 && std::abs(q.y) < 0.9 + 0.45));
  CHECK(r.t_all_s >= r.distance_m / 0.5 + 4 * 20.0);
  CHECK(r.rays_per_candidate == 36 * 120);  // 3°: 36 whole steps in 110° × 120 azimuths
  CHECK(r.frontier_far_m == Approx(0.5 * r.roi.size().norm() + 1.0));  // ig.frontier_weight.fit_roi
}

TEST_CASE("termination.growth ends a mission whose scans stop finding surface", "[integration]") {
  // With a share of 1 every scan after the first finds fewer new cells than all found so far, so the
  // rule holds from the second decision on and, with patience 2, ends the mission after scan 3.
  MissionConfig c = smallConfig(8, 0);
  c.mission.termination = {0.0, 0.0};
  c.mission.termination_patience = 2;
  c.mission.termination_growth = 1.0;
  c.mission.termination_transits = true;  // its transit decisions count too (it makes some)
  const MissionResult r = runCar(c);
  REQUIRE(r.scans.size() == 3);
  CHECK(r.terminated_by == "utility_threshold");
  CHECK(r.scans[1].new_surface_cells < r.scans[1].surface_cells);
  // Off (0), the same mission runs to its budget: nothing else ends it.
  c.mission.termination_growth = 0.0;
  c.mission.max_scans = 4;
  CHECK(runCar(c).terminated_by == "scan_budget");
}

TEST_CASE("termination.combine: all needs every enabled rule, any one of them", "[integration]") {
  // The growth rule holds from the second decision on (share 1); the utility rule never does (U_best
  // below 1e-9 of the first). Any: the growth rule alone ends the mission after scan 3 (patience 2).
  // All: the utility rule must hold too, so the mission runs to its budget.
  MissionConfig c = smallConfig(4, 0);
  c.mission.termination = {0.0, 1e-9};
  c.mission.termination_patience = 2;
  c.mission.termination_growth = 1.0;
  c.mission.termination_transits = true;  // its transit decisions count too (it makes some)
  c.mission.termination_combine = vantage::MissionOptions::Combine::kAny;
  const MissionResult any = runCar(c);
  CHECK(any.scans.size() == 3);
  CHECK(any.terminated_by == "utility_threshold");
  c.mission.termination_combine = vantage::MissionOptions::Combine::kAll;
  const MissionResult all = runCar(c);
  CHECK(all.scans.size() == 4);
  CHECK(all.terminated_by == "scan_budget");
  // All, with the utility rule holding on every decision after the first (U_best below 100 x the
  // first): both hold, and the mission ends as with the growth rule alone.
  c.mission.termination = {0.0, 100.0};
  CHECK(runCar(c).scans.size() == 3);
}

TEST_CASE("termination.transits false: a walk towards a far view goal never ends the mission", "[integration]") {
  // The mission without a termination rule, to find its first transit decision k.
  MissionConfig base = smallConfig(8, 0);
  base.mission.termination = {0.0, 0.0};
  base.mission.termination_growth = 0.0;
  const MissionResult a = runCar(base);
  const auto first = std::find_if(a.scans.begin(), a.scans.end(), [](const ScanRecord& s) { return s.transit; });
  REQUIRE(first != a.scans.end());
  const std::size_t k = static_cast<std::size_t>(first - a.scans.begin());
  // A utility rule every decision meets (U_best below 100 x the first), with the patience reached
  // exactly on decision k: counting transits, the mission ends there; not counting them, it goes on.
  MissionConfig c = base;
  c.mission.termination = {0.0, 100.0};
  c.mission.termination_patience = static_cast<int>(k) + 1;
  c.mission.termination_transits = true;
  const MissionResult stop = runCar(c);
  CHECK(stop.scans.size() == k + 1);
  CHECK(stop.terminated_by == "utility_threshold");
  c.mission.termination_transits = false;
  const MissionResult go = runCar(c);
  REQUIRE(go.scans.size() > k + 1);
  CHECK(go.scans[k].transit);
  CHECK(describe(go.scans[k]) == describe(a.scans[k]));
}

TEST_CASE("termination.spread: while the rule's patience runs, the view farthest in bearing from every scan",
          "[integration]") {
  // A utility rule every decision meets (U_best below 100 x the first), transits counted, patience 4:
  // the mission ends at its fourth decision either way, and with spread the three before it take,
  // of the RRT's candidates (goals off, so that they are all the poses), the one whose bearing from
  // the ROI's centre lies farthest from the scans so far.
  MissionConfig c = smallConfig(8, 0);
  c.mission.goals.enabled = false;
  c.mission.termination = {0.0, 100.0};
  c.mission.termination_growth = 0.0;
  c.mission.termination_transits = true;
  c.mission.termination_patience = 4;
  c.mission.termination_spread = false;
  const MissionResult plain = runCar(c);
  REQUIRE(plain.scans.size() == 4);
  c.mission.termination_spread = true;
  const vantage::Scene car = vantage::builtinScene("car");
  const Eigen::Vector2d centre = car.roi().center().head<2>();
  vantage::SimulatedMission sim(car, c.mission, c.lidar);
  std::vector<Pose2> scans;
  int spread = 0;
  const MissionResult r = sim.run([&](const ScanRecord& rec, const vantage::MissionStep& step) {
    scans.push_back(rec.pose);
    if (step.done()) return;
    std::vector<Pose2> poses;
    for (const auto& cand : step.candidates) poses.push_back(cand.pose);
    const std::vector<double> apart = vantage::bearingSeparation(poses, scans, centre);
    const auto best =
        std::max_element(apart.begin(), apart.end()) - apart.begin();  // the first of the largest
    CHECK(rec.next.x == poses[static_cast<std::size_t>(best)].x);
    CHECK(rec.next.y == poses[static_cast<std::size_t>(best)].y);
    CHECK(rec.rule_held);
    CHECK(rec.spread);
    ++spread;
  });
  CHECK(r.scans.size() == 4);
  CHECK(spread == 3);
  CHECK(r.terminated_by == "utility_threshold");
  // The record says which decisions met the rule and which the spread took; without the key none
  // is the spread's.
  for (const ScanRecord& rec : plain.scans) {
    CHECK(rec.rule_held);
    CHECK_FALSE(rec.spread);
  }
  CHECK_FALSE(r.scans.back().spread);  // the decision that ends the mission
  // The spread views are not the utility's.
  CHECK(describe(r) != describe(plain));
  // Patience 1: the rule ends the mission at its first decision, and spread has nothing to choose.
  c.mission.termination_patience = 1;
  const MissionResult one = runCar(c);
  c.mission.termination_spread = false;
  CHECK(describe(one) == describe(runCar(c)));
}

TEST_CASE("bearing separation: the angle to the nearest scan's bearing from the centre", "[unit]") {
  const Eigen::Vector2d centre(1.0, 1.0);
  const auto at = [&](double deg, double r) {
    const double a = deg * 3.14159265358979323846 / 180.0;
    return Pose2{centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), 0.0};
  };
  const std::vector<Pose2> poses{at(180.0, 2.0), at(45.0, 7.0), at(-90.0, 1.0), at(-170.0, 3.0)};
  const auto none = vantage::bearingSeparation(poses, {}, centre);
  for (double a : none) CHECK(a == Approx(3.14159265358979323846));
  const auto apart = vantage::bearingSeparation(poses, {at(0.0, 5.0), at(90.0, 2.0), at(170.0, 9.0)}, centre);
  REQUIRE(apart.size() == 4);
  const double deg = 3.14159265358979323846 / 180.0;
  CHECK(apart[0] == Approx(10.0 * deg));  // 180 to 170
  CHECK(apart[1] == Approx(45.0 * deg));  // 45 to 0 and 90; the distance from the centre does not count
  CHECK(apart[2] == Approx(90.0 * deg));  // -90 to 0
  CHECK(apart[3] == Approx(20.0 * deg));  // -170 to 170, across the wrap
}

TEST_CASE("goals.scan_transits false walks on from a transit step instead of scanning it", "[integration]") {
  // The same mission twice: scanning every transit step, and walking on from it. Up to the first
  // transit decision the two are the same mission; there the walk passes the step the other scans
  // at and goes on, and its scan is taken elsewhere, at the end of a longer walk.
  MissionConfig scan = smallConfig(8, 0);
  scan.mission.goals.scan_transits = true;
  scan.mission.goals.reach = false;
  MissionConfig walk = scan;
  walk.mission.goals.scan_transits = false;
  MissionResult a, b;
  const std::size_t k = runToFirstTransit(scan, walk, a, b);
  const ScanRecord& sa = a.scans[k];
  const ScanRecord& sb = b.scans[k];
  CHECK(sb.transit);
  CHECK(sb.far_goal.x == sa.far_goal.x);
  CHECK(sb.far_goal.y == sa.far_goal.y);
  CHECK(sb.u_best == sa.u_best);
  // The step scanned at in the first mission is a state of the second's walk, which goes on.
  const Pose2 step = a.scans[k + 1].pose;
  CHECK(std::any_of(b.path.begin(), b.path.end(), [&](const Pose2& q) { return q.x == step.x && q.y == step.y; }));
  const Pose2 scanned = b.scans[k + 1].pose;
  CHECK((scanned.x != step.x || scanned.y != step.y));
  CHECK(sb.next.x == scanned.x);
  CHECK(sb.next.y == scanned.y);
  CHECK(sb.path_length > sa.path_length);
  CHECK(b.collisions == 0);
}

TEST_CASE("goals.reach walks on to the transit's goal and scans nearer it", "[integration]") {
  // Walked transits with and without goals.reach decide alike up to the first transit; with it the
  // robot walks on towards that goal without deciding again, as far as the seen ground takes it, so
  // its next scan stands at least goals.min_progress nearer the goal (round the ROI) than the pose the
  // transit was decided at.
  MissionConfig walk = smallConfig(8, 0);
  walk.mission.goals.scan_transits = false;
  walk.mission.goals.reach = false;
  MissionConfig reach = walk;
  reach.mission.goals.reach = true;
  MissionResult a, b;
  const std::size_t k = runToFirstTransit(walk, reach, a, b);
  const ScanRecord& sb = b.scans[k];
  REQUIRE(sb.transit);
  CHECK(sb.u_best == a.scans[k].u_best);
  CHECK(sb.far_goal.x == a.scans[k].far_goal.x);
  CHECK(sb.far_goal.y == a.scans[k].far_goal.y);
  const vantage::Aabb roi = vantage::builtinScene("car").roi();
  const Eigen::Vector2d goal(sb.far_goal.x, sb.far_goal.y);
  const double offset = reach.mission.goals.near_offset;
  const Pose2 from = sb.pose, scanned = b.scans[k + 1].pose;
  CHECK(vantage::distanceAroundRoi(roi, offset, {scanned.x, scanned.y}, goal) <=
        vantage::distanceAroundRoi(roi, offset, {from.x, from.y}, goal) - reach.mission.goals.min_progress);
  CHECK(sb.next.x == scanned.x);
  CHECK(sb.next.y == scanned.y);
  CHECK(b.collisions == 0);
  // Here the seen ground ends short of the goal after the first step: the robot scans there, a pose
  // the mission without the key walks through before it decides on a view of its own window.
  const Pose2 other = a.scans[k + 1].pose;
  CHECK((scanned.x != other.x || scanned.y != other.y));
  CHECK(std::any_of(a.path.begin(), a.path.end(),
                    [&](const Pose2& q) { return q.x == scanned.x && q.y == scanned.y; }));
}

TEST_CASE(
    "goals.stall_view: a walk that stalls short of its goal scans at a view of the window, not the stop",
    "[integration]") {
  // With goals.reach the first transit of this mission stalls where the seen ground ends after one
  // step (the test above). Without the key the robot scans there; with it, the same decision and the
  // same walk up to that point, then a walk on to the best candidate grown there: another pose.
  MissionConfig stop = smallConfig(8, 0);
  stop.mission.goals.stall_view = vantage::MissionOptions::Goals::StallView::kStop;
  MissionConfig view = stop;
  view.mission.goals.stall_view = vantage::MissionOptions::Goals::StallView::kAlways;
  MissionResult a, b;
  const std::size_t k = runToFirstTransit(stop, view, a, b);
  REQUIRE(a.scans[k].stalled);
  CHECK(b.scans[k].stalled);
  CHECK_FALSE(a.scans[k].stall_view);  // the stop's scan
  CHECK(b.scans[k].stall_view);        // the view from the stop
  // The same decision (its record's walk, next and path_length, is where the walk ended).
  CHECK(b.scans[k].u_best == a.scans[k].u_best);
  CHECK(b.scans[k].far_goal.x == a.scans[k].far_goal.x);
  CHECK(b.scans[k].far_goal.y == a.scans[k].far_goal.y);
  CHECK(a.scans[k].next.x == a.scans[k + 1].pose.x);
  CHECK(b.scans[k].next.x == b.scans[k + 1].pose.x);
  const Pose2 stopped = a.scans[k + 1].pose, viewed = b.scans[k + 1].pose;
  CHECK((viewed.x != stopped.x || viewed.y != stopped.y));
  // b's walk goes through the stop: a's path up to it is b's, state for state.
  const auto at = std::find_if(a.path.begin(), a.path.end(),
                               [&](const Pose2& q) { return q.x == stopped.x && q.y == stopped.y; });
  REQUIRE(at != a.path.end());
  const auto n = static_cast<std::size_t>(at - a.path.begin()) + 1;
  REQUIRE(b.path.size() > n);
  CHECK(
      std::equal(a.path.begin(), a.path.begin() + static_cast<std::ptrdiff_t>(n), b.path.begin(),
                 [](const Pose2& p, const Pose2& q) { return p.x == q.x && p.y == q.y && p.yaw == q.yaw; }));
  CHECK(b.collisions == 0);
  // Decisions whose walks did not stall are not marked.
  for (std::size_t i = 0; i < k; ++i) CHECK_FALSE(a.scans[i].stalled);
  // inside: the view where the stop lies inside the inner ring's rectangle, the stop elsewhere.
  MissionConfig inside = stop;
  inside.mission.goals.stall_view = vantage::MissionOptions::Goals::StallView::kInside;
  inside.mission.max_scans = static_cast<int>(k) + 2;
  const MissionResult c = runCar(inside);
  REQUIRE(c.scans.size() == k + 2);
  const bool in_ring = vantage::insideRoiRing(vantage::builtinScene("car").roi(),
                                              stop.mission.goals.near_offset, {stopped.x, stopped.y});
  const Pose2 expected = in_ring ? viewed : stopped;
  CHECK(c.scans[k + 1].pose.x == expected.x);
  CHECK(c.scans[k + 1].pose.y == expected.y);
  // blocked: the stop here lies beside the car, the way to its nearest side open: a scan at the stop.
  MissionConfig blocked = inside;
  blocked.mission.goals.stall_view = vantage::MissionOptions::Goals::StallView::kBlocked;
  const MissionResult d = runCar(blocked);
  REQUIRE(d.scans.size() == k + 2);
  CHECK(d.scans[k + 1].pose.x == stopped.x);
  CHECK(d.scans[k + 1].pose.y == stopped.y);
}

TEST_CASE("goals.stall_view: blocked views where a walk stalls under the facade's colonnade, behind its wall",
          "[integration]") {
  // The facade's ROI is the front's thin box: a robot under the colonnade stands nearer the ring's
  // back side, beyond the wall, so steps into the colonnade count as progress towards the goals
  // behind the building and a walk there stalls against the wall. stop scans there; blocked takes
  // the best view of the window instead, and the missions agree up to that decision.
  const vantage::Scene facade = vantage::builtinScene("facade");
  MissionConfig stop = smallConfig(9, 0);
  stop.mission.seed = 1;
  stop.mission.goals.stall_view = vantage::MissionOptions::Goals::StallView::kStop;
  MissionConfig blocked = stop;
  blocked.mission.goals.stall_view = vantage::MissionOptions::Goals::StallView::kBlocked;
  const MissionResult a = vantage::SimulatedMission(facade, stop.mission, stop.lidar).run();
  const MissionResult b = vantage::SimulatedMission(facade, blocked.mission, blocked.lidar).run();
  REQUIRE(a.scans.size() == b.scans.size());
  std::size_t k = 1;
  while (k < a.scans.size() && a.scans[k].pose.x == b.scans[k].pose.x &&
         a.scans[k].pose.y == b.scans[k].pose.y)
    ++k;
  REQUIRE(k < a.scans.size());  // blocked acted
  for (std::size_t i = 0; i < k; ++i) CHECK(a.scans[i].coverage == b.scans[i].coverage);
  // The decision before it stalled in both, at the same stop for stop's scan: under the colonnade,
  // between the pillars (y = -2.3 to -2.7) and the wall (y = 0), placed on the ring's back side.
  CHECK(a.scans[k - 1].stalled);
  CHECK(b.scans[k - 1].stalled);
  CHECK_FALSE(a.scans[k - 1].stall_view);
  CHECK(b.scans[k - 1].stall_view);
  for (std::size_t i = 0; i + 1 < k; ++i) CHECK_FALSE(b.scans[i].stall_view);
  const Pose2 at = a.scans[k].pose;
  INFO("stop " << at.x << ", " << at.y);
  CHECK(at.y > -2.3);
  CHECK(at.y < 0.0);
  const vantage::Aabb roi = facade.roi();
  const double offset = stop.mission.goals.near_offset;
  CHECK(vantage::ringPointOf(roi, offset, {at.x, at.y}).y() == Approx(roi.max.y() + offset));
  // blocked's view lies elsewhere, out of the colonnade.
  const Pose2 view = b.scans[k].pose;
  CHECK((view.x != at.x || view.y != at.y));
  CHECK(b.collisions == 0);
}

TEST_CASE("goals.record_progress: every transit step beats the run's closest step to its goal", "[integration]") {
  // Over an unbroken run of transits, a step towards goal g stands at least min_progress nearer g
  // (round the ROI) than the decision's pose and than every earlier step of the run towards g; a
  // decision that is not a transit ends the run.
  MissionConfig c = smallConfig(14, 0);
  const MissionResult r = runCar(c);
  const vantage::Aabb roi = vantage::builtinScene("car").roi();
  const double offset = c.mission.goals.near_offset, need = c.mission.goals.min_progress;
  const auto around = [&](const Pose2& p, const Pose2& g) {
    return vantage::distanceAroundRoi(roi, offset, {p.x, p.y}, {g.x, g.y});
  };
  std::vector<std::pair<Pose2, double>> run;  // (goal, closest step)
  int transits = 0, repeated = 0;
  for (const ScanRecord& s : r.scans) {
    if (!s.transit) {
      run.clear();
      continue;
    }
    ++transits;
    double from = around(s.pose, s.far_goal);
    auto it = std::find_if(run.begin(), run.end(), [&](const auto& e) {
      return e.first.x == s.far_goal.x && e.first.y == s.far_goal.y;
    });
    if (it != run.end()) {
      ++repeated;
      from = std::min(from, it->second);
    }
    const double reached = around(s.next, s.far_goal);
    CHECK(reached <= from - need + 1e-9);
    if (it == run.end())
      run.emplace_back(s.far_goal, reached);
    else
      it->second = std::min(it->second, reached);
  }
  CHECK(transits >= 2);
  CHECK(repeated >= 1);  // a run went on towards the same goal: the record was checked
  CHECK(r.collisions == 0);
}

TEST_CASE("a mission is identical for 1 and 2 threads and for two missions in one process", "[determinism]") {
  std::string map1, map2, map1_again;
  const MissionResult a = runCar(smallConfig(3, 1), &map1);
  const MissionResult b = runCar(smallConfig(3, 2), &map2);
  const MissionResult c = runCar(smallConfig(3, 1), &map1_again);  // a second mission in this process
  CHECK(describe(a) == describe(b));
  CHECK(describe(a) == describe(c));
  CHECK(map1.size() > 10000);
  CHECK(map1 == map2);
  CHECK(map1 == map1_again);
  // A different seed is a different mission (the candidates are drawn from it).
  MissionConfig other = smallConfig(3, 2);
  other.mission.seed = 12;
  CHECK(describe(runCar(other)) != describe(a));

  // Unresolved voxels (ig.unresolved): the weights each scan leaves change the decisions, and the
  // same for any thread count.
  MissionConfig u1 = smallConfig(3, 1), u2 = smallConfig(3, 2);
  u1.mission.unresolved.factor = u2.mission.unresolved.factor = 0.25;
  const auto du1 = describe(runCar(u1));
  CHECK(du1 == describe(runCar(u2)));
  CHECK(du1 != describe(a));

  // The surface frontier (ig.surface_frontier): weights recomputed at every decision, the same for
  // any thread count.
  MissionConfig f1 = smallConfig(3, 1), f2 = smallConfig(3, 2);
  f1.mission.surface_frontier.weight = f2.mission.surface_frontier.weight = 8.0;
  const auto df1 = describe(runCar(f1));
  CHECK(df1 == describe(runCar(f2)));
  CHECK(df1 != describe(a));
  // Below 1 the rims are opaque too; 0 closes them (over three scans the car shows no rim that
  // changes a decision, over five it does).
  MissionConfig z1 = smallConfig(5, 1), z2 = smallConfig(5, 2);
  z1.mission.surface_frontier.weight = z2.mission.surface_frontier.weight = 0.0;
  const auto dz1 = describe(runCar(z1));
  CHECK(dz1 == describe(runCar(z2)));
  CHECK(dz1 != describe(runCar(smallConfig(5, 2))));

  // Walks over the walk map (goals.geodesic), with the terrain beyond the ROI (ig.ground_beyond_roi,
  // the default): the walk map is kept scan after scan, the same for any thread count.
  MissionConfig g1 = smallConfig(5, 1), g2 = smallConfig(5, 2);
  g1.mission.goals.geodesic = g2.mission.goals.geodesic = true;
  REQUIRE(g1.mission.ground_beyond_roi);
  const auto dg1 = describe(runCar(g1));
  CHECK(dg1 == describe(runCar(g2)));
  CHECK(dg1 != describe(runCar(smallConfig(5, 2))));
}

TEST_CASE("mission configuration: the printed defaults read back, keys override, unknown keys fail",
          "[unit]") {
  const MissionConfig defaults;
  const std::string text = vantage::describeMissionConfig(defaults);
  CHECK_THAT(text, Catch::Contains("ig:") && Catch::Contains("angular_step_deg: 1") &&
                       Catch::Contains("termination:") && Catch::Contains("lidar:"));
  MissionConfig round;
  round.mission.max_scans = 7;  // overwritten by the file
  vantage::applyMissionConfig(vantage::io::ConfigTree::fromString(text, "defaults.yaml"), round);
  CHECK(vantage::describeMissionConfig(round) == text);

  MissionConfig c;
  vantage::applyMissionConfig(
      vantage::io::ConfigTree::fromString("ig:\n  gain: rse\n  max_range: 12.5\nmission:\n  max_scans: 9\n",
                                          "o.yaml"),
      c);
  CHECK(c.mission.ig.gain == vantage::kernels::GainKind::RearSideEntropy);
  CHECK(c.mission.ig.rays.max_range == 12.5);
  CHECK(c.mission.max_scans == 9);
  CHECK(c.mission.planning.candidates == 150);  // untouched keys keep the defaults

  auto message = [](const std::string& yaml) {
    MissionConfig m;
    try {
      vantage::applyMissionConfig(vantage::io::ConfigTree::fromString(yaml, "bad.yaml"), m);
    } catch (const vantage::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message("ig:\n  gian: oa\n"), Catch::Contains("bad.yaml") && Catch::Contains("ig.gian"));
  CHECK_THAT(message("ig:\n  gain: xyz\n"), Catch::Contains("ig.gain"));
  CHECK_THAT(message("mission:\n  max_scans: 0\n"), Catch::Contains("mission.max_scans"));
  CHECK_THAT(message("ig:\n  max_range: far\n"), Catch::Contains("ig.max_range"));
  MissionConfig u;
  vantage::applyMissionConfig(
      vantage::io::ConfigTree::fromString("ig:\n  unresolved:\n    factor: 0.25\n", "u.yaml"), u);
  CHECK(u.mission.unresolved.factor == 0.25);
  vantage::applyMissionConfig(vantage::io::ConfigTree::fromString(
                                  "ig:\n  surface_frontier:\n    weight: 8\n    min_height: 0.3\n"
                                  "goals:\n  keep_advantage: 1.1\n  behind_cost: false\n",
                                  "f.yaml"),
                              u);
  CHECK(u.mission.surface_frontier.weight == 8.0);
  CHECK(u.mission.surface_frontier.min_height == 0.3);
  CHECK(u.mission.goals.keep_advantage == 1.1);
  CHECK_FALSE(u.mission.goals.behind_cost);
}

TEST_CASE("docs/config.yaml is the printed default configuration", "[unit]") {
  // The shipped, documented file must not drift from the code: regenerate it with
  // `vantage simulate --print-config > docs/config.yaml`.
  const auto shipped =
      vantage::test::readFile(vantage::test::dataDir() / ".." / ".." / "docs" / "config.yaml");
  CHECK(shipped == vantage::describeMissionConfig(MissionConfig{}));
  CHECK_THAT(shipped, Catch::Contains("unknown_low: 0.45  #"));  // shortest round-trip numbers
}

TEST_CASE("docs/paper_model.yaml selects SPEC §2 exactly, the default is the transparent model", "[unit]") {
  MissionConfig c;
  CHECK(c.mission.ig.model == vantage::GainModel::Transparent);
  CHECK(c.mission.ig.weight_far > 0.0);
  CHECK(c.mission.insert.clear_void_rays);
  CHECK(c.mission.insert.clear_through_roi);
  CHECK_FALSE(c.mission.ig.endpoint_information);
  CHECK(c.mission.ground_occludes);
  CHECK(c.mission.ground_beyond_roi);
  CHECK(c.mission.goals.enabled);
  vantage::applyMissionConfig(vantage::io::ConfigTree::fromFile(
                                  (vantage::test::dataDir() / ".." / ".." / "docs" / "paper_model.yaml").string()),
                              c);
  const vantage::ScoreOptions& ig = c.mission.ig;
  CHECK(ig.model == vantage::GainModel::Paper);
  CHECK(ig.unknown_low == 0.2);
  CHECK(ig.unknown_high == 0.8);
  CHECK(ig.weight_far == 0.0);
  CHECK(ig.endpoint_information);
  CHECK_FALSE(c.mission.insert.clear_void_rays);
  CHECK_FALSE(c.mission.insert.clear_through_roi);
  CHECK_FALSE(c.mission.ground_occludes);
  CHECK_FALSE(c.mission.goals.enabled);
  CHECK(c.mission.termination_growth == 0.0);
}

TEST_CASE("ig.frontier_weight.fit_roi: the far range is at most the ROI's radius plus the margin", "[unit]") {
  vantage::MissionOptions o;
  CHECK(o.frontier_fit_roi);  // the default
  o.frontier_fit_roi = false;
  o.threads = 3;
  const vantage::Aabb car{{-3.25, -1.9, 0.0}, {3.25, 1.9, 3.5}};  // 6.5 x 3.8 x 3.5 m: radius 4.15 m
  const vantage::Aabb hall{{-20, -10, 0}, {20, 10, 16}};
  const double r = 0.5 * std::sqrt(6.5 * 6.5 + 3.8 * 3.8 + 3.5 * 3.5);
  // Off: the options as configured, with the mission's threads.
  vantage::ScoreOptions s = vantage::missionScoreOptions(o, car);
  CHECK(s.weight_far == o.ig.weight_far);
  CHECK(s.weight_near == o.ig.weight_near);
  CHECK(s.threads == 3);
  o.frontier_fit_roi = true;
  s = vantage::missionScoreOptions(o, car);
  CHECK(s.weight_far == Approx(r + 1.0).epsilon(1e-12));
  CHECK(s.weight_near == o.ig.weight_near);
  o.frontier_fit_margin = 0.0;
  CHECK(vantage::missionScoreOptions(o, car).weight_far == Approx(r).epsilon(1e-12));
  // An ROI larger than the far range leaves it as it is, bit for bit.
  CHECK(vantage::missionScoreOptions(o, hall).weight_far == o.ig.weight_far);
  // The near range never exceeds the far one; a disabled weight stays disabled.
  const vantage::Aabb tiny{{0, 0, 0}, {0.2, 0.2, 0.2}};
  s = vantage::missionScoreOptions(o, tiny);
  CHECK(s.weight_far < o.ig.weight_near);
  CHECK(s.weight_near == s.weight_far);
  o.ig.weight_far = 0.0;
  CHECK(vantage::missionScoreOptions(o, car).weight_far == 0.0);
  // The key reads from the configuration.
  MissionConfig c;
  const char* yaml = "ig:\n  frontier_weight:\n    fit_roi: true\n    fit_margin: 0.5\n";
  vantage::applyMissionConfig(vantage::io::ConfigTree::fromString(yaml, "w.yaml"), c);
  CHECK(c.mission.frontier_fit_roi);
  CHECK(c.mission.frontier_fit_margin == 0.5);
}

TEST_CASE("Mission rejects bad options and input", "[unit]") {
  const vantage::Aabb roi{{-1, -1, -1}, {1, 1, 1}};
  vantage::MissionOptions o;
  o.max_scans = 0;
  CHECK_THROWS_AS(vantage::Mission(o, roi), vantage::InputError);
  CHECK_THROWS_AS(vantage::Mission(vantage::MissionOptions{}, vantage::Aabb{{1, 1, 1}, {-1, -1, -1}}),
                  vantage::InputError);
  vantage::MissionOptions k;
  k.goals.keep_advantage = k.goals.advantage * 1.5;  // a hysteresis above the entry threshold
  CHECK_THROWS_AS(vantage::Mission(k, roi), vantage::InputError);
  vantage::MissionOptions f;
  f.surface_frontier.weight = -0.5;
  CHECK_THROWS_AS(vantage::Mission(f, roi), vantage::InputError);
  f.surface_frontier.weight = 0.0;  // closes the rims: allowed
  CHECK_NOTHROW(vantage::Mission(f, roi));
  vantage::MissionOptions g;
  g.termination_growth = -0.1;
  CHECK_THROWS_AS(vantage::Mission(g, roi), vantage::InputError);
  g.termination_growth = 0.05;
  g.termination_cell = 0.0;
  CHECK_THROWS_AS(vantage::Mission(g, roi), vantage::InputError);
  vantage::MissionOptions h;
  h.goals.max_hops = -1;
  CHECK_THROWS_AS(vantage::Mission(h, roi), vantage::InputError);
  vantage::MissionOptions w;
  w.frontier_fit_margin = -1.0;
  CHECK_THROWS_AS(vantage::Mission(w, roi), vantage::InputError);
  vantage::Mission m(vantage::MissionOptions{}, roi);
  vantage::Sweep sweep;
  sweep.origin = {0, 0, 0.7};
  CHECK_THROWS_AS((void)m.addScan(sweep, Pose2{std::nan(""), 0, 0}), vantage::InputError);
  CHECK_THROWS_AS(vantage::parsePlannerKind("greedy"), vantage::InputError);
}

TEST_CASE(
    "vantage simulate writes the report, the same files for 1 and 2 threads, and runs on a fixture scene",
    "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-simulate");
  vantage::test::writeFile(
      dir / "small.yaml",
      "mission:\n  max_scans: 2\nig:\n  angular_step_deg: 3\nrrt:\n  candidates: 30\n"
      "  path_iterations: 200\nlidar:\n  revolutions: 10\n  firings_per_revolution: 900\n");
  const std::string config = " --config \"" + (dir / "small.yaml").string() + "\"";
  for (const char* t : {"1", "2"}) {
    const auto r = vantage::test::runCli("simulate --scene car --seed 5 --threads " + std::string(t) +
                                             config + " --out \"" + (dir / t).string() + "\"",
                                         std::string("simulate-") + t);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("scan  1  coverage") && Catch::Contains("done: coverage"));
  }
  for (const char* f : {"metrics.json", "scans.csv", "map.ot", "map.bt", "cloud.ply", "path.csv", "path.ply",
                        "coverage.svg", "topdown.svg", "report.html", "config.yaml"})
    CHECK(std::filesystem::is_regular_file(dir / "1" / f));

  // metrics.json: the same apart from measured times (keys ending in _s).
  auto metrics = [&](const char* t) {
    auto j = nlohmann::json::parse(vantage::test::readFile(dir / t / "metrics.json"));
    for (auto it = j.begin(); it != j.end();)
      it = it.key().size() > 2 && it.key().substr(it.key().size() - 2) == "_s" ? j.erase(it) : std::next(it);
    return j;
  };
  const auto m1 = metrics("1");
  for (const char* key : {"scene", "gain", "seed", "coverage", "distance_m", "scans", "rays_per_candidate",
                          "candidates", "terminated_by", "collisions", "min_clearance_m", "path_states"})
    CHECK(m1.contains(key));
  CHECK(m1["scene"] == "car");
  CHECK(m1["scans"] == 2);
  CHECK(m1["terminated_by"] == "scan_budget");
  CHECK(m1 == metrics("2"));
  CHECK(m1["ground_bound"].is_null());  // without --bound

  // --bound: the scene's ground-visible bound and the normalised coverage beside c_p.
  const auto bounded = vantage::test::runCli("simulate --scene car --seed 5 --threads 2 --bound --quiet" + config +
                                                 " --out \"" + (dir / "bound").string() + "\"",
                                             "simulate-bound");
  INFO(bounded.err);
  REQUIRE(bounded.status == 0);
  CHECK_THAT(bounded.out, Catch::Contains("normalised coverage"));
  const auto mb = nlohmann::json::parse(vantage::test::readFile(dir / "bound" / "metrics.json"));
  CHECK(mb["ground_bound"].get<double>() == Approx(0.6184).margin(5e-4));  // the car's B (docs/RESULTS.md)
  CHECK(mb["normalised_coverage"].get<double>() ==
        Approx(mb["coverage"].get<double>() / mb["ground_bound"].get<double>()).epsilon(1e-12));
  CHECK(mb["coverage"] == m1["coverage"]);
  // scans.csv without its t_* columns (the last two).
  auto untimed = [&](const char* t) {
    std::istringstream in(vantage::test::readFile(dir / t / "scans.csv"));
    std::string out;
    for (std::string line; std::getline(in, line);) {
      for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
      out += line + '\n';
    }
    return out;
  };
  CHECK_THAT(vantage::test::readFile(dir / "1" / "scans.csv"),
             Catch::Contains(
                 "path_length,transit,goal_x,goal_y,rule_held,spread,stalled,stall_view,t_nbv,t_planning\n"));
  CHECK(untimed("1") == untimed("2"));
  for (const char* f : {"map.ot", "map.bt", "path.csv", "path.ply", "cloud.ply"}) {
    INFO(f);
    CHECK(vantage::test::readFile(dir / "1" / f) == vantage::test::readFile(dir / "2" / f));
  }

  // A scene file made from a mesh fixture (the Gazebo SUV, as `vantage scene export` writes it).
  const auto exported = vantage::test::runCli(
      "scene export suv --out \"" + (dir / "suv" / "suv.yaml").string() + "\"", "simulate-export");
  REQUIRE(exported.status == 0);
  const auto suv = vantage::test::runCli("simulate --scene \"" + (dir / "suv" / "suv.yaml").string() + "\"" +
                                             config + " --quiet --out \"" + (dir / "suv-out").string() + "\"",
                                         "simulate-suv");
  INFO(suv.err);
  REQUIRE(suv.status == 0);
  const auto ms = nlohmann::json::parse(vantage::test::readFile(dir / "suv-out" / "metrics.json"));
  CHECK(ms["scene"] == "suv");
  CHECK(ms["coverage"].get<double>() > 0.05);

  // Bad input: one line, status 2, nothing run.
  for (const std::string& args : std::vector<std::string>{
           "simulate --scene atlantis", "simulate --gain xyz", "simulate --planner greedy",
           "simulate --config \"" + (dir / "missing.yaml").string() + "\"", "simulate --threads -3",
           "simulate --max-scans 0", "simulate --seed -1", "simulate --seed"}) {
    const auto r = vantage::test::runCli(args, "simulate-bad");
    INFO(args << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  const auto printed = vantage::test::runCli("simulate --print-config --gain rse", "simulate-print");
  REQUIRE(printed.status == 0);
  CHECK_THAT(printed.out, Catch::Contains("gain: rse"));
}

TEST_CASE("vantage experiments table1 writes the paper's table with its numbers beside ours",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-table1");
  vantage::test::writeFile(dir / "tiny.yaml",
                           "ig:\n  angular_step_deg: 6\nrrt:\n  candidates: 10\n  path_iterations: 50\n"
                           "lidar:\n  revolutions: 4\n  firings_per_revolution: 600\n");
  const auto r =
      vantage::test::runCli("experiments table1 --max-scans 2 --config \"" + (dir / "tiny.yaml").string() +
                                "\" --out \"" + (dir / "t").string() + "\"",
                            "table1");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string table = vantage::test::readFile(dir / "t" / "table1.md");
  CHECK_THAT(table, Catch::StartsWith("| Object | Planner | IG | c_p % |"));
  // 4 scenes x {OA, RSE} plus random and circle for each OA row, after the header and its rule.
  CHECK(std::count(table.begin(), table.end(), '\n') == 2 + 4 * 4);
  for (const char* row : {"| car | nbv | oa |", "| house | nbv | rse |", "| facade | circle | oa |",
                          "| helicopter | random | oa |"})
    CHECK_THAT(table, Catch::Contains(row));
  CHECK_THAT(table, Catch::Contains("| 69.69 | 35.39 | 8 | 08:02 | 2.70 |"));  // the paper's car OA row
  CHECK(std::filesystem::is_regular_file(dir / "t" / "helicopter-rse-nbv" / "report.html"));
}

TEST_CASE("transit rule: two goals taking turns end the run of transits with goals.record_progress", "[unit]") {
  // Goal W lies west, goal E east; the RRT offers candidates at x = -2, 0 and 2 whatever the pose, and
  // which goal scores higher flips with each scan, as a heading or a scan on the way can flip it. From
  // A (x = 2) the robot steps to B (x = -2) towards W; at B, W cannot be got closer to, so it steps
  // back to A towards E; at A again, without records it would step to B towards W once more (and so
  // on for the rest of the mission); with them neither goal can be got closer to than the run already
  // came, and the decision takes the best candidate of its own window.
  const std::vector<Pose2> poses{{-2.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {-20.0, 0.0, 0.0}, {20.0, 0.0, 0.0}};
  const std::size_t n = 3, west = 3, east = 4;
  const auto straight = [](const Pose2& p, const Eigen::Vector2d& g) { return std::hypot(p.x - g.x(), p.y - g.y()); };
  const std::vector<double> west_first{10.0, 12.0, 11.0, 100.0, 90.0}, east_first{10.0, 12.0, 11.0, 90.0, 100.0};
  const Pose2 a{2.0, 0.0, 0.0}, b{-2.0, 0.0, 0.0};
  for (const bool records : {true, false}) {
    INFO("record_progress " << records);
    vantage::MissionOptions::Goals g;
    g.record_progress = records;
    vantage::TransitMemory memory;
    const auto t1 = vantage::chooseTransit(poses, n, west_first, west, a, g, straight, memory);
    REQUIRE(t1.goal == west);
    CHECK(t1.step == 0u);  // x = -2, the candidate nearest W
    const auto t2 = vantage::chooseTransit(poses, n, east_first, east, b, g, straight, memory);
    REQUIRE(t2.goal == east);  // W (committed) has no candidate closer than B
    CHECK(t2.step == 2u);
    const auto t3 = vantage::chooseTransit(poses, n, west_first, west, a, g, straight, memory);
    if (records) {
      CHECK_FALSE(t3.goal.has_value());
      CHECK(t3.step == 1u);  // the best candidate, 12
      CHECK(memory.records.empty());  // the run of transits ended
    } else {
      CHECK(t3.goal == west);
      CHECK(t3.step == 0u);
    }
  }
  // A record does not stop real progress: at B, a candidate beyond it (x = -6) still qualifies.
  vantage::MissionOptions::Goals g;
  vantage::TransitMemory memory;
  REQUIRE(vantage::chooseTransit(poses, n, west_first, west, a, g, straight, memory).step == 0u);
  REQUIRE(memory.records.size() == 1);
  CHECK(memory.records[0][2] == 18.0);
  const std::vector<Pose2> wider{{-6.0, 0.0, 0.0}, {-2.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {-20.0, 0.0, 0.0}};
  const std::vector<double> u{10.0, 10.0, 10.0, 100.0};
  const auto on = vantage::chooseTransit(wider, 3, u, 3, b, g, straight, memory);
  CHECK(on.goal == 3u);
  CHECK(on.step == 0u);
  CHECK(memory.records[0][2] == 14.0);
  CHECK_THROWS_AS(vantage::chooseTransit(wider, 5, u, 3, a, g, straight, memory), vantage::InputError);
}

TEST_CASE("view goal rings lie on the grown ROI rectangle, evenly spaced, facing the centre", "[unit]") {
  const vantage::Aabb roi{{-3.0, -1.0, 0.0}, {5.0, 3.0, 2.0}};
  vantage::MissionOptions::Goals g;
  g.near_offset = 2.0;
  g.far_offset = 5.0;
  g.spacing = 2.0;
  g.max = 1000;
  const auto goals = vantage::viewGoalRings(roi, g);
  // Perimeters 2 (12 + 8) = 40 m and 2 (18 + 14) = 64 m: 20 and 32 goals 2 m apart.
  REQUIRE(goals.size() == 52);
  for (std::size_t k = 0; k < goals.size(); ++k) {
    const double o = k < 20 ? 2.0 : 5.0;
    const auto& p = goals[k];
    const bool on_x = std::abs(p.x - (roi.min.x() - o)) < 1e-9 || std::abs(p.x - (roi.max.x() + o)) < 1e-9;
    const bool on_y = std::abs(p.y - (roi.min.y() - o)) < 1e-9 || std::abs(p.y - (roi.max.y() + o)) < 1e-9;
    INFO("goal " << k << " at " << p.x << ", " << p.y);
    CHECK((on_x || on_y));
    CHECK(p.x >= roi.min.x() - o - 1e-9);
    CHECK(p.x <= roi.max.x() + o + 1e-9);
    const double to_centre = std::atan2(1.0 - p.y, 1.0 - p.x);
    CHECK(std::abs(std::remainder(p.yaw - to_centre, 2.0 * 3.14159265358979323846)) < 1e-12);
    if (k + 1 < 20) CHECK(std::hypot(goals[k + 1].x - p.x, goals[k + 1].y - p.y) == Approx(2.0).margin(1e-9));
  }
  g.max = 26;  // the spacing grows to fit: 104 m / 26 = 4 m
  CHECK(vantage::viewGoalRings(roi, g).size() == 26);
  g.far_offset = 0.0;  // one ring
  g.max = 1000;
  CHECK(vantage::viewGoalRings(roi, g).size() == 20);
}

TEST_CASE("distance round the ROI: along the grown rectangle the shorter way, plus the offset", "[unit]") {
  const vantage::Aabb roi{{-3.0, -1.0, 0.0}, {5.0, 3.0, 2.0}};
  // Grown by 2: x in [-5, 7], y in [-3, 5]; perimeter 40.
  const auto d = [&](double ax, double ay, double bx, double by) {
    return vantage::distanceAroundRoi(roi, 2.0, {ax, ay}, {bx, by});
  };
  CHECK(d(0.0, -3.0, 0.0, -3.0) == Approx(0.0).margin(1e-12));
  CHECK(d(0.0, -3.0, 4.0, -3.0) == Approx(4.0));  // along the south side
  CHECK(d(0.0, -3.0, 0.0, 5.0) == Approx(18.0));  // south to north, the west way: 5 + 8 + 5
  CHECK(d(6.0, -3.0, 7.0, 4.0) == Approx(1.0 + 7.0));  // round the south-east corner
  CHECK(d(-4.0, -3.0, -5.0, 4.0) == Approx(1.0 + 7.0));  // and the south-west one, the other way
  // Off the rectangle: the nearest boundary point, plus the difference of the offsets.
  CHECK(d(0.0, -6.0, 0.0, -3.0) == Approx(3.0));
  CHECK(d(0.0, -6.0, 0.0, 8.0) == Approx(18.0));
  // Inside (against the wall, between the ROI and the ring): projected to the nearest side.
  CHECK(d(0.0, -2.5, 0.0, 5.0) == Approx(18.0 + 0.5));
  // Straight through the object it would be 8 m; round it, from the middle of the south side to the
  // middle of the north side, 20 m: the straight line is what led a robot into the wall.
  CHECK(d(1.0, -3.0, 1.0, 5.0) == Approx(20.0));
  CHECK(d(1.0, 5.0, 1.0, -3.0) == Approx(20.0));
}

TEST_CASE("inside the ROI's ring: strictly within the grown xy rectangle", "[unit]") {
  const vantage::Aabb roi{{-3.0, -1.0, 0.0}, {5.0, 3.0, 2.0}};
  CHECK(vantage::insideRoiRing(roi, 2.0, {0.0, 0.0}));
  CHECK(vantage::insideRoiRing(roi, 2.0, {-4.9, 4.9}));        // in the margin, outside the ROI itself
  CHECK_FALSE(vantage::insideRoiRing(roi, 2.0, {-5.0, 0.0}));  // on the ring
  CHECK_FALSE(vantage::insideRoiRing(roi, 2.0, {0.0, -3.5}));
  CHECK_FALSE(vantage::insideRoiRing(roi, 0.0, {6.0, 1.0}));
}

TEST_CASE("the ring's nearest side, and whether the map shows the object on the way to it", "[unit]") {
  // A facade's ROI: a thin box, the robot's ring 2 m beyond it; y from -5 to 3 on the ring.
  const vantage::Aabb roi{{-10.0, -3.0, 0.0}, {10.0, 1.0, 4.0}};
  using V = Eigen::Vector2d;
  CHECK(vantage::ringPointOf(roi, 2.0, V(0.0, -1.5)).isApprox(V(0.0, -5.0)));  // nearer the front
  CHECK(vantage::ringPointOf(roi, 2.0, V(0.0, -0.5)).isApprox(V(0.0, 3.0)));   // nearer the back
  CHECK(vantage::ringPointOf(roi, 2.0, V(11.5, 0.0)).isApprox(V(12.0, 0.0)));  // the east end
  CHECK(vantage::ringPointOf(roi, 2.0, V(15.0, 9.0)).isApprox(V(12.0, 3.0)));  // outside: the nearest point
  vantage::OccupancyMap map(0.1);
  map.setRoi(roi);
  // A wall along y = 0 from x = -10 to 10, 4 m high, on a floor at z = 0.
  for (double x = -9.95; x < 10.0; x += 0.1)
    for (double z = 0.05; z < 4.0; z += 0.1)
      for (int k = 0; k < 2; ++k) map.tree().updateNode(octomap::point3d(float(x), 0.05f, float(z)), true);
  // In front of the wall, nearer the back side: the way there runs through the wall.
  CHECK(vantage::ringSideBlocked(map, roi, 2.0, V(0.0, -0.5), 0.0));
  // Nearer the front side, or at the east end: nothing on the way.
  CHECK_FALSE(vantage::ringSideBlocked(map, roi, 2.0, V(0.0, -1.5), 0.0));
  CHECK_FALSE(vantage::ringSideBlocked(map, roi, 2.0, V(11.5, -0.5), 0.0));
  // On a floor above the wall's top the way is clear; outside the ring nothing is blocked.
  CHECK_FALSE(vantage::ringSideBlocked(map, roi, 2.0, V(0.0, -0.5), 4.5));
  CHECK_FALSE(vantage::ringSideBlocked(map, roi, 2.0, V(0.0, -6.0), 0.0));
}

TEST_CASE("body check: cells under occupied or unseen voxels at body height are obstructed", "[unit]") {
  vantage::planners::ElevationMapOptions eo;
  eo.length = 2.0;
  vantage::planners::ElevationMap elevation(eo);
  vantage::PointCloud ground;
  for (double x = -1.0 + 0.025; x < 1.0; x += 0.05)
    for (double y = -1.0 + 0.025; y < 1.0; y += 0.05)
      for (int k = 0; k < 2; ++k) ground.emplace_back(x, y, 0.0);
  elevation.insert(ground);
  elevation.recenter(0.0, 0.0);
  vantage::OccupancyMap map(0.05);
  const vantage::Aabb roi{{-0.5, -1.0, -0.5}, {1.0, 1.0, 2.0}};  // x < -0.5 is outside: left alone
  map.setRoi(roi);
  // Observed free everywhere at body height for x < 0.5, except one occupied voxel (a low overhang);
  // nothing observed for x >= 0.5 (the unseen side of an object).
  for (double x = -1.0 + 0.025; x < 0.5; x += 0.05)
    for (double y = -1.0 + 0.025; y < 1.0; y += 0.05)
      for (double z = 0.025; z < 0.9; z += 0.05) map.tree().updateNode(octomap::point3d(x, y, z), false);
  map.tree().updateNode(octomap::point3d(0.025f, 0.025f, 0.425f), true);
  map.tree().updateNode(octomap::point3d(0.025f, 0.025f, 0.425f), true);
  const auto mask = vantage::obstructedCells(elevation, map, roi, 0.15, 0.70);
  REQUIRE(mask.size() == static_cast<std::size_t>(elevation.size() * elevation.size()));
  std::size_t unseen = 0, free = 0, outside = 0;
  for (int j = 0; j < elevation.size(); ++j)
    for (int i = 0; i < elevation.size(); ++i) {
      const auto c = elevation.cellCentre(i, j);
      const bool m = mask[static_cast<std::size_t>(j * elevation.size() + i)] != 0;
      INFO("cell centre " << c.transpose());
      if (c.x() < -0.5) {
        CHECK_FALSE(m);
        ++outside;
      } else if (std::abs(c.x() - 0.025) < 1e-9 && std::abs(c.y() - 0.025) < 1e-9) {
        CHECK(m);  // the overhang
      } else if (c.x() > 0.5) {
        CHECK(m);
        ++unseen;
      } else {
        CHECK_FALSE(m);
        ++free;
      }
    }
  CHECK(unseen > 0);
  CHECK(free > 0);
  CHECK(outside > 0);
  CHECK_THROWS_AS(vantage::obstructedCells(elevation, map, roi, 0.5, 0.2), vantage::InputError);
}
