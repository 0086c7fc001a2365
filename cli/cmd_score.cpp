// `vantage score`: information gain of scan candidates over an OctoMap file (SPEC §2), as CSV.
#include <time.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#include "commands.hpp"
#include "ranks.hpp"
#include "vantage/engine/map_file.hpp"
#include "vantage/engine/score_settings.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/candidates_csv.hpp"
#include "vantage/vantage.hpp"

namespace vantage::cli {
namespace {

Aabb parseRoi(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string field;
  while (std::getline(ss, field, ',')) {
    char* end = nullptr;
    const double x = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(x))
      throw InputError("--roi: '" + field + "' is not a finite number");
    v.push_back(x);
  }
  if (v.size() != 6) throw InputError("--roi needs 6 numbers x0,y0,z0,x1,y1,z1, got '" + text + "'");
  return Aabb{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};  // toScoreOptions() checks its order
}

std::pair<double, double> parsePair(const std::string& text, const char* flag) {
  const auto comma = text.find(',');
  char* end = nullptr;
  const double a = comma == std::string::npos ? NAN : std::strtod(text.c_str(), &end);
  const bool ok_a = comma != std::string::npos && end == text.c_str() + comma;
  const double b = ok_a ? std::strtod(text.c_str() + comma + 1, &end) : NAN;
  if (!ok_a || *end != '\0' || !std::isfinite(a) || !std::isfinite(b))
    throw InputError(std::string(flag) + " must be two numbers a,b, got '" + text + "'");
  return {a, b};
}

// Progress bar on stderr, shown only on a terminal and only once the run has taken over a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool wanted = true)
      : enabled_(wanted && isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  void update(std::size_t done, std::size_t total) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 1.0 && !shown_) return;
    shown_ = true;
    const int width = 40;
    const int filled = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\rscoring [%s%s] %zu/%zu",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total);
    std::fflush(stderr);
  }
  ~ProgressBar() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

