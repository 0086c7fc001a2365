// `vantage simulate`: the active-mapping mission on a simulated scene, with its report.
#include <cmath>
#include <limits>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "ground_bound_cache.hpp"
#include "mission_run.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/config_tree.hpp"
#include "vantage/kernels/error.hpp"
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
  std::string resume;
  long long seed = -1;
  int threads = -1;
  int max_scans = -1;
  bool print_config = false;
  bool quiet = false;
  bool bound = false;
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

// Runs the mission with SIGINT ending it after the scan in progress (outputs written, status 130; a
// second SIGINT is the default: immediate) and a checkpoint after every scan.
int runSimulation(const Scene& scene, const std::string& source, const MissionConfig& c, const std::string& out,
                  bool verbose, const SimulationCheckpoint* resume, bool bound) {
  double ground_bound = std::numeric_limits<double>::quiet_NaN();
  if (bound) {
    GroundBoundOptions o;
    o.threads = c.mission.threads;
    ground_bound = groundBoundJson(scene, o).at("bound").get<double>();
  }
  g_interrupted = 0;
  const auto previous = std::signal(SIGINT, [](int) {
    g_interrupted = 1;
    std::signal(SIGINT, SIG_DFL);
  });
  const MissionResult r = runCheckpointed(scene, source, c, out, verbose, &g_interrupted, resume, ground_bound);
  std::signal(SIGINT, previous == SIG_ERR ? SIG_DFL : previous);
  std::cout << "done: coverage " << fmt("%.2f", 100.0 * r.coverage) << " %, " << r.scans.size() << " scans, "
            << fmt("%.2f", r.distance_m) << " m walked, t_all " << formatMinutesSeconds(r.t_all_s) << ", t_nbv "
            << fmt("%.3f", r.t_nbv_s) << " s (" << r.rays_per_candidate << " rays/candidate), ended by "
            << r.terminated_by
            << (std::isfinite(ground_bound)
                    ? ", normalised coverage " + fmt("%.2f", 100.0 * r.coverage / ground_bound) + " % (B " +
                          fmt("%.2f", 100.0 * ground_bound) + " %)"
                    : std::string())
            << "\nreport: " << (fs::path(out) / "report.html").string() << std::endl;
  return r.terminated_by == "interrupted" ? 130 : 0;
}

// `--resume DIR`: the scene and configuration come from DIR's checkpoint; only --threads (which no
// output depends on) and --quiet may be given with it.
int resumeMission(const SimulateArgs& a) {
  const std::string file = (fs::path(a.resume) / kCheckpointFile).string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw FileError(a.resume + ": no " + kCheckpointFile + " to resume from (written after every scan of "
                    "'vantage simulate')");
  const SimulationCheckpoint cp = parseCheckpoint(io::readFile(file), file);
  MissionConfig c;
  applyMissionConfig(io::ConfigTree::fromString(cp.configuration, file), c);
  if (a.threads >= 0) c.mission.threads = a.threads;
  if (a.print_config) {
    std::cout << describeMissionConfig(c);
    return 0;
  }
  const Scene scene = loadScene(cp.scene);
  std::cout << "vantage simulate: resuming " << a.resume << " after scan " << cp.scans.size() << " (scene "
            << scene.name() << ", gain " << kernels::gainKindName(c.mission.ig.gain) << ", planner "
            << plannerKindName(c.mission.planner) << ", seed " << c.mission.seed << ")" << std::endl;
  return runSimulation(scene, cp.scene, c, a.resume, !a.quiet, &cp, a.bound);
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
  auto* resume = app->add_option(
      "--resume", a->resume,
      "Continue the interrupted mission whose output directory this is (its checkpoint.json); the outputs "
      "are those of the mission never interrupted, apart from measured times");
  app->add_flag("--print-config", a->print_config,
                "Print the documented configuration with its values and exit");
  app->add_flag("--quiet", a->quiet, "Only the summary, no line per scan");
  app->add_flag("--bound", a->bound,
                "Also compute the scene's ground-visible bound B (`vantage scene bound`, cached) and report the "
                "normalised coverage c_p / B");
  for (const char* other : {"--scene", "--gain", "--planner", "--seed", "--max-scans", "--config", "--out"})
    resume->excludes(app->get_option(other));
  return {app, [a] {
            if (!a->resume.empty()) return resumeMission(*a);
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
            std::error_code ec;
            const std::string source = fs::is_regular_file(a->scene, ec) ? fs::absolute(a->scene).string() : a->scene;
            return runSimulation(scene, source, c, out, !a->quiet, nullptr, a->bound);
          }};
}

}  // namespace vantage::cli
