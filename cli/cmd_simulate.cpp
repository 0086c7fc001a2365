// `vantage simulate`: the active-mapping mission on a simulated scene, with its report.
// `vantage experiments table1`: the paper's Table I on the built-in scenes, with the baselines.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/simulation.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;

const CLI::Validator kNonNegative(
    [](std::string& text) {
      return !text.empty() && text[0] != '-' ? std::string()
                                             : std::string("must be a non-negative integer, got ") + text;
    },
    "INT>=0");

struct SimulateArgs {
  std::string scene = "facade";  // the paper's headline site
  std::string gain;
  std::string planner;
  std::string config;
  std::string out;
  long long seed = -1;
  int threads = -1;
  int max_scans = -1;
  bool print_config = false;
  bool quiet = false;
};

// Defaults, then --config, then the explicit flags (a flag beats the file).
MissionConfig resolveConfig(const SimulateArgs& a) {
  MissionConfig c;
  if (!a.config.empty()) applyMissionConfig(io::ConfigTree::fromFile(a.config), c);
  if (!a.gain.empty()) c.mission.ig.gain = kernels::parseGainKind(a.gain);
  if (!a.planner.empty()) c.mission.planner = parsePlannerKind(a.planner);
  if (a.seed >= 0) c.mission.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads >= 0) c.mission.threads = a.threads;
  if (a.max_scans > 0) c.mission.max_scans = a.max_scans;
  return c;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void printScan(const ScanRecord& s, const MissionStep& step, std::size_t rays) {
  std::ostringstream o;
  o << "scan " << (s.index < 10 ? " " : "") << s.index << "  coverage " << fmt("%6.2f", 100.0 * s.coverage)
    << " %";
  if (s.decided)
    o << "  U_best " << fmt("%10.1f", s.u_best) << "  candidates " << s.candidates << "  t_nbv "
      << fmt("%.3f", s.t_nbv_s) << " s (" << rays << " rays/candidate)  path " << fmt("%.2f", s.path_length)
      << " m";
  if (step.done()) o << "  -> " << outcomeName(step.outcome);
  std::cout << o.str() << std::endl;
}

// Runs one mission and writes everything into dir; returns its result.
MissionResult runOne(const Scene& scene, const MissionConfig& c, const std::string& dir, bool verbose) {
  SimulatedMission sim(scene, c.mission, c.lidar);
  const std::size_t rays = sim.mission().raysPerCandidate();
  const MissionResult& r = sim.run([&](const ScanRecord& s, const MissionStep& step) {
    if (verbose) printScan(s, step, rays);
  });
  writeMissionReport(r, dir);
  const fs::path d(dir);
  sim.mission().map().save((d / "map.ot").string());
  sim.mission().map().save((d / "map.bt").string());
  io::writePly((d / "cloud.ply").string(), sim.mission().cloud());
  std::ofstream cfg(d / "config.yaml");
  cfg << describeMissionConfig(c);
  return r;
}

}  // namespace

Command addSimulateCommand(CLI::App& root) {
  auto* app = root.add_subcommand("simulate",
                                  "Run the active-mapping mission on a simulated scene and write its report");
  auto a = std::make_shared<SimulateArgs>();
  app->add_option("--scene", a->scene,
                  "Built-in scene name (see 'vantage scene list') or a scene file (default facade)");
  app->add_option("--gain", a->gain,
                  "Information gain: oa (Occlusion Aware, default), rse (Rear Side Entropy), uv (Unobserved "
                  "Voxel), rsv (Rear Side Voxel)");
  app->add_option("--planner", a->planner, "nbv (default), or a baseline: random, circle");
  app->add_option("--seed", a->seed, "Mission seed (default 1)")->check(kNonNegative);
  app->add_option("--threads", a->threads, "Worker threads (default: all); outputs do not depend on it")
      ->check(CLI::Range(0, 1024));
  app->add_option("--max-scans", a->max_scans, "Scan budget (default 40)")->check(CLI::Range(1, 100000));
  app->add_option("--config", a->config, "YAML file overriding configuration keys (see --print-config)");
  app->add_option("--out", a->out, "Output directory (default results/<scene>-<gain>-<planner>)");
  app->add_flag("--print-config", a->print_config,
                "Print the documented configuration with its values and exit");
  app->add_flag("--quiet", a->quiet, "Only the summary, no line per scan");
  return {app, [a] {
            const MissionConfig c = resolveConfig(*a);
            if (a->print_config) {
              std::cout << describeMissionConfig(c);
              return 0;
            }
            const Scene scene = loadScene(a->scene);
            const std::string out = !a->out.empty() ? a->out
                                                    : "results/" + scene.name() + "-" +
                                                          kernels::gainKindName(c.mission.ig.gain) + "-" +
                                                          plannerKindName(c.mission.planner);
            std::cout << "vantage simulate: scene " << scene.name() << ", gain "
                      << kernels::gainKindName(c.mission.ig.gain) << ", planner "
                      << plannerKindName(c.mission.planner) << ", seed " << c.mission.seed << ", "
                      << c.mission.planning.candidates << " candidates, output " << out << std::endl;
            const MissionResult r = runOne(scene, c, out, !a->quiet);
            std::cout << "done: coverage " << fmt("%.2f", 100.0 * r.coverage) << " %, " << r.scans.size()
                      << " scans, " << fmt("%.2f", r.distance_m) << " m walked, t_all "
                      << formatMinutesSeconds(r.t_all_s) << ", t_nbv " << fmt("%.3f", r.t_nbv_s) << " s ("
                      << r.rays_per_candidate << " rays/candidate), ended by " << r.terminated_by
                      << "\nreport: " << (fs::path(out) / "report.html").string() << std::endl;
            return 0;
          }};
}

