// vantage.Scene and vantage.simulate: the simulated worlds and whole missions on them, configured as
// `vantage simulate` is (defaults, then a configuration file or mapping, then the explicit keywords).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#define VANTAGE_PYTHON_HAVE_CSR
#endif

#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "bindings.hpp"
#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/simulation.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/gain.hpp"

namespace vantage::python {
namespace {

using SceneHandle = std::shared_ptr<Scene>;
/// A Scene, or what `vantage simulate --scene` takes: a built-in scene's name or a scene file.
using SceneArgument = std::variant<SceneHandle, std::filesystem::path>;

SceneHandle sceneOf(const SceneArgument& scene) {
  if (const auto* handle = std::get_if<SceneHandle>(&scene)) return *handle;
  const std::string name = std::get<std::filesystem::path>(scene).string();
  py::gil_scoped_release nogil;
  return std::make_shared<Scene>(loadScene(name));
}

/// The keywords of simulate() and describe_config(): those of `vantage simulate`.
struct SimulateKeywords {
  py::object config;
  py::dict keys;  ///< the other keywords: configuration keys, dotted (`**{"ig.model": "paper"}`)
  std::optional<std::string> gain, planner;
  std::optional<long long> seed;
  std::optional<int> threads, max_scans;
};

/// A mapping of configuration keys, through the same parser and key table as a file (JSON is YAML).
void applyMapping(const py::handle& mapping, const char* origin, MissionConfig& c) {
  const auto text = py::module_::import("json").attr("dumps")(mapping).cast<std::string>();
  applyMissionConfig(io::ConfigTree::fromString(text, origin), c);
}

// As `vantage simulate`: the defaults, then the configuration (a YAML file, or a mapping of its keys,
// nested or dotted), then configuration keys given as keywords, then the flags' keywords, each checked
// as the command line checks its flag.
MissionConfig resolve(const SimulateKeywords& k) {
  MissionConfig c;
  if (!k.config.is_none()) {
    if (py::isinstance<py::dict>(k.config)) {
      applyMapping(k.config, "config", c);
    } else {
      const auto path = py::module_::import("os").attr("fspath")(k.config).cast<std::string>();
      applyMissionConfig(io::ConfigTree::fromFile(path), c);
    }
  }
  if (!k.keys.empty()) applyMapping(k.keys, "keywords", c);
  if (k.gain) c.mission.ig.gain = kernels::parseGainKind(*k.gain);
  if (k.planner) c.mission.planner = parsePlannerKind(*k.planner);
  if (k.seed) {
    if (*k.seed < 0)
      throw InputError("--seed: must be a non-negative integer, got " + std::to_string(*k.seed));
    c.mission.seed = static_cast<std::uint64_t>(*k.seed);
  }
  if (k.threads) {
    if (*k.threads < 0 || *k.threads > 1024)
      throw InputError("--threads: Value " + std::to_string(*k.threads) + " not in range 0 to 1024");
    c.mission.threads = *k.threads;
  }
  if (k.max_scans) {
    if (*k.max_scans < 1 || *k.max_scans > 100000)
      throw InputError("--max-scans: Value " + std::to_string(*k.max_scans) + " not in range 1 to 100000");
    c.mission.max_scans = *k.max_scans;
  }
  return c;
}

// The mission leaves flush-to-zero and denormals-are-zero set on the thread that runs it (its workers'
// mode); Python's own arithmetic on that thread must not inherit it. Restores the mode saved at
// construction, and swaps between the two modes around Python calls made from inside the mission.
class FloatModeGuard {
 public:
  FloatModeGuard() noexcept {
#ifdef VANTAGE_PYTHON_HAVE_CSR
    python_ = _mm_getcsr();
#endif
  }
  ~FloatModeGuard() {
    restore();
  }
  FloatModeGuard(const FloatModeGuard&) = delete;
  FloatModeGuard& operator=(const FloatModeGuard&) = delete;

  /// Sets Python's mode, returning the current one (the engine's) for `set()`.
  unsigned restore() const noexcept {
#ifdef VANTAGE_PYTHON_HAVE_CSR
    const unsigned current = _mm_getcsr();
    _mm_setcsr(python_);
    return current;
#else
    return 0;
#endif
  }
  static void set(unsigned mode) noexcept {
#ifdef VANTAGE_PYTHON_HAVE_CSR
    _mm_setcsr(mode);
#else
    (void)mode;
#endif
  }

