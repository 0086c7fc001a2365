// `vantage experiments`: the paper's Table I on the built-in scenes with the baselines (`table1`).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "mission_run.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;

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
  std::ofstream((fs::path(a.out) / "table1.md").string()) << md.str();
  std::cout << "table: " << (fs::path(a.out) / "table1.md").string() << std::endl;
  return 0;
}

}  // namespace

Command addExperimentsCommand(CLI::App& root) {
  auto* app = root.add_subcommand("experiments", "Reproduce the paper's experiments");
  app->require_subcommand(1);
  auto* table1 =
      app->add_subcommand("table1", "Table I: the four built-in paper scenes x {OA, RSE}, plus baselines");
  auto t = std::make_shared<Table1Args>();
  addTable1Options(table1, *t);
  return {app, [t] { return runTable1(*t); }};
}

}  // namespace vantage::cli
