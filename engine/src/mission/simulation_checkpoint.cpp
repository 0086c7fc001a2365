// A simulated mission's checkpoint as JSON: written after every scan, read to resume.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "vantage/engine/simulation.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "vantage-simulation-checkpoint";
constexpr int kVersion = 2;

// JSON has no NaN: a non-finite number is written as null and read back as NaN (only a scan's
// coverage can be one, before it is evaluated).
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json pose(const Pose2& p) {
  return json::array({p.x, p.y, p.yaw});
}

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source + ": not a simulation checkpoint: " + what);
  }
  const json& at(const json& j, const char* key) const {
    if (!j.is_object()) fail(std::string("expected an object holding '") + key + "'");
    const auto it = j.find(key);
    if (it == j.end()) fail(std::string("missing '") + key + "'");
    return *it;
  }
  double real(const json& j, const char* what) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) fail(std::string("'") + what + "' is not a number");
    return j.get<double>();
  }
  double realAt(const json& j, const char* key) const { return real(at(j, key), key); }
  long long integer(const json& j, const char* key) const {
    const json& v = at(j, key);
    if (!v.is_number_integer()) fail(std::string("'") + key + "' is not an integer");
    return v.get<long long>();
  }
  std::size_t count(const json& j, const char* key) const {
    const long long v = integer(j, key);
    if (v < 0) fail(std::string("'") + key + "' is negative");
    return static_cast<std::size_t>(v);
  }
  bool boolean(const json& j, const char* key) const {
    const json& v = at(j, key);
    if (!v.is_boolean()) fail(std::string("'") + key + "' is not true or false");
    return v.get<bool>();
  }
  const json& array(const json& j, const char* key, std::size_t size = 0) const {
    const json& v = at(j, key);
    if (!v.is_array() || (size && v.size() != size)) fail(std::string("'") + key + "' is not the array it must be");
    return v;
  }
  std::vector<double> reals(const json& j, std::size_t size, const char* what) const {
    if (!j.is_array() || j.size() != size) fail(std::string("'") + what + "' is not an array of " + std::to_string(size));
    std::vector<double> out;
    for (const json& e : j) out.push_back(real(e, what));
    return out;
  }
  Pose2 pose(const json& j, const char* what) const {
    const auto v = reals(j, 3, what);
    return {v[0], v[1], v[2]};
  }
};

}  // namespace

std::string checkpointJson(const SimulationCheckpoint& c) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["scene"] = c.scene;
  j["configuration"] = c.configuration;
  json scans = json::array();
  for (const ScanRecord& s : c.scans) {
    json e;
    e["index"] = s.index;
    e["pose"] = pose(s.pose);
    e["coverage"] = number(s.coverage);
    e["returns"] = s.returns;
    e["processed"] = s.processed;
    e["object_voxels"] = s.object_voxels;
    e["surface_cells"] = s.surface_cells;
    e["new_surface_cells"] = s.new_surface_cells;
    e["decided"] = s.decided;
    e["candidates"] = s.candidates;
    e["u_best"] = number(s.u_best);
    e["gain"] = number(s.gain);
    e["position_cost"] = number(s.position_cost);
    e["traversal_cost"] = number(s.traversal_cost);
    e["next"] = pose(s.next);
    e["path_length"] = number(s.path_length);
    e["t_nbv_s"] = number(s.t_nbv_s);
    e["t_planning_s"] = number(s.t_planning_s);
    e["transit"] = s.transit;
    e["far_goal"] = pose(s.far_goal);
    e["rule_held"] = s.rule_held;
    e["spread"] = s.spread;
    e["stalled"] = s.stalled;
    e["stall_view"] = s.stall_view;
    scans.push_back(std::move(e));
  }
  j["scans"] = std::move(scans);
  json path = json::array();
  for (const Pose2& p : c.path) path.push_back(pose(p));
  j["path"] = std::move(path);
  j["distance_m"] = c.distance_m;
  j["next"] = pose(c.next);
  j["compute_s"] = c.compute_s;
  j["nbv_sum_s"] = c.nbv_sum_s;
  j["planning_sum_s"] = c.planning_sum_s;
  j["decisions"] = c.decisions;
  json cands = json::array();
  for (const CandidateRecord& k : c.last_candidates)
    cands.push_back(json::array({k.pose.x, k.pose.y, k.pose.yaw, number(k.utility), number(k.gain)}));
  j["last_candidates"] = std::move(cands);
  json m;
  m["first_best_utility"] = c.mission.first_best_utility ? json(*c.mission.first_best_utility) : json(nullptr);
  m["low_decisions"] = c.mission.low_decisions;
  m["committed_goal"] = c.mission.committed_goal
                            ? json::array({c.mission.committed_goal->x(), c.mission.committed_goal->y()})
                            : json(nullptr);
  m["circle_next"] = c.mission.circle_next;
  json records = json::array();
  for (const auto& t : c.mission.transit_records) records.push_back(json::array({t[0], t[1], t[2]}));
  m["transit_records"] = std::move(records);
  json weights = json::array();
  for (const auto& [v, w] : c.mission.unresolved) weights.push_back(json::array({v[0], v[1], v[2], w}));
  m["unresolved"] = std::move(weights);
  j["mission"] = std::move(m);
  return j.dump() + "\n";
}

