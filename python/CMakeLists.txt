# The Python package `vantage`: the compiled module vantage._vantage (pybind11) and the package around
# it, laid out in <build>/python/vantage so that PYTHONPATH=<build>/python imports it from the build
# tree, and installed beside the libraries.

# The interpreter: Python3_EXECUTABLE when given, else the first python3 on PATH that can import numpy
# (the module needs it at run time) and, with the tests, pytest. A machine whose first python3 is a
# separate installation without them (pyenv, say) then still builds for the one that has them, e.g.
# Debian's with python3-numpy and python3-pytest.
function(_vantage_python_has_modules result candidate)
  execute_process(COMMAND "${candidate}" -c "import ${_vantage_python_modules}"
                  RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _rc EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endfunction()
if(NOT Python3_EXECUTABLE)
  set(_vantage_python_modules numpy)
  if(VANTAGE_BUILD_TESTS)
    set(_vantage_python_modules "numpy, pytest")
  endif()
  find_program(_vantage_python3 NAMES python3 VALIDATOR _vantage_python_has_modules NO_CACHE)
  if(_vantage_python3)
    set(Python3_EXECUTABLE "${_vantage_python3}" CACHE FILEPATH "Python interpreter the package is built for")
  else()
    message(WARNING "No python3 on PATH can import ${_vantage_python_modules}: the Python package is built for "
                    "the first python3 found, and needs numpy to be imported, pytest to be tested "
                    "(Debian: python3-numpy, python3-pytest)")
  endif()
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
set(VANTAGE_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "The interpreter of the Python package")

set(VANTAGE_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR})
# NO_EXTRAS: no link-time optimisation of the thin binding layer (the work is in the libraries, built
# without it), which only slowed the link.
pybind11_add_module(vantage_python MODULE NO_EXTRAS
  src/bindings.hpp
  src/module.cpp
  src/map.cpp
  src/scorer.cpp
  src/simulate.cpp)
set_target_properties(vantage_python PROPERTIES
  OUTPUT_NAME _vantage
  LIBRARY_OUTPUT_DIRECTORY ${VANTAGE_PYTHON_BUILD_DIR}/vantage)
target_link_libraries(vantage_python PRIVATE vantage::vantage)
vantage_set_warnings(vantage_python)

# The pure-Python half, copied beside the module (re-copied when it changes).
set(_vantage_python_files __init__.py _vantage.pyi py.typed)
foreach(_file ${_vantage_python_files})
  configure_file(vantage/${_file} ${VANTAGE_PYTHON_BUILD_DIR}/vantage/${_file} COPYONLY)
endforeach()

# Installed into the interpreter's own site directory when it lies under the install prefix (Debian's
# python3 with the default /usr/local: lib/python3.11/dist-packages, on its path), else into
# lib/pythonX.Y/site-packages under the prefix (add it to PYTHONPATH).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sysconfig, os; print(os.path.relpath(sysconfig.get_path('platlib'), r'${CMAKE_INSTALL_PREFIX}'))"
  OUTPUT_VARIABLE _vantage_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0 OR _vantage_site MATCHES "^\\.\\.")
  set(_vantage_site "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
set(VANTAGE_PYTHON_INSTALL_DIR "${_vantage_site}" CACHE STRING
    "Where the Python package is installed, relative to the install prefix")
install(TARGETS vantage_python LIBRARY DESTINATION ${VANTAGE_PYTHON_INSTALL_DIR}/vantage)
list(TRANSFORM _vantage_python_files PREPEND vantage/)
install(FILES ${_vantage_python_files} DESTINATION ${VANTAGE_PYTHON_INSTALL_DIR}/vantage)

if(VANTAGE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
