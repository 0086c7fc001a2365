// Internal to the Python module `vantage._vantage`: what its binding files share.
//
// Threading: every function that does real work releases the GIL, so Python threads run while it
// works. The objects Python holds (a map, a scorer) each carry a reader-writer lock, taken only after
// the GIL is released (never block on a lock while holding the GIL: its holder may need the GIL to
// finish), so that calls which the C++ API forbids to overlap (a map insertion during a scorer's
// setMap, setMap during score) wait for each other instead.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <optional>
#include <shared_mutex>
#include <string>

#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/geometry.hpp"

namespace vantage::python {

namespace py = pybind11;

/// An occupancy map as Python holds it.
struct MapHandle {
  OccupancyMap map;
  mutable std::shared_mutex mutex;

  explicit MapHandle(OccupancyMap m) : map(std::move(m)) {}
};

/// A box as Python spells it, like `vantage score --roi`: (x0, y0, z0, x1, y1, z1).
using BoxTuple = std::array<double, 6>;
[[nodiscard]] inline Aabb toAabb(const BoxTuple& b) {
  return Aabb{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
}
[[nodiscard]] inline py::tuple toTuple(const Aabb& a) {
  return py::make_tuple(a.min.x(), a.min.y(), a.min.z(), a.max.x(), a.max.y(), a.max.z());
}
/// The same for an optional box: None when there is none.
[[nodiscard]] inline py::object toTuple(const std::optional<Aabb>& a) {
  return a ? py::object(toTuple(*a)) : py::object(py::none());
}

/// An array argument as the engine reads it: C-contiguous, of T, converted by numpy from anything it
/// can convert (a list of lists, another dtype, a strided view).
template <class T>
using Rows = py::array_t<T, py::array::c_style | py::array::forcecast>;

/// Checks that `a` has shape (N, columns); raises ValueError naming `what` and the columns otherwise.
template <class T>
const Rows<T>& checkRows(const Rows<T>& a, py::ssize_t columns, const char* what, const char* names) {
  if (a.ndim() != 2 || a.shape(1) != columns) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + " must be an (N, " + std::to_string(columns) + ") array of " +
                          names + ", got shape " + shape);
  }
  return a;
}

void bindMap(py::module_& m);
void bindScorer(py::module_& m);
void bindScene(py::module_& m);

}  // namespace vantage::python