SimulationCheckpoint parseCheckpoint(const std::string& text, const std::string& source) {
  const Reader r{source};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    r.fail(std::string("invalid JSON (") + e.what() + ")");
  }
  if (!j.is_object() || j.value("format", std::string()) != kFormat) r.fail("no \"format\": \"" + std::string(kFormat) + "\"");
  if (r.integer(j, "version") != kVersion)
    r.fail("version " + std::to_string(r.integer(j, "version")) + " (this program reads " +
           std::to_string(kVersion) + ")");
  SimulationCheckpoint c;
  const json& scene = r.at(j, "scene");
  const json& config = r.at(j, "configuration");
  if (!scene.is_string() || !config.is_string()) r.fail("'scene' and 'configuration' must be strings");
  c.scene = scene.get<std::string>();
  c.configuration = config.get<std::string>();
  for (const json& e : r.array(j, "scans")) {
    ScanRecord s;
    const long long index = r.integer(e, "index");
    if (index < 1 || index > 1000000) r.fail("a scan index out of range");
    s.index = static_cast<int>(index);
    s.pose = r.pose(r.at(e, "pose"), "pose");
    s.coverage = r.realAt(e, "coverage");
    s.returns = r.count(e, "returns");
    s.processed = r.count(e, "processed");
    s.object_voxels = r.count(e, "object_voxels");
    s.surface_cells = r.count(e, "surface_cells");
    s.new_surface_cells = r.count(e, "new_surface_cells");
    s.decided = r.boolean(e, "decided");
    s.candidates = r.count(e, "candidates");
    s.u_best = r.realAt(e, "u_best");
    s.gain = r.realAt(e, "gain");
    s.position_cost = r.realAt(e, "position_cost");
    s.traversal_cost = r.realAt(e, "traversal_cost");
    s.next = r.pose(r.at(e, "next"), "next");
    s.path_length = r.realAt(e, "path_length");
    s.t_nbv_s = r.realAt(e, "t_nbv_s");
    s.t_planning_s = r.realAt(e, "t_planning_s");
    s.transit = r.boolean(e, "transit");
    s.far_goal = r.pose(r.at(e, "far_goal"), "far_goal");
    if (e.contains("rule_held")) s.rule_held = r.boolean(e, "rule_held");  // absent before termination.spread
    if (e.contains("spread")) s.spread = r.boolean(e, "spread");
    if (e.contains("stalled")) s.stalled = r.boolean(e, "stalled");  // absent before goals.stall_view
    if (e.contains("stall_view")) s.stall_view = r.boolean(e, "stall_view");  // absent before blocked
    c.scans.push_back(s);
  }
  for (const json& p : r.array(j, "path")) c.path.push_back(r.pose(p, "path"));
  if (c.path.empty()) r.fail("an empty path");
  c.distance_m = r.realAt(j, "distance_m");
  c.next = r.pose(r.at(j, "next"), "next");
  if (!std::isfinite(c.next.x) || !std::isfinite(c.next.y) || !std::isfinite(c.next.yaw))
    r.fail("a next pose that is not finite");
  c.compute_s = r.realAt(j, "compute_s");
  c.nbv_sum_s = r.realAt(j, "nbv_sum_s");
  c.planning_sum_s = r.realAt(j, "planning_sum_s");
  const long long decisions = r.integer(j, "decisions");
  if (decisions < 0 || decisions > 1000000) r.fail("a decision count out of range");
  c.decisions = static_cast<int>(decisions);
  for (const json& k : r.array(j, "last_candidates")) {
    const auto v = r.reals(k, 5, "last_candidates");
    c.last_candidates.push_back({{v[0], v[1], v[2]}, v[3], v[4]});
  }
  const json& m = r.at(j, "mission");
  const json& first = r.at(m, "first_best_utility");
  if (!first.is_null()) c.mission.first_best_utility = r.real(first, "first_best_utility");
  const long long low = r.integer(m, "low_decisions"), circle = r.integer(m, "circle_next");
  if (low < 0 || low > 1000000 || circle < 0 || circle > 1000000) r.fail("a mission counter out of range");
  c.mission.low_decisions = static_cast<int>(low);
  c.mission.circle_next = static_cast<int>(circle);
  const json& goal = r.at(m, "committed_goal");
  if (!goal.is_null()) {
    const auto v = r.reals(goal, 2, "committed_goal");
    c.mission.committed_goal = Eigen::Vector2d(v[0], v[1]);
  }
  if (m.contains("transit_records"))  // absent from checkpoints written before goals.record_progress
    for (const json& t : r.array(m, "transit_records")) {
      const auto v = r.reals(t, 3, "transit_records");
      c.mission.transit_records.push_back({v[0], v[1], v[2]});
    }
  for (const json& w : r.array(m, "unresolved")) {
    if (!w.is_array() || w.size() != 4 || !w[0].is_number_integer() || !w[1].is_number_integer() ||
        !w[2].is_number_integer())
      r.fail("an unresolved weight is not [i, j, k, w]");
    c.mission.unresolved.push_back(
        {{w[0].get<std::int64_t>(), w[1].get<std::int64_t>(), w[2].get<std::int64_t>()}, r.real(w[3], "unresolved")});
  }
  return c;
}

}  // namespace vantage
