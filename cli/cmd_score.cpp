// `vantage score`: information gain of scan candidates over an OctoMap file (SPEC §2), as CSV.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>
#include <utility>

#include "commands.hpp"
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
  Aabb box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
  if (!box.valid()) throw InputError("--roi '" + text + "' is inverted (need x0<=x1, y0<=y1, z0<=z1)");
  return box;
}

// Progress bar on stderr, shown only on a terminal and only once the run has taken over a second.
class ProgressBar {
 public:
  ProgressBar() : enabled_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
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
  struct Args {
    std::string map, candidates, gain = kernels::gainKindName(ScoreOptions{}.gain), roi, out;
    std::string model = kernels::gainModelName(ScoreOptions{}.model);
    std::string band, weight;
    double step = 1.0, max_range = 20.0, min_visibility = 1e-4;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  app->add_option("--map", args->map, "Occupancy map (.bt or .ot)")->required();
  app->add_option("--candidates", args->candidates,
                  "Candidates CSV with header x,y,z,yaw (z: sensor height, yaw: rad)")
      ->required();
  app->add_option("--gain", args->gain,
                  "Gain: oa (Occlusion Aware, Eq. 4), rse (Rear Side Entropy, Eq. 7), uv (Unobserved Voxel) "
                  "or rsv (Rear Side Voxel)")
      ->capture_default_str();
  app->add_option(
         "--model", args->model,
         "Gain model (ig.model): paper (SPEC section 2 exactly) or transparent (observed free space is "
         "transparent)")
      ->capture_default_str();
  app->add_option("--unknown-band", args->band,
                  "Unknown band low,high (ig.unknown_low/high; default " +
                      io::formatRoundTrip(ScoreOptions{}.unknown_low) + "," +
                      io::formatRoundTrip(ScoreOptions{}.unknown_high) + ")");
  app->add_option(
      "--frontier-weight", args->weight,
      "Frontier range weight near,far in metres (ig.frontier_weight; default " +
          (ScoreOptions{}.weight_far > 0.0 ? io::formatRoundTrip(ScoreOptions{}.weight_near) + "," +
                                                 io::formatRoundTrip(ScoreOptions{}.weight_far)
                                           : std::string("off")) +
          "; 0,0 turns it off)");
  app->add_option("--roi", args->roi,
                  "Region of interest x0,y0,z0,x1,y1,z1 (default: the map's bounding box)");
  app->add_option("--step", args->step, "Angular step of the ray pattern in degrees (ig.angular_step_deg)")
      ->capture_default_str();
  app->add_option("--max-range", args->max_range, "Ray length in metres (ig.max_range)")
      ->capture_default_str();
  app->add_option("--min-visibility", args->min_visibility,
                  "Visibility cutoff, 0 disables it (ig.min_visibility)")
      ->capture_default_str();
  app->add_option("--threads", args->threads, "Worker threads (0: all); the output does not depend on it")
      ->capture_default_str();
  app->add_option("--out", args->out, "Output CSV (default: stdout)");
  return {
      app, [args] {
        ScoreOptions options;
        options.gain = kernels::parseGainKind(args->gain);
        options.model = kernels::parseGainModel(args->model);
        auto pair = [](const std::string& text, const char* flag) {
          const auto comma = text.find(',');
          char* end = nullptr;
          const double a = comma == std::string::npos ? NAN : std::strtod(text.c_str(), &end);
          const bool ok_a = comma != std::string::npos && end == text.c_str() + comma;
          const double b = ok_a ? std::strtod(text.c_str() + comma + 1, &end) : NAN;
          if (!ok_a || *end != '\0' || !std::isfinite(a) || !std::isfinite(b))
            throw InputError(std::string(flag) + " must be two numbers a,b, got '" + text + "'");
          return std::pair<double, double>(a, b);
        };
        if (!args->band.empty())
          std::tie(options.unknown_low, options.unknown_high) = pair(args->band, "--unknown-band");
        if (!args->weight.empty())
          std::tie(options.weight_near, options.weight_far) = pair(args->weight, "--frontier-weight");
        if (!std::isfinite(args->step) || args->step <= 0.0)
          throw InputError("--step must be a positive number of degrees");
        if (!std::isfinite(args->max_range) || args->max_range <= 0.0)
          throw InputError("--max-range must be a positive number of metres");
        if (!std::isfinite(args->min_visibility) || args->min_visibility < 0.0 || args->min_visibility > 1.0)
          throw InputError("--min-visibility must be a number in [0, 1]");
        if (args->threads < 0) throw InputError("--threads must be >= 0");
        options.rays.angular_step_deg = args->step;
        options.rays.max_range = args->max_range;
        options.min_visibility = args->min_visibility;
        options.threads = args->threads;
        if (!args->roi.empty()) options.roi = parseRoi(args->roi);

        const auto rows = io::readCandidatesCsv(args->candidates);
        const OccupancyMap map = OccupancyMap::load(args->map);
        Scorer scorer(options);
        scorer.setMap(map);
        std::vector<CandidateView> views;
        views.reserve(rows.size());
        for (const auto& r : rows) views.push_back({Eigen::Vector3d(r.x, r.y, r.z), r.yaw});
        std::vector<CandidateScore> scores;
        {
          ProgressBar bar;
          scores =
              scorer.score(views, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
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
        return 0;
      }};
}

}  // namespace vantage::cli