 private:
  unsigned python_ = 0;
};

py::object orNone(bool present, double value) {
  return present ? py::cast(value) : py::none();
}

/// One scan as a row of scans.csv (the same names), plus the step's outcome.
py::dict scanDict(const ScanRecord& s, const MissionStep& step) {
  py::dict d;
  d["scan"] = s.index;
  d["x"] = s.pose.x;
  d["y"] = s.pose.y;
  d["yaw"] = s.pose.yaw;
  d["coverage"] = s.coverage;
  d["returns"] = s.returns;
  d["processed"] = s.processed;
  d["object_voxels"] = s.object_voxels;
  d["surface_cells"] = s.surface_cells;
  d["new_surface_cells"] = s.new_surface_cells;
  d["candidates"] = s.decided ? py::cast(s.candidates) : py::none();
  d["u_best"] = orNone(s.decided, s.u_best);
  d["gain"] = orNone(s.decided, s.gain);
  d["position_cost"] = orNone(s.decided, s.position_cost);
  d["traversal_cost"] = orNone(s.decided, s.traversal_cost);
  d["next_x"] = orNone(s.decided, s.next.x);
  d["next_y"] = orNone(s.decided, s.next.y);
  d["next_yaw"] = orNone(s.decided, s.next.yaw);
  d["path_length"] = orNone(s.decided, s.path_length);
  d["transit"] = s.decided ? py::cast(s.transit) : py::none();
  d["goal_x"] = orNone(s.decided && s.transit, s.far_goal.x);
  d["goal_y"] = orNone(s.decided && s.transit, s.far_goal.y);
  d["rule_held"] = s.decided ? py::cast(s.rule_held) : py::none();
  d["spread"] = s.decided ? py::cast(s.spread) : py::none();
  d["stalled"] = s.decided ? py::cast(s.stalled) : py::none();
  d["stall_view"] = s.decided ? py::cast(s.stall_view) : py::none();
  d["t_nbv"] = orNone(s.decided, s.t_nbv_s);
  d["t_planning"] = orNone(s.decided, s.t_planning_s);
  d["outcome"] = outcomeName(step.outcome);
  return d;
}

py::dict simulate(const SceneArgument& scene_arg, const SimulateKeywords& k, const py::object& on_scan) {
  const MissionConfig c = resolve(k);
  const SceneHandle scene = sceneOf(scene_arg);
  std::exception_ptr failure;  // raised by the callback (or Ctrl-C): re-raised once the mission stopped
  std::string metrics;
  {
    const FloatModeGuard float_mode;
    py::gil_scoped_release nogil;
    SimulatedMission sim(*scene, c.mission, c.lidar);
    // Runs on this thread after each scan. It takes the GIL back for the callback and for Ctrl-C; rather
    // than unwinding through the mission, a failure asks it to stop after this scan.
    sim.run([&](const ScanRecord& s, const MissionStep& step) {
      const unsigned engine_mode = float_mode.restore();
      py::gil_scoped_acquire gil;
      try {
        if (!on_scan.is_none()) {
          const py::object answer = on_scan(scanDict(s, step));
          if (answer.is(py::bool_(false))) sim.requestStop();
        }
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      } catch (...) {
        failure = std::current_exception();
        sim.requestStop();
      }
      FloatModeGuard::set(engine_mode);  // the mission goes on exactly as without the callback
    });
    metrics = missionMetricsJson(sim.result());
  }
  if (failure) std::rethrow_exception(failure);
  return py::module_::import("json").attr("loads")(metrics).cast<py::dict>();
}

}  // namespace

void bindScene(py::module_& m) {
  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene", R"doc(
A simulated world: the object of interest (the coverage ground truth), its surroundings, the ground,
the region of interest and the robot's start pose. Immutable; safe to share between threads.
)doc")
      .def_static(
          "builtin",
          [](const std::string& name) {
            py::gil_scoped_release nogil;
            return std::make_shared<Scene>(builtinScene(name));
          },
          py::arg("name"),
          "A built-in scene (see ``builtin_names()``). Raises ValueError for an unknown name, listing the "
          "known ones.")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            py::gil_scoped_release nogil;
            return std::make_shared<Scene>(Scene::fromFile(path.string()));
          },
          py::arg("path"),
          "Reads a scene file (YAML naming meshes and their placement). Raises OSError when a file cannot be "
          "read and ValueError when it is malformed.")
      .def_static("builtin_names", &builtinSceneNames, "Names of the built-in scenes.")
      .def_property_readonly("name", &Scene::name)
      .def_property_readonly("attribution", &Scene::attribution, "Credits of the meshes it is made of.")
      .def_property_readonly(
          "roi", [](const Scene& s) { return toTuple(s.roi()); },
          "The object's bounding box plus the margin: (x0, y0, z0, x1, y1, z1).")
      .def_property_readonly(
          "object_bounds", [](const Scene& s) { return toTuple(s.objectBounds()); },
          "The object's bounding box (x0, y0, z0, x1, y1, z1).")
      .def_property_readonly(
          "start_pose",
          [](const Scene& s) {
            const Pose2 p = s.startPose();
            return py::make_tuple(p.x, p.y, p.yaw);
          },
          "The robot's start pose (x, y, yaw).")
      .def("ground_height", &Scene::groundHeight, py::arg("x"), py::arg("y"),
           "Height of the surface the robot stands on at (x, y); NaN where there is none.")
      .def("__repr__", [](const Scene& s) { return "<vantage.Scene '" + s.name() + "'>"; });

  const char* keywords_doc = R"doc(
