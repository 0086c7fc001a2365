// `vantage experiments`: the paper's Table I on the built-in scenes with the baselines (`table1`),
// and a general comparison of planners, gains and configurations over scenes and seeds (`compare`).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "ground_bound_cache.hpp"
#include "mission_run.hpp"
#include "run_record.hpp"
#include "ranks.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/simulation.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/svg.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------
// table1

struct Table1Args {
  std::string out = "results/table1";
  std::string config;
  long long seed = 1;
  int threads = 0;
  int max_scans = 0;
  bool baselines = true;
};

void addTable1Options(CLI::App* table1, Table1Args& a) {
  table1->add_option("--out", a.out, "Output directory (default results/table1)");
  table1->add_option("--config", a.config, "YAML file overriding configuration keys");
  table1->add_option("--seed", a.seed, "Mission seed (default 1)")->check(kNonNegative);
  table1->add_option("--threads", a.threads, "Worker threads (default: all)")->check(CLI::Range(0, 1024));
  table1
      ->add_option("--max-scans", a.max_scans,
                   "Scan budget of every run (default: the paper's n_s + 2 per row)")
      ->check(CLI::Range(1, 100000));
  table1->add_flag("!--no-baselines", a.baselines, "Skip the random and circle baselines");
}

int runTable1(const Table1Args& a) {
  if (Ranks::world().size() > 1)
    throw InputError("'experiments table1' runs as one process; under mpirun use 'experiments compare'");
  struct Paper {
    const char* scene;
    const char* gain;
    double cp, dt;
    int ns;
    const char* tall;
    double tnbv;
  };
  // SPEC §6 (paper Table I, simulation, 150 candidates, 5 cm map).
  const Paper paper[] = {{"car", "oa", 69.69, 35.39, 8, "08:02", 2.70},
                         {"car", "rse", 69.01, 40.18, 10, "10:21", 2.46},
                         {"house", "oa", 59.41, 42.89, 12, "10:06", 3.78},
                         {"house", "rse", 58.98, 44.64, 12, "11:17", 3.65},
                         {"facade", "oa", 95.11, 33.98, 9, "07:44", 17.82},
                         {"facade", "rse", 94.24, 37.82, 9, "08:21", 19.69},
                         {"helicopter", "oa", 83.76, 41.56, 12, "12:26", 5.45},
                         {"helicopter", "rse", 83.01, 43.61, 13, "13:06", 5.20}};
  std::ostringstream md;
  md << "| Object | Planner | IG | c_p % | d_t m | n_s | t_all | t_nbv s | rays/cand. | paper c_p "
        "% | paper d_t m | "
        "paper n_s | paper t_all | paper t_nbv s "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const MissionResult& r, const Paper* p) {
    md << "| " << r.scene << " | " << r.planner << " | " << r.gain << " | " << fmt("%.2f", 100 * r.coverage)
       << " | " << fmt("%.2f", r.distance_m) << " | " << r.scans.size() << " | "
       << formatMinutesSeconds(r.t_all_s) << " | " << fmt("%.2f", r.t_nbv_s) << " | " << r.rays_per_candidate
       << " | ";
    if (p)
      md << fmt("%.2f", p->cp) << " | " << fmt("%.2f", p->dt) << " | " << p->ns << " | " << p->tall << " | "
         << fmt("%.2f", p->tnbv) << " |\n";
    else
      md << "— | — | — | — | — |\n";
    std::cout << md.str().substr(md.str().rfind("| " + r.scene)) << std::flush;
  };
  std::string last_scene;
  const Scene* scene = nullptr;
  std::unique_ptr<Scene> holder;
  for (const auto& p : paper) {
    if (p.scene != last_scene) {
      holder = std::make_unique<Scene>(builtinScene(p.scene));
      scene = holder.get();
      last_scene = p.scene;
    }
    MissionConfig c;
    if (!a.config.empty()) applyMissionConfig(io::ConfigTree::fromFile(a.config), c);
    c.mission.seed = static_cast<std::uint64_t>(a.seed);
    c.mission.threads = a.threads;
    c.mission.ig.gain = kernels::parseGainKind(p.gain);
    // The paper's acceptance: at most its n_s plus two scans (the utility threshold may stop
    // earlier).
    c.mission.max_scans = a.max_scans > 0 ? a.max_scans : p.ns + 2;
    const MissionResult r =
        runOne(*scene, c, (fs::path(a.out) / (std::string(p.scene) + "-" + p.gain + "-nbv")).string(), false);
    row(r, &p);
    if (a.baselines && std::string(p.gain) == "oa") {
      // Baselines at the NBV planner's number of scans, same loop and costs.
      for (PlannerKind kind : {PlannerKind::kRandom, PlannerKind::kCircle}) {
        MissionConfig b = c;
        b.mission.planner = kind;
        b.mission.max_scans = static_cast<int>(r.scans.size());
        b.mission.circle_scans = static_cast<int>(r.scans.size());
        const MissionResult rb = runOne(
            *scene, b, (fs::path(a.out) / (std::string(p.scene) + "-oa-" + plannerKindName(kind))).string(),
            false);
        row(rb, nullptr);
      }
    }
  }
  fs::create_directories(a.out);
  io::writeFileAtomically((fs::path(a.out) / "table1.md").string(), md.str());
  std::cout << "table: " << (fs::path(a.out) / "table1.md").string() << std::endl;
  return 0;
}

// ---------------------------------------------------------------------------------------------------
// compare

struct CompareArgs {
  std::string scenes = "all";
  std::string planners = "nbv,circle,random";
  std::string gains;  // empty: each configuration's own gain
  std::vector<std::string> configs;
  std::string seeds = "1-5";
  int max_scans = 0;  // 0: the configuration's mission.max_scans
  int ceiling = 0;    // 0: no ceiling run
  std::string budgets;  // empty: no fixed-budget circles
  int threads = -1;   // < 0: the configuration's mission.threads
  std::string out = "results/compare";
  bool quiet = false;
  bool bound = true;  // the ground-visible bound per scene, for the normalised coverage
  bool resume = false;  // reuse the runs of `out` finished under the same fingerprint
};

/// The most seeds one comparison takes (a guard against a typo such as 1-100000000).
constexpr std::uint64_t kMaxSeeds = 10000;

/// Comma-separated items, blanks around them dropped; an empty item is an error.
std::vector<std::string> splitList(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    std::string item = text.substr(begin, end - begin);
    const auto first = item.find_first_not_of(" \t");
    item = first == std::string::npos ? std::string()
                                      : item.substr(first, item.find_last_not_of(" \t") - first + 1);
    if (item.empty()) throw InputError(option + ": empty item in '" + text + "'");
    out.push_back(item);
    if (end == text.size()) break;
    begin = end + 1;
  }
  return out;
}

