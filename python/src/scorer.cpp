// vantage.Scorer: information gain of scan candidates given as a numpy array, with the settings of
// `vantage score` (ScoreSettings: the same names, defaults and messages).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "vantage/engine/score_settings.hpp"
#include "vantage/engine/scorer.hpp"

namespace vantage::python {
namespace {

using Pair = std::optional<std::pair<double, double>>;

struct ScorerHandle {
  Scorer scorer;
  mutable std::shared_mutex mutex;

  explicit ScorerHandle(const ScoreOptions& options) : scorer(options) {}
};

py::dict optionsDict(const ScoreOptions& o) {
  py::dict d;
  d["gain"] = kernels::gainKindName(o.gain);
  d["model"] = kernels::gainModelName(o.model);
  d["unknown_band"] = py::make_tuple(o.unknown_low, o.unknown_high);
  d["frontier_weight"] = py::make_tuple(o.weight_near, o.weight_far);
  d["endpoint_information"] = o.endpoint_information;
  d["incidence_weight"] = o.weight_incidence;
  d["roi"] = toTuple(o.roi);
  d["step"] = o.rays.angular_step_deg;
  d["max_range"] = o.rays.max_range;
  d["min_visibility"] = o.min_visibility;
  d["threads"] = o.threads;
  return d;
}

py::dict score(const ScorerHandle& h, const Rows<double>& candidates, const py::object& progress) {
  const auto& a = checkRows(candidates, 4, "candidates", "x, y, z, yaw");
  const auto n = static_cast<std::size_t>(a.shape(0));
  std::vector<CandidateView> views(n);
  const double* c = a.data();
  for (std::size_t i = 0; i < n; ++i)
    views[i] = {Eigen::Vector3d(c[4 * i], c[4 * i + 1], c[4 * i + 2]), c[4 * i + 3]};

  // Runs on this thread between chunks of candidates (as `vantage score`'s progress bar does: the
  // scores are the same, and measured no slower): it takes the GIL back for Ctrl-C and the caller's
  // callback; an exception either raises ends the scoring there.
  const ProgressFn report = [&progress](std::size_t done, std::size_t total) {
    py::gil_scoped_acquire gil;
    if (!progress.is_none()) progress(done, total);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  std::vector<CandidateScore> scores;
  {
    py::gil_scoped_release nogil;
    std::shared_lock lock(h.mutex);
    scores = h.scorer.score(views, report);
  }

  py::array_t<double> gain(static_cast<py::ssize_t>(n)), per_ray(static_cast<py::ssize_t>(n));
  py::array_t<std::int64_t> rays(static_cast<py::ssize_t>(n));
  double* g = gain.mutable_data();
  double* p = per_ray.mutable_data();
  std::int64_t* r = rays.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    g[i] = scores[i].gain;
    p[i] = scores[i].gain_per_ray;
    r[i] = static_cast<std::int64_t>(scores[i].rays);
  }
  py::dict out;
  out["gain"] = gain;
  out["gain_per_ray"] = per_ray;
  out["rays"] = rays;
  return out;
}

}  // namespace

void bindScorer(py::module_& m) {
  const ScoreSettings defaults;
  py::class_<ScorerHandle>(m, "Scorer", R"doc(
Information gain (paper Eqs. 2-7) of scan candidates over an occupancy map, as ``vantage score``
computes it: the keywords are its flags (``--max-range`` is ``max_range``), with the same defaults and
the same error messages, and the results are equal to its output bit for bit.

``set_map`` builds the scorer's own copy of what it needs (the map may change afterwards); ``score``
may run in several Python threads at once and releases the GIL while it works.
)doc")
      .def(py::init([](const std::string& gain, const std::string& model, const Pair& unknown_band,
                       const Pair& frontier_weight, bool endpoint_information, bool incidence_weight,
                       const std::optional<BoxTuple>& roi, double step, double max_range,
                       double min_visibility, int threads, const std::string& kernel) {
             ScoreSettings s;
             s.gain = gain;
             s.model = model;
             s.unknown_band = unknown_band;
             s.frontier_weight = frontier_weight;
             s.endpoint_information = endpoint_information;
             s.incidence_weight = incidence_weight;
             if (roi) s.roi = toAabb(*roi);
             s.step = step;
             s.max_range = max_range;
             s.min_visibility = min_visibility;
             s.threads = threads;
             s.kernel = kernel;
             return std::make_unique<ScorerHandle>(toScoreOptions(s));
           }),
           py::kw_only(), py::arg("gain") = defaults.gain, py::arg("model") = defaults.model,
           py::arg("unknown_band") = py::none(), py::arg("frontier_weight") = py::none(),
           py::arg("endpoint_information") = defaults.endpoint_information,
           py::arg("incidence_weight") = defaults.incidence_weight, py::arg("roi") = py::none(),
           py::arg("step") = defaults.step, py::arg("max_range") = defaults.max_range,
           py::arg("min_visibility") = defaults.min_visibility, py::arg("threads") = defaults.threads,
           py::arg("kernel") = defaults.kernel,
           R"doc(
gain: oa (Occlusion Aware, Eq. 4), rse (Rear Side Entropy, Eq. 7), uv (Unobserved Voxel) or rsv
    (Rear Side Voxel).
model: paper (SPEC section 2 exactly) or transparent (observed free space is transparent).
unknown_band: (low, high) occupancy band counted as unknown; None: the default (0.45, 0.55).
frontier_weight: (near, far) frontier range weight in metres; (0, 0) turns it off; None: (1, 10).
endpoint_information: whether the occupied endpoint of a ray adds its information (SPEC section 2:
    True; the default, False, counts only the unknown space before the surface).
incidence_weight: whether the frontier weight also follows the angle at which a ray meets its
    frontier (``ig.frontier_weight.incidence``; off by default).
roi: (x0, y0, z0, x1, y1, z1) box where gain is counted; None: the map's ROI, else its bounds.
step: angular step of the ray pattern, degrees.  max_range: ray length, metres.
min_visibility: visibility cutoff (0 disables it).  threads: worker threads (0: all); results do
    not depend on it.
kernel: auto (the default), boxes or grid (``vantage score --kernel``).
Raises ValueError for an invalid setting, with ``vantage score``'s message.
)doc")
      .def(
          "set_map",
          [](ScorerHandle& h, const MapHandle& map) {
            py::gil_scoped_release nogil;
            std::unique_lock lock(h.mutex);  // the scorer's first, then the map's: always in this order
            std::shared_lock map_lock(map.mutex);
            h.scorer.setMap(map.map);
          },
          py::arg("map"),
          "Builds the scoring scene from the map's leaves inside the ROI. Call again after the map changes.")
      .def("score", &score, py::arg("candidates"), py::kw_only(), py::arg("progress") = py::none(),
           R"doc(
Scores candidates: an (N, 4) array of x, y, z (sensor origin, metres) and yaw (radians). Returns a
dict of numpy arrays of length N, in input order: ``gain`` (G_c, Eq. 2), ``gain_per_ray`` and
``rays`` (|R_c|). ``progress(done, total)``, when given, is called every few candidates (holding the
GIL; an exception it raises ends the scoring; it must not call ``set_map`` on this scorer, which
waits for the scoring to end). Ctrl-C ends the scoring within a few candidates. Raises RuntimeError
before ``set_map`` and ValueError for a non-finite candidate.
)doc")
      .def_property_readonly(
          "options", [](const ScorerHandle& h) { return optionsDict(h.scorer.options()); },
          "The settings in use as a dict, by keyword (defaults filled in).")
      .def_property_readonly(
          "roi",
          [](const ScorerHandle& h) {
            std::optional<Aabb> roi;
            {
              py::gil_scoped_release nogil;
              std::shared_lock lock(h.mutex);
              roi = h.scorer.roi();
            }
            return toTuple(roi);
          },
          "The box gain is counted in, set by ``set_map``; None before.");
}

}  // namespace vantage::python