The keywords are ``vantage simulate``'s flags: ``gain`` (oa, rse, uv, rsv), ``planner`` (nbv, random,
circle), ``seed``, ``threads``, ``max_scans``, and ``config``: a YAML file (as ``--config``) or a
mapping of its keys, nested or dotted (``{"ig.model": "paper", "lidar": {"revolutions": 10}}``). Any
other keyword is a configuration key too: ``**{"ig.model": "paper"}``. The configuration is applied
over the defaults, then the other keywords over it, then the flags. Raises ValueError for an unknown
key or an invalid value and OSError for a file that cannot be read.
)doc";
  m.def(
      "simulate",
      [](const SceneArgument& scene, const py::object& config, std::optional<std::string> gain,
         std::optional<std::string> planner, std::optional<long long> seed, std::optional<int> threads,
         std::optional<int> max_scans, const py::object& on_scan, const py::kwargs& keys) {
        return simulate(scene, {config, keys, std::move(gain), std::move(planner), seed, threads, max_scans},
                        on_scan);
      },
      py::arg("scene"), py::kw_only(), py::arg("config") = py::none(), py::arg("gain") = py::none(),
      py::arg("planner") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = py::none(),
      py::arg("max_scans") = py::none(), py::arg("on_scan") = py::none(),
      (std::string(R"doc(
Runs a whole simulated mission and returns its metrics: a dict with the keys of ``metrics.json``.
``scene`` is a Scene, a built-in scene's name or a scene file. ``on_scan(scan)``, when given, is
called after every scan (holding the GIL) with a dict of that scan's ``scans.csv`` columns plus its
``outcome``; returning False ends the mission after that scan (``terminated_by`` "interrupted"), and
an exception it raises, or Ctrl-C, ends it there and is raised again. The mission runs with the GIL
released.
)doc") +
       keywords_doc)
          .c_str());
  m.def(
      "describe_config",
      [](const py::object& config, std::optional<std::string> gain, std::optional<std::string> planner,
         std::optional<long long> seed, std::optional<int> threads, std::optional<int> max_scans,
         const py::kwargs& keys) {
        return describeMissionConfig(
            resolve({config, keys, std::move(gain), std::move(planner), seed, threads, max_scans}));
      },
      py::kw_only(), py::arg("config") = py::none(), py::arg("gain") = py::none(),
      py::arg("planner") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = py::none(),
      py::arg("max_scans") = py::none(),
      (std::string("\nThe documented YAML configuration simulate() would run with (``vantage simulate "
                   "--print-config``).\n") +
       keywords_doc)
          .c_str());
}

}  // namespace vantage::python
