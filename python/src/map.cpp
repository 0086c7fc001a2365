// vantage.OccupancyMap and vantage.read_point_cloud: the occupancy map (.bt / .ot files, insertion of
// sweeps from numpy arrays) as `vantage map` builds it.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "bindings.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/io/point_cloud_io.hpp"

namespace vantage::python {
namespace {

/// (N, 3) array -> float points (the engine's own layout: three packed floats per point).
PointCloud toCloud(const Rows<float>& array, const char* what) {
  const auto& a = checkRows(array, 3, what, "x, y, z");
  PointCloud cloud(static_cast<std::size_t>(a.shape(0)));
  const float* p = a.data();
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud[i] = Eigen::Map<const Eigen::Vector3f>(p + 3 * i);
  return cloud;
}

/// The points of a cloud as an (N, 3) float32 array that owns them (no copy).
py::array_t<float> toArray(PointCloud cloud) {
  auto* owned = new PointCloud(std::move(cloud));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<PointCloud*>(p); });
  const auto n = static_cast<py::ssize_t>(owned->size());
  return py::array_t<float>({n, py::ssize_t{3}}, {py::ssize_t{3 * sizeof(float)}, py::ssize_t{sizeof(float)}},
                            owned->empty() ? nullptr : owned->front().data(), free_when_done);
}

Sweep toSweep(const Rows<float>& points, const std::array<double, 3>& origin,
              const std::optional<Rows<float>>& void_directions) {
  Sweep sweep;
  sweep.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  sweep.points = toCloud(points, "points");
  if (void_directions) sweep.void_directions = toCloud(*void_directions, "void_directions");
  return sweep;
}

void insert(MapHandle& h, const Sweep& sweep, const InsertOptions& options) {
  py::gil_scoped_release nogil;
  std::unique_lock lock(h.mutex);
  insertSweep(h.map, sweep, options);
}

/// Runs a read-only query on the map with the GIL released and the map's reader lock held.
template <class F>
auto reading(const MapHandle& h, F&& f) {
  py::gil_scoped_release nogil;
  std::shared_lock lock(h.mutex);
  return f(h.map);
}

template <class T, class F>
py::array_t<T> perPoint(const MapHandle& h, const Rows<double>& points, F&& f) {
  const auto& p = checkRows(points, 3, "points", "x, y, z");
  py::array_t<T> out(p.shape(0));
  const double* in = p.data();
  T* o = out.mutable_data();
  const auto n = p.shape(0);
  reading(h, [&](const OccupancyMap& map) {
    for (py::ssize_t i = 0; i < n; ++i)
      o[i] = f(map, Eigen::Vector3d(in[3 * i], in[3 * i + 1], in[3 * i + 2]));
    return 0;
  });
  return out;
}

}  // namespace