bool parseSeed(const std::string& text, std::uint64_t& v) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  return !text.empty() && r.ec == std::errc() && r.ptr == end;
}

/// "1-5", "1,3,7" or a mix ("1-3,9"): the seeds in the order given, each once.
std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  auto add = [&](std::uint64_t s) {
    if (!seen.insert(s).second) throw InputError("--seeds: seed " + std::to_string(s) + " given twice");
    if (seeds.size() >= kMaxSeeds)
      throw InputError("--seeds: more than " + std::to_string(kMaxSeeds) + " seeds in '" + text + "'");
    seeds.push_back(s);
  };
  for (const auto& item : splitList(text, "--seeds")) {
    const auto dash = item.find('-');
    std::uint64_t lo = 0, hi = 0;
    const bool ok = dash == std::string::npos
                        ? parseSeed(item, lo)
                        : parseSeed(item.substr(0, dash), lo) && parseSeed(item.substr(dash + 1), hi);
    if (!ok)
      throw InputError("--seeds: '" + item +
                       "' is neither a non-negative integer nor a range low-high (e.g. 1-5 or 1,3,7)");
    if (dash == std::string::npos) {
      add(lo);
      continue;
    }
    if (lo > hi) throw InputError("--seeds: range '" + item + "' goes backwards (write it as low-high)");
    if (hi - lo >= kMaxSeeds)
      throw InputError("--seeds: more than " + std::to_string(kMaxSeeds) + " seeds in '" + text + "'");
    for (std::uint64_t k = 0; k <= hi - lo; ++k) add(lo + k);  // counted: hi may be the largest seed
  }
  return seeds;
}

/// Runs the parser on every item of a list, prefixing its error with the option's name; an item given
/// twice is an error.
template <class Parse>
auto parseEach(const std::string& text, const std::string& option, Parse parse) {
  std::vector<decltype(parse(std::string()))> out;
  std::set<std::string> seen;
  for (const auto& item : splitList(text, option)) {
    try {
      out.push_back(parse(item));
    } catch (const InputError& e) {
      throw InputError(option + ": " + e.what());
    }
    if (!seen.insert(item).second) throw InputError(option + ": '" + item + "' given twice");
  }
  return out;
}

/// A file-name-safe form of a label (scene names come from scene files).
std::string fileLabel(const std::string& s) {
  std::string out = s;
  for (char& ch : out)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') ch = '_';
  return out;
}