Command addExperimentsCommand(CLI::App& root) {
  auto* app = root.add_subcommand("experiments", "Reproduce the paper's experiments");
  auto* table1 =
      app->add_subcommand("table1", "Table I: the four built-in paper scenes x {OA, RSE}, plus baselines");
  app->require_subcommand(1);
  struct Args {
    std::string out = "results/table1";
    std::string config;
    long long seed = 1;
    int threads = 0;
    int max_scans = 0;
    bool baselines = true;
  };
  auto a = std::make_shared<Args>();
  table1->add_option("--out", a->out, "Output directory (default results/table1)");
  table1->add_option("--config", a->config, "YAML file overriding configuration keys");
  table1->add_option("--seed", a->seed, "Mission seed (default 1)")->check(kNonNegative);
  table1->add_option("--threads", a->threads, "Worker threads (default: all)")->check(CLI::Range(0, 1024));
  table1
      ->add_option("--max-scans", a->max_scans,
                   "Scan budget of every run (default: the paper's n_s + 2 per row)")
      ->check(CLI::Range(1, 100000));
  table1->add_flag("!--no-baselines", a->baselines, "Skip the random and circle baselines");
  return {app, [a] {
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
              md << "| " << r.scene << " | " << r.planner << " | " << r.gain << " | "
                 << fmt("%.2f", 100 * r.coverage) << " | " << fmt("%.2f", r.distance_m) << " | "
                 << r.scans.size() << " | " << formatMinutesSeconds(r.t_all_s) << " | "
                 << fmt("%.2f", r.t_nbv_s) << " | " << r.rays_per_candidate << " | ";
              if (p)
                md << fmt("%.2f", p->cp) << " | " << fmt("%.2f", p->dt) << " | " << p->ns << " | " << p->tall
                   << " | " << fmt("%.2f", p->tnbv) << " |\n";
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
              if (!a->config.empty()) applyMissionConfig(io::ConfigTree::fromFile(a->config), c);
              c.mission.seed = static_cast<std::uint64_t>(a->seed);
              c.mission.threads = a->threads;
              c.mission.ig.gain = kernels::parseGainKind(p.gain);
              // The paper's acceptance: at most its n_s plus two scans (the utility threshold may stop
              // earlier).
              c.mission.max_scans = a->max_scans > 0 ? a->max_scans : p.ns + 2;
              const MissionResult r =
                  runOne(*scene, c,
                         (fs::path(a->out) / (std::string(p.scene) + "-" + p.gain + "-nbv")).string(), false);
              row(r, &p);
              if (a->baselines && std::string(p.gain) == "oa") {
                // Baselines at the NBV planner's number of scans, same loop and costs.
                for (PlannerKind kind : {PlannerKind::kRandom, PlannerKind::kCircle}) {
                  MissionConfig b = c;
                  b.mission.planner = kind;
                  b.mission.max_scans = static_cast<int>(r.scans.size());
                  b.mission.circle_scans = static_cast<int>(r.scans.size());
                  const MissionResult rb = runOne(
                      *scene, b,
                      (fs::path(a->out) / (std::string(p.scene) + "-oa-" + plannerKindName(kind))).string(),
                      false);
                  row(rb, nullptr);
                }
              }
            }
            fs::create_directories(a->out);
            std::ofstream((fs::path(a->out) / "table1.md").string()) << md.str();
            std::cout << "table: " << (fs::path(a->out) / "table1.md").string() << std::endl;
            return 0;
          }};
}

}  // namespace vantage::cli