void bindMap(py::module_& m) {
  const InsertOptions insert_defaults;
  py::class_<MapHandle>(m, "OccupancyMap", R"doc(
The occupancy map of the object's region of interest: an OctoMap octree (5 cm by default) with
OctoMap's sensor model. Unknown space is space without a node (occupancy 0.5).

Build one from a point cloud (``from_cloud``), read a ``.bt`` / ``.ot`` file (``load``), or start empty
and ``insert_sweep`` scans into it. Every method may be called from any Python thread; the long ones
release the GIL, and calls that modify the map wait for readers to finish.
)doc")
      .def(py::init([](double resolution) { return std::make_unique<MapHandle>(OccupancyMap(resolution)); }),
           py::kw_only(), py::arg("resolution") = 0.05,
           "An empty map of the given resolution in metres (0.05: SPEC section 1 step 3). Raises "
           "ValueError for a resolution that is not a positive number.")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            std::optional<OccupancyMap> map;
            {
              py::gil_scoped_release nogil;
              map.emplace(OccupancyMap::load(path.string()));
            }
            return std::make_unique<MapHandle>(std::move(*map));
          },
          py::arg("path"),
          "Reads a ``.bt`` or ``.ot`` file (chosen by content). Raises OSError when it cannot be read and "
          "ValueError when it is not an octree file.")
      .def_static(
          "from_cloud",
          [](const Rows<float>& points, const std::array<double, 3>& origin, double resolution,
             double max_range, int threads) {
            // What `vantage map --cloud ... --origin ... --resolution ... --max-range ... --threads ...`
            // does.
            auto h = std::make_unique<MapHandle>(OccupancyMap(resolution));
            InsertOptions options;
            options.max_range = max_range;
            options.threads = threads;
            insert(*h, toSweep(points, origin, std::nullopt), options);
            return h;
          },
          py::arg("points"), py::arg("origin") = std::array<double, 3>{0.0, 0.0, 0.0}, py::kw_only(),
          py::arg("resolution") = 0.05, py::arg("max_range") = insert_defaults.max_range,
          py::arg("threads") = insert_defaults.threads,
          R"doc(
A map built from one scan, as ``vantage map`` builds it: every point of ``points`` (an (N, 3) array,
metres) is a return seen from ``origin``; the cells along each ray are observed free and the end cell
occupied (OctoMap's insertPointCloud, bit for bit). ``max_range`` < 0: unlimited (OctoMap's default);
``threads`` 0: all cores (the map does not depend on it). Raises ValueError for non-finite input.
)doc")
      .def(
          "insert_sweep",
          [](MapHandle& h, const Rows<float>& points, const std::array<double, 3>& origin,
             const std::optional<Rows<float>>& void_directions, double max_range, bool clear_void_rays,
             double void_ray_range, bool clear_through_roi, int threads) {
            InsertOptions options;
            options.max_range = max_range;
            options.clear_void_rays = clear_void_rays;
            options.void_ray_range = void_ray_range;
            options.clear_through_roi = clear_through_roi;
            options.threads = threads;
            insert(h, toSweep(points, origin, void_directions), options);
          },
          py::arg("points"), py::arg("origin"), py::kw_only(), py::arg("void_directions") = py::none(),
          py::arg("max_range") = insert_defaults.max_range,
          py::arg("clear_void_rays") = insert_defaults.clear_void_rays,
          py::arg("void_ray_range") = insert_defaults.void_ray_range,
          py::arg("clear_through_roi") = insert_defaults.clear_through_roi,
          py::arg("threads") = insert_defaults.threads,
          R"doc(
Inserts one sweep taken from ``origin``: ``points`` are its returns ((N, 3), metres, map frame). With
``clear_void_rays``, each unit direction of ``void_directions`` ((M, 3): rays with no return) also
frees the cells up to ``void_ray_range`` metres. Only cells inside ``roi`` change when one is set;
a return outside it is ignored whole (OctoMap's bounding-box limit) unless ``clear_through_roi``,
which frees the ``roi`` cells its ray crosses (``map.clear_through_roi``).
Raises ValueError for non-finite input.
)doc")
      .def(
          "save",
          [](const MapHandle& h, const std::filesystem::path& path) {
            reading(h, [&](const OccupancyMap& map) {
              map.save(path.string());
              return 0;
            });
          },
          py::arg("path"),
          "Writes ``.bt`` (compact: free/occupied only) or ``.ot`` (log-odds kept), by the path's extension. "
          "Raises ValueError for another extension and OSError when the file cannot be written.")
      .def_property(
          "roi",
          [](const MapHandle& h) {
            return toTuple(reading(h, [](const OccupancyMap& map) { return map.roi(); }));
          },
          [](MapHandle& h, const std::optional<BoxTuple>& box) {
            py::gil_scoped_release nogil;
            std::unique_lock lock(h.mutex);
            if (box)
              h.map.setRoi(toAabb(*box));
            else
              h.map.clearRoi();
          },
          "Region of interest (x0, y0, z0, x1, y1, z1) or None: insertion changes only cells inside it, and "
          "it is the Scorer's default box. Setting an inverted box raises ValueError.")
      .def_property_readonly(
          "resolution",
          [](const MapHandle& h) {
            return reading(h, [](const OccupancyMap& map) { return map.resolution(); });
          },
          "Voxel edge in metres.")
      .def_property_readonly(
          "known_bounds",
          [](const MapHandle& h) {
            return toTuple(reading(h, [](const OccupancyMap& map) { return map.knownBounds(); }));
          },
          "Bounding box (x0, y0, z0, x1, y1, z1) of every node of the tree; None for an empty map.")
      .def_property_readonly(
          "leaf_count",
          [](const MapHandle& h) {
            return reading(h, [](const OccupancyMap& map) { return map.leafCount(); });
          },
          "Leaves of the octree (observed cells, merged where the tree is pruned).")
      .def_property_readonly(
          "occupied_leaf_count",
          [](const MapHandle& h) {
            return reading(h, [](const OccupancyMap& map) { return map.occupiedLeafCount(); });
          },
          "Leaves whose occupancy is above the threshold.")
      .def(
          "probability",
          [](const MapHandle& h, const Rows<double>& points) {
            return perPoint<double>(h, points, [](const OccupancyMap& map, const Eigen::Vector3d& p) {
              return map.probability(p);
            });
          },
          py::arg("points"),
          "Occupancy probability of the voxel containing each point of an (N, 3) array; 0.5 where unknown.")
      .def(
          "is_known",
          [](const MapHandle& h, const Rows<double>& points) {
            return perPoint<bool>(
                h, points, [](const OccupancyMap& map, const Eigen::Vector3d& p) { return map.isKnown(p); });
          },
          py::arg("points"), "Whether the voxel containing each point of an (N, 3) array has been observed.")
      .def("__repr__", [](const MapHandle& h) {
        return reading(h, [](const OccupancyMap& map) {
          return "<vantage.OccupancyMap resolution " + std::to_string(map.resolution()) + " m, " +
                 std::to_string(map.leafCount()) + " leaves>";
        });
      });

  m.def(
      "read_point_cloud",
      [](const std::filesystem::path& path) {
        PointCloud cloud;
        {
          py::gil_scoped_release nogil;
          cloud = io::readPointCloud(path.string());
        }
        return toArray(std::move(cloud));
      },
      py::arg("path"),
      "Reads a point cloud file as ``vantage map --cloud`` does (.pcd, .ply or x y z text, optionally "
      ".bz2): an (N, 3) float32 array. Raises OSError when it cannot be read and ValueError when it is "
      "malformed.");
}

}  // namespace vantage::python