Command addScoreCommand(CLI::App& root) {
  auto* app = root.add_subcommand(
      "score", "Information gain (Eqs. 2-7) of scan candidates over an OctoMap file, as CSV");
  // The flags are bound to ScoreSettings, whose defaults and checks the Python package shares;
  // only the comma-separated ones are parsed here.
  struct Args {
    ScoreSettings settings;
    std::string map, candidates, band, weight, roi, out, stats;
  };
  auto args = std::make_shared<Args>();
  ScoreSettings& s = args->settings;
  app->add_option("--map", args->map, "Occupancy map (.bt or .ot)")->required();
  app->add_option("--candidates", args->candidates,
                  "Candidates CSV with header x,y,z,yaw (z: sensor height, yaw: rad)")
      ->required();
  app->add_option("--gain", s.gain,
                  "Gain: oa (Occlusion Aware, Eq. 4), rse (Rear Side Entropy, Eq. 7), uv (Unobserved Voxel) "
                  "or rsv (Rear Side Voxel)")
      ->capture_default_str();
  app->add_option(
         "--model", s.model,
         "Gain model (ig.model): paper (SPEC section 2 exactly) or transparent (observed free space is "
         "transparent)")
      ->capture_default_str();
  app->add_option("--unknown-band", args->band,
                  "Unknown band low,high (ig.unknown_low/high; default " +
                      io::formatShortest(ScoreOptions{}.unknown_low) + "," +
                      io::formatShortest(ScoreOptions{}.unknown_high) + ")");
  app->add_option(
      "--frontier-weight", args->weight,
      "Frontier range weight near,far in metres (ig.frontier_weight; default " +
          (ScoreOptions{}.weight_far > 0.0 ? io::formatShortest(ScoreOptions{}.weight_near) + "," +
                                                 io::formatShortest(ScoreOptions{}.weight_far)
                                           : std::string("off")) +
          "; 0,0 turns it off)");
  app->add_option("--endpoint-information", s.endpoint_information,
                  "Whether the occupied endpoint of a ray adds its information (ig.endpoint_information; "
                  "SPEC section 2: true)")
      ->default_str(s.endpoint_information ? "true" : "false");
  app->add_option("--incidence-weight", s.incidence_weight,
                  "Whether the frontier weight also follows the angle at which a ray meets its frontier "
                  "(ig.frontier_weight.incidence)")
      ->default_str(s.incidence_weight ? "true" : "false");
  app->add_option("--roi", args->roi,
                  "Region of interest x0,y0,z0,x1,y1,z1 (default: the map's bounding box)");
  app->add_option("--step", s.step, "Angular step of the ray pattern in degrees (ig.angular_step_deg)")
      ->capture_default_str();
  app->add_option("--max-range", s.max_range, "Ray length in metres (ig.max_range)")
      ->capture_default_str();
  app->add_option("--min-visibility", s.min_visibility,
                  "Visibility cutoff, 0 disables it (ig.min_visibility)")
      ->capture_default_str();
  app->add_option("--threads", s.threads, "Worker threads (0: all); the output does not depend on it")
      ->capture_default_str();
  app->add_option("--kernel", s.kernel,
                  "Scoring kernel (ig.kernel): auto (the grid where it applies, else the boxes), boxes (the "
                  "map's leaves as merged boxes in an Embree scene) or grid (the ROI as 8^3 voxel bricks; "
                  "transparent model, oa or uv); the scores agree within SPEC section 2's exactness")
      ->capture_default_str();
  app->add_option("--out", args->out, "Output CSV (default: stdout)");
  app->add_option("--stats", args->stats,
                  "Also write a JSON file of where the time went: the map's load, the scene's build (kernel, "
                  "leaves, boxes or bricks) and the scoring (rays, seconds; under mpirun, rank 0's share)");
  return {
      app, [args] {
        ScoreSettings settings = args->settings;
        if (!args->band.empty()) settings.unknown_band = parsePair(args->band, "--unknown-band");
        if (!args->weight.empty()) settings.frontier_weight = parsePair(args->weight, "--frontier-weight");
        if (!args->roi.empty()) settings.roi = parseRoi(args->roi);
        const ScoreOptions options = toScoreOptions(settings);

        const auto since = [](std::chrono::steady_clock::time_point t0) {
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        };
        const auto rows = io::readCandidatesCsv(args->candidates);
        auto t0 = std::chrono::steady_clock::now();
        // The file's bytes and an index of its nodes: the grid kernel pours its bricks straight from
        // them; the tree is read only where the box kernel needs it.
        const MapFile map = MapFile::open(args->map, options.threads);
        const double load_s = since(t0);
        Scorer scorer(options);
        scorer.setMap(map);
        std::vector<CandidateView> views;
        views.reserve(rows.size());
        for (const auto& r : rows) views.push_back({Eigen::Vector3d(r.x, r.y, r.z), r.yaw});
        // Under mpirun each rank scores one contiguous block and rank 0 gathers them in input
        // order; a candidate's score does not depend on the others, so the output is the same bytes.
        const Ranks& ranks = Ranks::world();
        const auto [begin, end] = ranks.block(views.size());
        std::vector<CandidateScore> mine;
        // CPU time of the process (all its threads): on a shared machine it moves far less with the
        // other jobs' load than the wall time does.
        const auto cpuSeconds = [] {
          timespec ts{};
          clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
          return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
        };
        const double cpu0 = cpuSeconds();
        t0 = std::chrono::steady_clock::now();
        {
          ProgressBar bar(ranks.root());
          mine = scorer.score({views.begin() + static_cast<std::ptrdiff_t>(begin),
                               views.begin() + static_cast<std::ptrdiff_t>(end)},
                              [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
        }
        const double score_s = since(t0);
        const double score_cpu_s = cpuSeconds() - cpu0;
        std::vector<double> values;
        std::vector<std::uint64_t> rays;
        for (const auto& s : mine) {
          values.push_back(s.gain);
          values.push_back(s.gain_per_ray);
          rays.push_back(s.rays);
        }
        values = ranks.gather(values, views.size(), 2);
        rays = ranks.gather(rays, views.size(), 1);
        if (!ranks.root()) return 0;
        std::vector<CandidateScore> scores(views.size());
        for (std::size_t i = 0; i < scores.size(); ++i) {
          scores[i].gain = values[2 * i];
          scores[i].gain_per_ray = values[2 * i + 1];
          scores[i].rays = rays[i];
        }

        std::ostringstream csv;
        csv << "index,x,y,z,yaw,gain,gain_per_ray,rays\n";
        for (std::size_t i = 0; i < rows.size(); ++i) {
          const auto& r = rows[i];
          csv << i << ',' << io::formatRoundTrip(r.x) << ',' << io::formatRoundTrip(r.y) << ','
              << io::formatRoundTrip(r.z) << ',' << io::formatRoundTrip(r.yaw) << ','
              << io::formatRoundTrip(scores[i].gain) << ',' << io::formatRoundTrip(scores[i].gain_per_ray)
              << ',' << scores[i].rays << '\n';
        }
        if (args->out.empty()) {
          std::cout << csv.str() << std::flush;
        } else {
          io::writeFileAtomically(args->out, csv.str());
        }
        if (!args->stats.empty()) {
          std::uint64_t my_rays = 0, my_voxels = 0;
          for (const auto& sc : mine) {
            my_rays += sc.rays;
            my_voxels += sc.voxels;
          }
          const auto st = scorer.sceneStats();
          nlohmann::json j;
          j["map"] = {{"file", args->map}, {"leaves", map.leafCount()}, {"load_seconds", load_s}};
          j["scene"] = {{"kernel", st.grid ? "grid" : "boxes"}, {"leaves", st.leaves},
                        {"boxes", st.boxes},      {"bricks", st.bricks},
                        {"mixed_bricks", st.mixed_bricks}, {"grid_bytes", st.scene_bytes},
                        {"build_seconds", st.build_seconds}};
          j["score"] = {{"candidates", mine.size()},
                        {"rays", my_rays},
                        {"voxels_per_ray", my_rays > 0 ? static_cast<double>(my_voxels) / static_cast<double>(my_rays) : 0.0},
                        {"seconds", score_s},
                        {"ns_per_ray", my_rays > 0 ? 1e9 * score_s / static_cast<double>(my_rays) : 0.0},
                        {"cpu_seconds", score_cpu_s},
                        {"cpu_ns_per_ray", my_rays > 0 ? 1e9 * score_cpu_s / static_cast<double>(my_rays) : 0.0},
                        {"threads", options.threads},
                        {"ranks", ranks.size()}};
          io::writeFileAtomically(args->stats, j.dump(2) + "\n");
        }
        return 0;
      }};
}

}  // namespace vantage::cli