/// A Markdown table cell: '|' escaped.
std::string mdCell(const std::string& s) {
  std::string out;
  for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

/// One configuration column: its label (the file's stem, or "default"), values and gains.
struct Column {
  std::string label;
  MissionConfig config;
  std::vector<std::string> gains;
};

/// One run of the plan. Baselines (circle, random) come right after the NBV run of the same scene,
/// column, gain and seed, whose number of scans they take.
struct RunSpec {
  std::size_t scene = 0, column = 0;
  std::string gain;
  PlannerKind planner = PlannerKind::kNbv;
  int fixed_scans = 0;  ///< > 0: a circle of this many scans (the ceiling or a budget)
  std::uint64_t seed = 0;
  [[nodiscard]] std::string plannerLabel() const {
    return fixed_scans > 0 ? "circle" + std::to_string(fixed_scans) : plannerKindName(planner);
  }
};

/// What runs.csv keeps of a run.
struct RunRow {
  std::string scene, config, gain, planner;
  std::uint64_t seed = 0;
  double coverage_pct = 0.0, distance_m = 0.0;
  int scans = 0;
  std::string terminated_by;
  double t_nbv_s = 0.0, t_planning_s = 0.0, t_all_s = 0.0;
  std::size_t rays_per_candidate = 0;
  std::size_t collisions = 0;  // walked states whose body touches the scene
  double min_clearance_m = 0.0;
  std::vector<double> coverage_per_scan_pct;
  double bound_pct = std::numeric_limits<double>::quiet_NaN();  // the scene's B (SPEC §4b), when computed
  std::vector<double> walked_per_scan_m;  // distance walked before each scan (0 at the first)
};

constexpr const char* kRunsHeader =
    "scene,config,gain,planner,seed,coverage_pct,distance_m,scans,terminated_by,t_nbv_s,t_planning_s,t_all_s,"
    "rays_per_candidate,collisions,min_clearance_m,coverage_per_scan_pct,bound_pct,normalised_pct,"
    "walked_per_scan_m";

std::string csvRow(const RunRow& r) {
  std::ostringstream o;
  o << csvField(r.scene) << ',' << csvField(r.config) << ',' << r.gain << ',' << r.planner << ',' << r.seed
    << ',' << fmt("%.4f", r.coverage_pct) << ',' << fmt("%.3f", r.distance_m) << ',' << r.scans << ','
    << r.terminated_by << ',' << fmt("%.3f", r.t_nbv_s) << ',' << fmt("%.3f", r.t_planning_s) << ','
    << fmt("%.3f", r.t_all_s) << ',' << r.rays_per_candidate << ',' << r.collisions << ','
    << fmt("%.3f", r.min_clearance_m) << ',';
  for (std::size_t k = 0; k < r.coverage_per_scan_pct.size(); ++k)
    o << (k ? ";" : "") << fmt("%.4f", r.coverage_per_scan_pct[k]);
  o << ',';
  if (std::isfinite(r.bound_pct) && r.bound_pct > 0.0)
    o << fmt("%.4f", r.bound_pct) << ',' << fmt("%.4f", 100.0 * r.coverage_pct / r.bound_pct);
  else
    o << ',';
  o << ',';
  for (std::size_t k = 0; k < r.walked_per_scan_m.size(); ++k)
    o << (k ? ";" : "") << fmt("%.3f", r.walked_per_scan_m[k]);
  return o.str();
}

struct Stats {
  double mean = 0.0, min = 0.0, max = 0.0;
};

template <class Get>
Stats stats(const std::vector<const RunRow*>& rows, Get get) {
  Stats s;
  if (rows.empty()) return s;
  s.min = s.max = get(*rows.front());
  double sum = 0.0;
  for (const RunRow* r : rows) {
    const double v = get(*r);
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(rows.size());
  return s;
}

std::string joinList(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// Everything `compare` runs, resolved and checked before the first run.
struct ComparePlan {
  std::vector<Scene> scenes;
  std::vector<Column> columns;
  std::vector<PlannerKind> planners;  // in the fixed order nbv, circle, random
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> gains;           // every gain of every column, in order of first appearance
  std::vector<std::string> planner_labels;  // nbv, circle, random as run, then circle<N>
  std::vector<RunSpec> runs;
  bool has_nbv = false;
  std::vector<int> budgets;       // --budgets, in increasing order
  std::vector<int> circle_sizes;  // the circles of N scans run: the budgets and the ceiling, each once
  std::vector<double> bound_pct;  // per scene: B in %, NaN without --bound
};

/// --budgets: scan budgets of at least 1, each once, in increasing order.
std::vector<int> parseBudgets(const std::string& text) {
  std::vector<int> out;
  for (const auto& item : splitList(text, "--budgets")) {
    int v = 0;
    const char* end = item.data() + item.size();
    const auto r = std::from_chars(item.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || v < 1 || v > 100000)
      throw InputError("--budgets: '" + item + "' is not a scan budget from 1 to 100000");
    if (std::find(out.begin(), out.end(), v) != out.end())
      throw InputError("--budgets: " + item + " given twice");
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

ComparePlan planCompare(const CompareArgs& a) {
  ComparePlan p;
  // Planners in the fixed order: NBV first, since the baselines take its number of scans.
  const auto planners = parseEach(a.planners, "--planners", parsePlannerKind);
  for (PlannerKind k : {PlannerKind::kNbv, PlannerKind::kCircle, PlannerKind::kRandom})
    if (std::find(planners.begin(), planners.end(), k) != planners.end()) {
      p.planners.push_back(k);
      p.planner_labels.push_back(plannerKindName(k));
    }
  p.has_nbv = p.planners.front() == PlannerKind::kNbv;
  if (!a.budgets.empty()) p.budgets = parseBudgets(a.budgets);
  p.circle_sizes = p.budgets;
  if (a.ceiling > 0 && std::find(p.budgets.begin(), p.budgets.end(), a.ceiling) == p.budgets.end())
    p.circle_sizes.insert(std::upper_bound(p.circle_sizes.begin(), p.circle_sizes.end(), a.ceiling),
                          a.ceiling);
  for (int n : p.circle_sizes) p.planner_labels.push_back("circle" + std::to_string(n));

  std::vector<std::string> explicit_gains;
  if (!a.gains.empty())
    explicit_gains = parseEach(a.gains, "--gains", [](const std::string& g) {
      return std::string(kernels::gainKindName(kernels::parseGainKind(g)));
    });
  p.seeds = parseSeeds(a.seeds);

  // Configurations: each file is one column; an unknown key or a missing file fails here.
  std::map<std::string, std::string> labels;  // file-name form -> label
  auto addColumn = [&](const std::string& label, MissionConfig c) {
    if (const auto [it, added] = labels.emplace(fileLabel(label), label); !added)
      throw InputError("--config: configuration files labelled '" + it->second + "' and '" + label +
                       "' (the label is the file's stem) would share their output folders");
    if (a.threads >= 0) c.mission.threads = a.threads;
    Column col{label, c, explicit_gains};
    if (col.gains.empty()) col.gains.push_back(kernels::gainKindName(c.mission.ig.gain));
    p.columns.push_back(std::move(col));
  };
  if (a.configs.empty()) addColumn("default", MissionConfig{});
  for (const auto& file : a.configs) {
    MissionConfig c;
    applyMissionConfig(io::ConfigTree::fromFile(file), c);
    addColumn(fs::path(file).stem().string(), c);
  }
  for (const auto& col : p.columns)
    for (const auto& g : col.gains)
      if (std::find(p.gains.begin(), p.gains.end(), g) == p.gains.end()) p.gains.push_back(g);

  // Scenes: loading checks names and files (and builds each scene once for all its runs).
  // `all`: every built-in scene but the yard, a site for the scale benchmarks where a default decision
  // takes about half a minute (five seeds of its missions would take hours); naming it runs it.
  std::vector<std::string> names;
  if (a.scenes == "all") {
    for (const auto& n : builtinSceneNames())
      if (n != "yard") names.push_back(n);
  } else {
    // A collection's name (`corpus`, `held_out`) stands for each of its scenes.
    const auto collections = sceneCollectionNames();
    for (const auto& n : parseEach(a.scenes, "--scenes", [](const std::string& s) { return s; })) {
      if (std::find(collections.begin(), collections.end(), n) == collections.end()) {
        names.push_back(n);
        continue;
      }
      for (const auto& member : sceneCollection(n)) names.push_back(member);
    }
  }
  std::map<std::string, std::string> scene_names;  // file-name form -> name
  for (const auto& n : names) {
    try {
      p.scenes.push_back(loadScene(n));
    } catch (const InputError& e) {
      throw InputError(std::string("--scenes: ") + e.what());
    }
    const std::string& name = p.scenes.back().name();
    if (const auto [it, added] = scene_names.emplace(fileLabel(name), name); !added)
      throw InputError("--scenes: scenes named '" + it->second + "' and '" + name +
                       "' would share their output files");
  }

  for (std::size_t s = 0; s < p.scenes.size(); ++s)
    for (std::size_t c = 0; c < p.columns.size(); ++c) {
      for (const auto& g : p.columns[c].gains)
        for (std::uint64_t seed : p.seeds)
          for (PlannerKind k : p.planners) p.runs.push_back({s, c, g, k, 0, seed});
      for (int n : p.circle_sizes)
        for (std::uint64_t seed : p.seeds)
          p.runs.push_back({s, c, p.columns[c].gains.front(), PlannerKind::kCircle, n, seed});
    }
  return p;
}

/// The mission configuration of one run; `nbv_scans` is the scans of the NBV run it compares with (0:
/// none).
MissionConfig runConfig(const CompareArgs& a, const Column& col, const RunSpec& spec, int nbv_scans) {
  MissionConfig c = col.config;
  c.mission.seed = spec.seed;
  c.mission.ig.gain = kernels::parseGainKind(spec.gain);
  c.mission.planner = spec.planner;
  if (a.max_scans > 0) c.mission.max_scans = a.max_scans;
  if (spec.fixed_scans > 0) {
    c.mission.max_scans = spec.fixed_scans;
    c.mission.circle_scans = spec.fixed_scans;
  } else if (spec.planner != PlannerKind::kNbv) {
    // Baselines at the same number of scans as the NBV run (or the scan budget without one).
    if (nbv_scans > 0) c.mission.max_scans = nbv_scans;
    c.mission.circle_scans = c.mission.max_scans;
  }
  return c;
}

/// A run's mission time without its computation (SPEC §4b): walking at the configured speed plus the
/// scan actions, s; `scans` of them (all by default), with the walk before the last of those.
double moveTime(const RunRow& r, const MissionOptions& o, std::size_t scans = std::numeric_limits<std::size_t>::max()) {
  if (scans >= r.walked_per_scan_m.size() || r.walked_per_scan_m.empty())
    return r.distance_m / o.walk_speed + static_cast<double>(r.scans) * o.scan_duration;
  return r.walked_per_scan_m[scans - 1] / o.walk_speed + static_cast<double>(scans) * o.scan_duration;
}

/// "h:mm:ss" of a time in seconds.
std::string hms(double s) {
  const auto t = static_cast<long>(std::lround(s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

std::string summaryMarkdown(const ComparePlan& p, const std::vector<RunRow>& rows, int ceiling) {
  std::vector<std::string> scene_names, column_labels, seed_names;
  for (const auto& s : p.scenes) scene_names.push_back(s.name());
  for (const auto& c : p.columns) column_labels.push_back(c.label);
  for (auto s : p.seeds) seed_names.push_back(std::to_string(s));
  const std::string ceiling_label = ceiling > 0 ? "circle" + std::to_string(ceiling) : "";

  auto select = [&](const std::string& scene, const std::string& planner, const std::string& gain,
                    const std::string& config) {
    std::vector<const RunRow*> out;
    for (const auto& r : rows)
      if (r.scene == scene && r.planner == planner && r.config == config && (gain.empty() || r.gain == gain))
        out.push_back(&r);
    return out;
  };

  std::ostringstream md;
  md << "# Planner comparison\n\n"
     << "Scenes: " << joinList(scene_names) << ". Configurations: " << joinList(column_labels)
     << ". Gains: " << joinList(p.gains) << ". Planners: " << joinList(p.planner_labels)
     << ". Seeds: " << joinList(seed_names) << ".\n\n"
     << "The circle and random baselines ran at the number of scans of the NBV run with the same scene, "
        "configuration, gain and seed"
     << (p.has_nbv ? "" : " (no NBV run here: at the scan budget)") << ".";
  if (ceiling > 0)
    md << " `" << ceiling_label << "` is a circle of " << ceiling
       << " scans per scene, configuration and seed, the coverage a ground robot reaches in practice; it ran "
          "with the configuration's first gain, which does not steer it.";
  md << "\n\nc_p: final coverage (%); d_t: distance walked (m); n_s: scans; t_nbv: mean decision time of a "
        "run "
        "(s, measured: the only numbers here that change between repetitions). Mean, min and max over the "
        "seeds. Rows are ordered by scene, then planner (nbv, circle, random, circleN), then gain, then "
        "configuration, each as given on the command line.\n\n"
     << "| scene | planner | gain | config | runs | c_p mean | c_p min | c_p max | d_t mean | d_t min | d_t "
        "max "
        "| n_s mean | n_s min | n_s max | t_nbv mean | t_nbv min | t_nbv max |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& scene : scene_names)
    for (const auto& planner : p.planner_labels)
      for (const auto& gain : p.gains)
        for (const auto& config : column_labels) {
          const auto sel = select(scene, planner, gain, config);
          if (sel.empty()) continue;
          const Stats cp = stats(sel, [](const RunRow& r) { return r.coverage_pct; });
          const Stats dt = stats(sel, [](const RunRow& r) { return r.distance_m; });
          const Stats ns = stats(sel, [](const RunRow& r) { return static_cast<double>(r.scans); });
          const Stats tn = stats(sel, [](const RunRow& r) { return r.t_nbv_s; });
          md << "| " << mdCell(scene) << " | " << planner << " | " << gain << " | " << mdCell(config) << " | "
             << sel.size();
          for (const Stats& s : {cp, dt})
            md << " | " << fmt("%.2f", s.mean) << " | " << fmt("%.2f", s.min) << " | " << fmt("%.2f", s.max);
          md << " | " << fmt("%.2f", ns.mean) << " | " << fmt("%.0f", ns.min) << " | " << fmt("%.0f", ns.max);
          md << " | " << fmt("%.3f", tn.mean) << " | " << fmt("%.3f", tn.min) << " | " << fmt("%.3f", tn.max)
             << " |\n";
        }

  const bool has_circle =
      std::find(p.planners.begin(), p.planners.end(), PlannerKind::kCircle) != p.planners.end();
  const bool has_random =
      std::find(p.planners.begin(), p.planners.end(), PlannerKind::kRandom) != p.planners.end();
  if (p.has_nbv && has_circle) {
    const std::string ceiling_name = ceiling > 0 ? ceiling_label : "ceiling";
    md << "\n## Verdict\n\nMean c_p (%) over the seeds per scene, configuration and gain. The last column is "
          "the share of the gap between random and the "
       << ceiling_name
       << " circle that NBV closes: 0 is no better than random, 1 reaches the ceiling; — where a run is "
          "missing "
          "or the two are equal.\n\n"
       << "| scene | config | gain | nbv c_p | circle c_p | random c_p | " << ceiling_name
       << " c_p | nbv − circle | (nbv − random) / (" << ceiling_name << " − random) |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    auto meanOf = [&](const std::vector<const RunRow*>& sel) {
      return stats(sel, [](const RunRow& r) { return r.coverage_pct; }).mean;
    };
    for (const auto& scene : scene_names)
      for (const auto& gain : p.gains)
        for (const auto& column : p.columns) {
          if (std::find(column.gains.begin(), column.gains.end(), gain) == column.gains.end()) continue;
          const double nbv = meanOf(select(scene, "nbv", gain, column.label));
          const double circle = meanOf(select(scene, "circle", gain, column.label));
          md << "| " << mdCell(scene) << " | " << mdCell(column.label) << " | " << gain << " | "
             << fmt("%.2f", nbv) << " | " << fmt("%.2f", circle) << " | ";
          double random = 0.0, top = 0.0;
          if (has_random) {
            random = meanOf(select(scene, "random", gain, column.label));
            md << fmt("%.2f", random) << " | ";
          } else {
            md << "— | ";
          }
          if (ceiling > 0) {
            top = meanOf(select(scene, ceiling_label, "", column.label));
            md << fmt("%.2f", top) << " | ";
          } else {
            md << "— | ";
          }
          md << fmt("%+.2f", nbv - circle) << " | ";
          if (has_random && ceiling > 0 && top != random)
            md << fmt("%.2f", (nbv - random) / (top - random)) << " |\n";
          else
            md << "— |\n";
        }
  }
  if (p.has_nbv && has_circle) {
    md << "\n## Normalised coverage and the cost of a mission\n\nB: the ground-visible bound (SPEC §4b, "
          "`vantage scene bound`): the share of the surface some standing pose sees at all; c_p / B is the "
          "normalised coverage (a mean over the seeds). d_t: metres walked; t: walking at the configured "
          "speed plus the scan actions, without computation (h:mm:ss); NBV / circle: the ratio of the "
          "means, the circle at the NBV's number of scans. The last column is the time a circle of N "
          "scans takes to reach the NBV's mean final c_p, from the `--budgets` circles (linear between "
          "the two budgets around it; \"not reached\" when no budget does; — without budgets).\n\n"
       << "| scene | config | gain | B % | nbv c_p / B | circle c_p / B | nbv d_t | circle d_t | d_t ratio | "
          "nbv t | circle t | t ratio | circle t to nbv c_p |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t si = 0; si < scene_names.size(); ++si) {
      const std::string& scene = scene_names[si];
      const double bound = p.bound_pct.size() > si ? p.bound_pct[si] : std::numeric_limits<double>::quiet_NaN();
      for (const auto& gain : p.gains)
        for (const auto& column : p.columns) {
          if (std::find(column.gains.begin(), column.gains.end(), gain) == column.gains.end()) continue;
          const MissionOptions& o = column.config.mission;
          const auto nbv = select(scene, "nbv", gain, column.label);
          const auto circle = select(scene, "circle", gain, column.label);
          if (nbv.empty() || circle.empty()) continue;
          const double nbv_cp = stats(nbv, [](const RunRow& r) { return r.coverage_pct; }).mean;
          const double circle_cp = stats(circle, [](const RunRow& r) { return r.coverage_pct; }).mean;
          const double nbv_d = stats(nbv, [](const RunRow& r) { return r.distance_m; }).mean;
          const double circle_d = stats(circle, [](const RunRow& r) { return r.distance_m; }).mean;
          const double nbv_t = stats(nbv, [&](const RunRow& r) { return moveTime(r, o); }).mean;
          const double circle_t = stats(circle, [&](const RunRow& r) { return moveTime(r, o); }).mean;
          const bool has_bound = std::isfinite(bound) && bound > 0.0;
          md << "| " << mdCell(scene) << " | " << mdCell(column.label) << " | " << gain << " | "
             << (has_bound ? fmt("%.2f", bound) : "—") << " | "
             << (has_bound ? fmt("%.2f", 100.0 * nbv_cp / bound) : "—") << " | "
             << (has_bound ? fmt("%.2f", 100.0 * circle_cp / bound) : "—") << " | " << fmt("%.1f", nbv_d) << " | "
             << fmt("%.1f", circle_d) << " | " << (circle_d > 0.0 ? fmt("%.2f", nbv_d / circle_d) : "—") << " | "
             << hms(nbv_t) << " | " << hms(circle_t) << " | "
             << (circle_t > 0.0 ? fmt("%.2f", nbv_t / circle_t) : "—") << " | ";
          // The circles of the budgets: (mean c_p, mean t) in increasing budgets.
          std::vector<std::pair<double, double>> curve;
          for (int budget : p.budgets) {
            const auto sel = select(scene, "circle" + std::to_string(budget), "", column.label);
            if (sel.empty()) continue;
            curve.emplace_back(stats(sel, [](const RunRow& r) { return r.coverage_pct; }).mean,
                               stats(sel, [&](const RunRow& r) { return moveTime(r, o); }).mean);
          }
          if (curve.empty()) {
            md << "— |\n";
            continue;
          }
          std::string reached = "not reached";
          for (std::size_t k = 0; k < curve.size(); ++k) {
            if (curve[k].first < nbv_cp) continue;
            double t = curve[k].second;
            if (k > 0 && curve[k].first > curve[k - 1].first) {
              const double f = (nbv_cp - curve[k - 1].first) / (curve[k].first - curve[k - 1].first);
              t = curve[k - 1].second + std::clamp(f, 0.0, 1.0) * (curve[k].second - curve[k - 1].second);
            }
            reached = hms(t);
            break;
          }
          md << reached << " |\n";
        }
    }
  }
  if (p.has_nbv && !p.budgets.empty()) {
    md << "\n## Fixed budgets\n\nWith a budget of N scans the NBV covers what its first N scans cover: it "
          "does not plan for its budget, so a mission of N scans takes those (a run that ended earlier keeps "
          "its final coverage, and is counted under \"ended before\"). Against `circleN`, a circle of N "
          "scans, seed by seed; mean c_p (%) over the seeds, and the seeds where the NBV covers more.\n\n"
       << "| scene | config | gain | budget | runs | nbv c_p | circle c_p | nbv − circle | nbv wins | nbv "
          "ended before |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    auto find = [&](const std::string& scene, const std::string& planner, const std::string& gain,
                    const std::string& config, std::uint64_t seed) -> const RunRow* {
      for (const auto& r : rows)
        if (r.scene == scene && r.planner == planner && r.config == config && r.seed == seed &&
            (gain.empty() || r.gain == gain))
          return &r;
      return nullptr;
    };
    for (const auto& scene : scene_names)
      for (const auto& gain : p.gains)
        for (const auto& column : p.columns) {
          if (std::find(column.gains.begin(), column.gains.end(), gain) == column.gains.end()) continue;
          for (int budget : p.budgets) {
            const std::string circle_label = "circle" + std::to_string(budget);
            double nbv_sum = 0.0, circle_sum = 0.0;
            int runs = 0, wins = 0, ended = 0;
            for (std::uint64_t seed : p.seeds) {
              const RunRow* n = find(scene, "nbv", gain, column.label, seed);
              const RunRow* c = find(scene, circle_label, "", column.label, seed);
              if (!n || !c) continue;
              const auto& per = n->coverage_per_scan_pct;
              const double at = per.empty() ? n->coverage_pct
                                            : per[std::min(per.size(), static_cast<std::size_t>(budget)) - 1];
              ++runs;
              nbv_sum += at;
              circle_sum += c->coverage_pct;
              if (at > c->coverage_pct) ++wins;
              if (n->scans < budget) ++ended;
            }
            if (runs == 0) continue;
            const double nbv = nbv_sum / runs, circle = circle_sum / runs;
            md << "| " << mdCell(scene) << " | " << mdCell(column.label) << " | " << gain << " | " << budget
               << " | " << runs << " | " << fmt("%.2f", nbv) << " | " << fmt("%.2f", circle) << " | "
               << fmt("%+.2f", nbv - circle) << " | " << wins << " | " << ended << " |\n";
          }
        }
  }
  return md.str();
}

/// Mean coverage against scan index over runs; a run that ended early keeps its final coverage.
std::vector<std::pair<double, double>> meanCurve(const std::vector<const RunRow*>& rows) {
  std::size_t n = 0;
  for (const RunRow* r : rows) n = std::max(n, r->coverage_per_scan_pct.size());
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k < n; ++k) {
    double sum = 0.0;
    for (const RunRow* r : rows) {
      const auto& c = r->coverage_per_scan_pct;
      sum += c.empty() ? 0.0 : c[std::min(k, c.size() - 1)];
    }
    out.emplace_back(static_cast<double>(k + 1), sum / static_cast<double>(rows.size()));
  }
  return out;
}

/// Mean (mission time in minutes, coverage) at each scan index over runs; a run that ended early keeps
/// its final time and coverage.
std::vector<std::pair<double, double>> meanTimedCurve(const std::vector<const RunRow*>& rows,
                                                      const MissionOptions& o) {
  std::size_t n = 0;
  for (const RunRow* r : rows) n = std::max(n, r->coverage_per_scan_pct.size());
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k < n; ++k) {
    double t = 0.0, c = 0.0;
    for (const RunRow* r : rows) {
      const auto& per = r->coverage_per_scan_pct;
      if (per.empty()) continue;
      const std::size_t at = std::min(k, per.size() - 1);
      c += per[at];
      t += moveTime(*r, o, at + 1) / 60.0;
    }
    out.emplace_back(t / static_cast<double>(rows.size()), c / static_cast<double>(rows.size()));
  }
  return out;
}

/// Writes coverage_<scene>[-<config>][-<gain>].svg and coverage_time_<...>.svg (the suffixes when there are several); returns the
/// files.
std::vector<fs::path> writeCoverageCharts(const ComparePlan& p, const std::vector<RunRow>& rows, int ceiling,
                                          const fs::path& out) {
  const std::string ceiling_label = ceiling > 0 ? "circle" + std::to_string(ceiling) : "";
  std::string seeds;
  for (auto s : p.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  std::vector<fs::path> files;
  for (const auto& scene : p.scenes)
    for (const auto& column : p.columns)
      for (const auto& gain : column.gains) {
        // One line per planner (the ceiling dashed), each the mean curve of its runs.
        const auto planSeries = [&](const auto& curve) {
          std::vector<io::ChartSeries> out;
          for (std::size_t i = 0; i < p.planner_labels.size(); ++i) {
            const std::string& planner = p.planner_labels[i];
            const bool is_ceiling = planner == ceiling_label;
            // A budget's circle is one point of the line of budgets below, not a curve of its own.
            const bool is_budget = std::any_of(p.budgets.begin(), p.budgets.end(),
                                               [&](int n) { return planner == "circle" + std::to_string(n); });
            if (is_budget && !is_ceiling) continue;
            std::vector<const RunRow*> sel;
            for (const auto& r : rows)
              if (r.scene == scene.name() && r.config == column.label && r.planner == planner &&
                  (is_ceiling || r.gain == gain))
                sel.push_back(&r);
            if (sel.empty()) continue;
            out.push_back({planner + (is_ceiling ? " (ceiling)" : ""), io::categoricalColour(i), curve(sel),
                           is_ceiling ? "6 4" : ""});
          }
          return out;
        };
        std::vector<io::ChartSeries> series = planSeries([](const auto& sel) { return meanCurve(sel); });
        if (!p.budgets.empty()) {
          std::vector<std::pair<double, double>> points;  // (N, mean c_p of the circles of N)
          for (int budget : p.budgets) {
            std::vector<const RunRow*> sel;
            for (const auto& r : rows)
              if (r.scene == scene.name() && r.config == column.label &&
                  r.planner == "circle" + std::to_string(budget))
                sel.push_back(&r);
            if (!sel.empty())
              points.emplace_back(budget, stats(sel, [](const RunRow& r) { return r.coverage_pct; }).mean);
          }
          if (!points.empty())
            series.push_back({"circle of N scans (N = the budget)",
                              io::categoricalColour(p.planner_labels.size()), points, "2 3"});
        }
        std::string name = "coverage_" + fileLabel(scene.name());
        std::string title = "Coverage of " + scene.name() + " against scans";
        if (p.columns.size() > 1) name += "-" + fileLabel(column.label);
        if (p.gains.size() > 1) name += "-" + gain;
        title += " (" + column.label + ", " + gain + ")";
        const fs::path file = out / (name + ".svg");
        io::writeFileAtomically(
            file.string(),
            io::lineChartSvg(
                title, "scan", "coverage c_p (%)", series, 0.0, 100.0,
                "Mean over seeds " + seeds + "; a run that ended early keeps its final coverage at later scans."));
        files.push_back(file);

        // The same runs against mission time (walking + scan actions, minutes): the cost of each point.
        const MissionOptions& o = column.config.mission;
        const std::vector<io::ChartSeries> timed =
            planSeries([&](const auto& sel) { return meanTimedCurve(sel, o); });
        const fs::path timed_file = out / ("coverage_time" + name.substr(std::string("coverage").size()) + ".svg");
        io::writeFileAtomically(
            timed_file.string(),
            io::lineChartSvg("Coverage of " + scene.name() + " against mission time (" + column.label + ", " +
                                 gain + ")",
                             "mission time, min (walking + scans)", "coverage c_p (%)", timed, 0.0, 100.0,
                             "Mean over seeds " + seeds + " of the time and the coverage at each scan; walking at " +
                                 fmt("%.2f", o.walk_speed) + " m/s, " + fmt("%.0f", o.scan_duration) +
                                 " s a scan; computation not counted."));
        files.push_back(timed_file);
      }
  return files;
}

void createDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw FileError("cannot create output directory '" + dir.string() + "'" +
                    (ec ? ": " + ec.message() : std::string()));
}

/// Sets up (without running) a mission of every configuration, and its ceiling, so that an option
/// value the mission refuses (e.g. a scan budget of 0 in a file) fails before any run; and checks that
/// every scene has ground under its start pose.
void checkMissions(const CompareArgs& a, const ComparePlan& p) {
  std::set<std::pair<std::size_t, bool>> seen;
  for (const RunSpec& spec : p.runs)
    if (seen.insert({spec.column, spec.fixed_scans > 0}).second) {
      const MissionConfig c = runConfig(a, p.columns[spec.column], spec, 0);
      const SimulatedMission probe(p.scenes[spec.scene], c.mission, c.lidar);
    }
  for (const Scene& s : p.scenes)
    if (!std::isfinite(s.groundHeight(s.startPose().x, s.startPose().y)))
      throw InputError("--scenes: scene '" + s.name() + "' has no ground under its start pose");
}

// A run's measured fields, as bytes for the gather to rank 0 (the labels come from the plan).
void appendBytes(std::string& b, const void* data, std::size_t n) {
  b.append(static_cast<const char*>(data), n);
}
template <class T>
void put(std::string& b, T v) {
  appendBytes(b, &v, sizeof v);
}
template <class T>
T take(const std::string& b, std::size_t& at) {
  if (at + sizeof(T) > b.size()) throw std::runtime_error("experiments compare: truncated run record");
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

void encodeRun(std::string& b, std::uint64_t index, const RunRow& r) {
  put(b, index);
  put(b, r.coverage_pct);
  put(b, r.distance_m);
  put(b, static_cast<std::int64_t>(r.scans));
  put(b, r.t_nbv_s);
  put(b, r.t_planning_s);
  put(b, r.t_all_s);
  put(b, static_cast<std::uint64_t>(r.rays_per_candidate));
  put(b, static_cast<std::uint64_t>(r.collisions));
  put(b, r.min_clearance_m);
  put(b, static_cast<std::uint64_t>(r.terminated_by.size()));
  b += r.terminated_by;
  put(b, static_cast<std::uint64_t>(r.coverage_per_scan_pct.size()));
  for (const double c : r.coverage_per_scan_pct) put(b, c);
  put(b, static_cast<std::uint64_t>(r.walked_per_scan_m.size()));
  for (const double d : r.walked_per_scan_m) put(b, d);
}

/// Reads one record into rows[index] (whose labels are already set); returns the index.
std::size_t decodeRun(const std::string& b, std::size_t& at, std::vector<RunRow>& rows) {
  const auto index = static_cast<std::size_t>(take<std::uint64_t>(b, at));
  if (index >= rows.size()) throw std::runtime_error("experiments compare: bad run index in a record");
  RunRow& r = rows[index];
  r.coverage_pct = take<double>(b, at);
  r.distance_m = take<double>(b, at);
  r.scans = static_cast<int>(take<std::int64_t>(b, at));
  r.t_nbv_s = take<double>(b, at);
  r.t_planning_s = take<double>(b, at);
  r.t_all_s = take<double>(b, at);
  r.rays_per_candidate = static_cast<std::size_t>(take<std::uint64_t>(b, at));
  r.collisions = static_cast<std::size_t>(take<std::uint64_t>(b, at));
  r.min_clearance_m = take<double>(b, at);
  const auto n_term = static_cast<std::size_t>(take<std::uint64_t>(b, at));
  if (at + n_term > b.size()) throw std::runtime_error("experiments compare: truncated run record");
  r.terminated_by = b.substr(at, n_term);
  at += n_term;
  r.coverage_per_scan_pct.resize(static_cast<std::size_t>(take<std::uint64_t>(b, at)));
  for (double& c : r.coverage_per_scan_pct) c = take<double>(b, at);
  r.walked_per_scan_m.resize(static_cast<std::size_t>(take<std::uint64_t>(b, at)));
  for (double& d : r.walked_per_scan_m) d = take<double>(b, at);
  return index;
}

/// What runs.csv keeps of a finished run.
RunRow runRow(const MissionResult& r, const Scene& scene, const Column& col, const RunSpec& spec,
              const std::string& label, double bound_pct) {
  RunRow row{scene.name(),
             col.label,
             spec.gain,
             label,
             spec.seed,
             100.0 * r.coverage,
             r.distance_m,
             static_cast<int>(r.scans.size()),
             r.terminated_by,
             r.t_nbv_s,
             r.t_planning_s,
             r.t_all_s,
             r.rays_per_candidate,
             r.collisions,
             r.min_clearance_m,
             {},
             bound_pct,
             {}};
  for (const auto& s : r.scans) row.coverage_per_scan_pct.push_back(100.0 * s.coverage);
  double walked = 0.0;
  for (const auto& s : r.scans) {
    row.walked_per_scan_m.push_back(walked);
    walked += s.path_length;
  }
  return row;
}

int runCompare(const CompareArgs& a) {
  // Everything is checked before the first run.
  ComparePlan p = planCompare(a);
  checkMissions(a, p);
  // B per scene (SPEC §4b), computed once and cached (`vantage scene bound`).
  p.bound_pct.assign(p.scenes.size(), std::numeric_limits<double>::quiet_NaN());
  if (a.bound)
    for (std::size_t s = 0; s < p.scenes.size(); ++s) {
      GroundBoundOptions o;
      o.threads = a.threads >= 0 ? a.threads : p.columns.front().config.mission.threads;
      p.bound_pct[s] = 100.0 * groundBoundJson(p.scenes[s], o).at("bound").get<double>();
    }
  const fs::path out(a.out);
  createDirectory(out / "runs");
  const fs::path csv_path = out / "runs.csv";
  // Under mpirun the runs are shared out by their (scene, configuration, gain, seed): the NBV run and
  // the baselines that take its number of scans stay on one rank, and rank r takes the groups
  // [r·g/N, (r+1)·g/N) in plan order. Each rank writes its runs' directories; rank 0 gathers what
  // runs.csv keeps of every run and writes the tables and charts, the same as one process apart
  // from the measured times.
  const Ranks& ranks = Ranks::world();
  std::vector<std::size_t> group_of(p.runs.size());
  {
    std::map<std::tuple<std::size_t, std::size_t, std::string, std::uint64_t>, std::size_t> groups;
    for (std::size_t i = 0; i < p.runs.size(); ++i) {
      const RunSpec& s = p.runs[i];
      group_of[i] = groups.emplace(std::make_tuple(s.scene, s.column, s.gain, s.seed), groups.size()).first->second;
    }
  }
  const std::size_t group_count = p.runs.empty() ? 0 : *std::max_element(group_of.begin(), group_of.end()) + 1;
  const auto [group_begin, group_end] = ranks.block(group_count);
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < p.runs.size(); ++i)
    if (group_of[i] >= group_begin && group_of[i] < group_end) mine.push_back(i);
  // Rewritten whole after every run: a reader sees the finished runs, never half a row. Under
  // mpirun, written once by rank 0 at the end.
  std::string csv = std::string(kRunsHeader) + "\n";
  if (ranks.root()) io::writeFileAtomically(csv_path.string(), csv);

  std::size_t gain_count = 0;
  for (const auto& c : p.columns) gain_count += c.gains.size();
  if (!a.quiet && ranks.root())
    std::cout << "vantage experiments compare: " << p.scenes.size() << " scene(s) x " << p.columns.size()
              << " configuration(s) x " << gain_count << " gain column(s) x " << p.seeds.size()
              << " seed(s), planners " << joinList(p.planner_labels) << ": " << p.runs.size()
              << " runs, output " << out.string()
              << (ranks.size() > 1 ? " (" + std::to_string(ranks.size()) + " ranks)" : std::string()) << std::endl;

  std::vector<RunRow> rows(p.runs.size());
  std::string records;  // this rank's runs, for rank 0
  // (scene, column, gain, seed) -> scans of its NBV run
  std::map<std::tuple<std::size_t, std::size_t, std::string, std::uint64_t>, int> nbv_scans;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t done = 0; done < mine.size(); ++done) {
    const std::size_t i = mine[done];
    const RunSpec& spec = p.runs[i];
    const Scene& scene = p.scenes[spec.scene];
    const Column& col = p.columns[spec.column];
    const auto key = std::make_tuple(spec.scene, spec.column, spec.gain, spec.seed);
    const auto found = nbv_scans.find(key);
    const MissionConfig c = runConfig(a, col, spec, found == nbv_scans.end() ? 0 : found->second);
    const std::string label = spec.plannerLabel();
    const fs::path dir = out / "runs" /
                         (fileLabel(scene.name()) + "-" + fileLabel(col.label) + "-" + spec.gain + "-" +
                          label + "-s" + std::to_string(spec.seed));
    const auto t_run = std::chrono::steady_clock::now();
    const std::uint64_t fingerprint = runFingerprint(scene, c);
    RunRow row;
    bool reused = false;
    if (a.resume)
      if (const auto record = readRunRecord(dir.string(), fingerprint)) {
        std::vector<RunRow> one(1);
        std::size_t at = 0;
        try {
          (void)decodeRun(*record, at, one);
          reused = at == record->size();
        } catch (const std::runtime_error&) {
          reused = false;  // a damaged record: run again
        }
        if (reused) {
          row = std::move(one[0]);
          row.scene = scene.name();
          row.config = col.label;
          row.gain = spec.gain;
          row.planner = label;
          row.seed = spec.seed;
          row.bound_pct = p.bound_pct[spec.scene];
        }
      }
    if (!reused) {
      const MissionResult r = runOne(scene, c, dir.string(), false, nullptr, p.bound_pct[spec.scene] / 100.0);
      row = runRow(r, scene, col, spec, label, p.bound_pct[spec.scene]);
      std::string record;
      encodeRun(record, 0, row);
      writeRunRecord(dir.string(), fingerprint, record);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    if (spec.planner == PlannerKind::kNbv && spec.fixed_scans == 0) nbv_scans[key] = row.scans;

    if (ranks.size() == 1) {
      csv += csvRow(row) + "\n";
      io::writeFileAtomically(csv_path.string(), csv);
    } else {
      encodeRun(records, i, row);
    }
    rows[i] = std::move(row);

    if (!a.quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double left =
          elapsed / static_cast<double>(done + 1) * static_cast<double>(mine.size() - done - 1);
      if (ranks.size() > 1) std::cout << "rank " << ranks.rank() << ": ";
      std::cout << '[' << done + 1 << '/' << mine.size() << "] " << scene.name() << ' ' << col.label << ' '
                << spec.gain << ' ' << label << " seed " << spec.seed << ": c_p "
                << fmt("%.2f", row.coverage_pct) << " %, " << row.scans << " scans, "
                << (reused ? std::string("reused") : fmt("%.1f", wall) + " s");
      if (done + 1 < mine.size()) std::cout << ", about " << formatMinutesSeconds(left) << " left";
      std::cout << std::endl;
    }
  }

  if (ranks.size() > 1) {
    const std::vector<std::string> all = ranks.gather(records);
    if (!ranks.root()) return 0;
    for (std::size_t i = 0; i < p.runs.size(); ++i) {  // the labels, as the runs set them
      const RunSpec& spec = p.runs[i];
      rows[i].scene = p.scenes[spec.scene].name();
      rows[i].config = p.columns[spec.column].label;
      rows[i].gain = spec.gain;
      rows[i].planner = spec.plannerLabel();
      rows[i].seed = spec.seed;
      rows[i].bound_pct = p.bound_pct[spec.scene];
    }
    for (const std::string& b : all)
      for (std::size_t at = 0; at < b.size();) (void)decodeRun(b, at, rows);
    for (const RunRow& row : rows) csv += csvRow(row) + "\n";
    io::writeFileAtomically(csv_path.string(), csv);
  }

  const fs::path summary_path = out / "summary.md";
  io::writeFileAtomically(summary_path.string(), summaryMarkdown(p, rows, a.ceiling));
  const auto charts = writeCoverageCharts(p, rows, a.ceiling, out);
  std::cout << "runs: " << csv_path.string() << "\nsummary: " << summary_path.string() << "\ncharts:";
  for (const auto& f : charts) std::cout << ' ' << f.filename().string();
  std::cout << std::endl;
  return 0;
}

void addCompareOptions(CLI::App* compare, CompareArgs& a) {
  compare->add_option("--scenes", a.scenes,
                      "Comma-separated built-in scene names, scene collections (corpus, held_out) or "
                      "their scenes (corpus/bus), scene files, or 'all' (default: every built-in scene "
                      "but the yard)");
  compare->add_option("--planners", a.planners,
                      "Comma-separated planners of nbv, circle, random (default all three)");
  compare->add_option("--gains", a.gains,
                      "Comma-separated gains of oa, rse, uv, rsv (default: each configuration's own gain)");
  compare->add_option("--config", a.configs,
                      "YAML configuration file; repeat for several configuration columns, each labelled by "
                      "its file stem (default: one column of defaults, 'default')");
  compare->add_option("--seeds", a.seeds, "Seeds as a range or a list: 1-5, 1,3,7 or 1-3,9 (default 1-5)");
  compare
      ->add_option("--max-scans", a.max_scans,
                   "Scan budget of the NBV runs, and of the baselines when nbv is not run (default: the "
                   "configuration's mission.max_scans)")
      ->check(CLI::Range(1, 100000));
  compare
      ->add_option("--ceiling", a.ceiling,
                   "Also run a circle of N scans per scene, configuration and seed (planner circleN): the "
                   "practical coverage ceiling")
      ->check(CLI::Range(1, 100000));
  compare->add_option(
      "--budgets", a.budgets,
      "Comma-separated scan budgets: for each N a circle of N scans per scene, configuration and "
      "seed (planner circleN), set in summary.md against the NBV's first N scans");
  compare->add_option("--threads", a.threads, "Worker threads (default: all); outputs do not depend on it")
      ->check(CLI::Range(0, 1024));
  compare->add_option("--out", a.out, "Output directory (default results/compare)");
  compare->add_flag("--quiet", a.quiet, "No line per finished run");
  compare->add_flag("--resume", a.resume,
                    "Reuse the runs a previous call finished in --out where the program, the scene and the run's "
                    "configuration are the same (a fingerprint in each run's directory); run the others");
  compare->add_flag("!--no-bound", a.bound,
                    "Skip each scene's ground-visible bound (`vantage scene bound`, cached): no normalised "
                    "coverage");
}

}  // namespace

Command addExperimentsCommand(CLI::App& root) {
  auto* app = root.add_subcommand("experiments", "Reproduce the paper's experiments and compare planners");
  app->require_subcommand(1);
  auto* table1 =
      app->add_subcommand("table1", "Table I: the four built-in paper scenes x {OA, RSE}, plus baselines");
  auto* compare = app->add_subcommand(
      "compare",
      "Every scene x configuration x gain x seed with each planner; baselines at the NBV run's number of "
      "scans; writes runs.csv, summary.md and coverage charts");
  auto t = std::make_shared<Table1Args>();
  auto c = std::make_shared<CompareArgs>();
  addTable1Options(table1, *t);
  addCompareOptions(compare, *c);
  return {app, [table1, t, c] { return table1->parsed() ? runTable1(*t) : runCompare(*c); }};
}

}  // namespace vantage::cli
