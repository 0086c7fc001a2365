// `vantage simulate`: the active-mapping mission on a simulated scene, with its report.
#include <csignal>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "mission_run.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_interrupted = 0;  // set by the SIGINT handler of `simulate`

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
            // SIGINT ends the mission after the scan in progress, with its outputs written (status
            // 130); a second SIGINT is the default: immediate.
            g_interrupted = 0;
            const auto previous = std::signal(SIGINT, [](int) {
              g_interrupted = 1;
              std::signal(SIGINT, SIG_DFL);
            });
            const MissionResult r = runOne(scene, c, out, !a->quiet, &g_interrupted);
            std::signal(SIGINT, previous == SIG_ERR ? SIG_DFL : previous);
            std::cout << "done: coverage " << fmt("%.2f", 100.0 * r.coverage) << " %, " << r.scans.size()
                      << " scans, " << fmt("%.2f", r.distance_m) << " m walked, t_all "
                      << formatMinutesSeconds(r.t_all_s) << ", t_nbv " << fmt("%.3f", r.t_nbv_s) << " s ("
                      << r.rays_per_candidate << " rays/candidate), ended by " << r.terminated_by
                      << "\nreport: " << (fs::path(out) / "report.html").string() << std::endl;
            return r.terminated_by == "interrupted" ? 130 : 0;
          }};
}

}  // namespace vantage::cli
