// `vantage score`'s settings checked and turned into the scorer's options, for every front end.
#include "vantage/engine/score_settings.hpp"

#include <cmath>
#include <tuple>

#include "vantage/io/candidates_csv.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage {
namespace {

std::pair<double, double> checkedPair(const std::pair<double, double>& p, const char* flag) {
  if (!std::isfinite(p.first) || !std::isfinite(p.second))
    throw InputError(std::string(flag) + " must be two numbers a,b, got '" + io::formatShortest(p.first) +
                     "," + io::formatShortest(p.second) + "'");
  return p;
}

Aabb checkedRoi(const Aabb& box) {
  std::string text;
  for (const double v : {box.min.x(), box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z()}) {
    if (!std::isfinite(v)) throw InputError("--roi: '" + io::formatShortest(v) + "' is not a finite number");
    text += (text.empty() ? "" : ",") + io::formatShortest(v);
  }
  if (!box.valid()) throw InputError("--roi '" + text + "' is inverted (need x0<=x1, y0<=y1, z0<=z1)");
  return box;
}

}  // namespace

ScoreOptions toScoreOptions(const ScoreSettings& s) {
  ScoreOptions options;
  options.gain = kernels::parseGainKind(s.gain);
  options.model = kernels::parseGainModel(s.model);
  if (s.unknown_band)
    std::tie(options.unknown_low, options.unknown_high) = checkedPair(*s.unknown_band, "--unknown-band");
  if (s.frontier_weight)
    std::tie(options.weight_near, options.weight_far) = checkedPair(*s.frontier_weight, "--frontier-weight");
  options.endpoint_information = s.endpoint_information;
  options.weight_incidence = s.incidence_weight;
  if (!std::isfinite(s.step) || s.step <= 0.0)
    throw InputError("--step must be a positive number of degrees");
  if (!std::isfinite(s.max_range) || s.max_range <= 0.0)
    throw InputError("--max-range must be a positive number of metres");
  if (!std::isfinite(s.min_visibility) || s.min_visibility < 0.0 || s.min_visibility > 1.0)
    throw InputError("--min-visibility must be a number in [0, 1]");
  if (s.threads < 0) throw InputError("--threads must be >= 0");
  options.rays.angular_step_deg = s.step;
  options.rays.max_range = s.max_range;
  options.min_visibility = s.min_visibility;
  options.threads = s.threads;
  options.kernel = parseScoreKernel(s.kernel);
  if (s.roi) options.roi = checkedRoi(*s.roi);
  return options;
}

}  // namespace vantage
