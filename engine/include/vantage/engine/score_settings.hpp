// The settings of `vantage score` under the names its front ends share: the command line's flags
// (--gain, --step, ...) and the Python package's keywords (gain=, step=, ...). Defaults come from
// ScoreOptions and every value is checked here with one set of messages, so that both front ends
// default, accept and refuse alike.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "vantage/engine/scorer.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage {

/// `vantage score`'s settings by flag; the Python Scorer's keywords are the same (`--max-range` is
/// `max_range`). An unset optional keeps ScoreOptions' default.
struct ScoreSettings {
  std::string gain = kernels::gainKindName(ScoreOptions{}.gain);     ///< --gain: oa, rse, uv or rsv
  std::string model = kernels::gainModelName(ScoreOptions{}.model);  ///< --model: paper or transparent
  std::optional<std::pair<double, double>> unknown_band;             ///< --unknown-band low,high
  std::optional<std::pair<double, double>> frontier_weight;  ///< --frontier-weight near,far (0,0: off)
  bool endpoint_information = ScoreOptions{}.endpoint_information;  ///< --endpoint-information
  bool incidence_weight = ScoreOptions{}.weight_incidence;          ///< --incidence-weight
  std::optional<Aabb> roi;                                   ///< --roi; default: the map's
  double step = ScoreOptions{}.rays.angular_step_deg;        ///< --step, degrees
  double max_range = ScoreOptions{}.rays.max_range;          ///< --max-range, m
  double min_visibility = ScoreOptions{}.min_visibility;     ///< --min-visibility (0 disables it)
  int threads = ScoreOptions{}.threads;                      ///< --threads (0: all)
  std::string kernel = scoreKernelName(ScoreOptions{}.kernel);  ///< --kernel: auto, boxes or grid
};

/// The scorer's options for these settings. Throws vantage::InputError naming the flag, with the
/// messages `vantage score` prints ("--step must be a positive number of degrees"); what only the
/// Scorer can judge (an inverted unknown band, say) it reports itself when constructed.
[[nodiscard]] ScoreOptions toScoreOptions(const ScoreSettings& settings);

}  // namespace vantage
