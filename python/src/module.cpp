// The compiled half of the Python package `vantage` (imported as vantage._vantage): Vantage's
// errors become Python's, with the one-line messages the `vantage` program prints.
#include <exception>

#include "bindings.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/version.hpp"

namespace vantage::python {
namespace {

void translateErrors(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
  } catch (const InputError& e) {
    PyErr_SetString(PyExc_ValueError, e.what());  // bad input, like the program's status 2
  } catch (const FileError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
  }
}

}  // namespace
}  // namespace vantage::python

PYBIND11_MODULE(_vantage, m) {
  using namespace vantage::python;
  m.doc() = "Vantage's engine: occupancy maps, information-gain scoring, simulated scenes and missions.";
  m.attr("__version__") = VANTAGE_VERSION_STRING;
  py::register_local_exception_translator(&translateErrors);
  bindMap(m);
  bindScorer(m);
  bindScene(m);
}
