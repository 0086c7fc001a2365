# Vantage: Next-Best-View active mapping engine (Wang, Ramezani, Fallon, ICRA 2020).
cmake_minimum_required(VERSION 3.25)
project(vantage VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Information-gain Next-Best-View engine for active 3-D mapping")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Tests, benchmarks and the program are for people working on Vantage itself; an embedder that
# pulls Vantage in with add_subdirectory() or FetchContent gets only the libraries.
set(_vantage_top OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_vantage_top ON)
endif()
option(VANTAGE_BUILD_TESTS "Build the Catch2 test suite" ${_vantage_top})
option(VANTAGE_BUILD_BENCH "Build the Google Benchmark executables" ${_vantage_top})
option(VANTAGE_BUILD_CLI "Build the vantage command-line program" ${_vantage_top})
option(VANTAGE_BUILD_PYTHON "Build the Python package vantage (pybind11)" ${_vantage_top})
option(VANTAGE_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(VANTAGE_UNITY_BUILD "Compile the test suite, the program and the Python module in a few large units" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(VantageTargets)
include(VantageSanitizers)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(ompl REQUIRED)
find_package(assimp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(BZip2 REQUIRED)

add_subdirectory(kernels)
add_subdirectory(io)
add_subdirectory(planners)
add_subdirectory(engine)

# vantage::vantage: everything an embedder links.
add_library(vantage INTERFACE)
add_library(vantage::vantage ALIAS vantage)
target_link_libraries(vantage INTERFACE vantage_kernels vantage_io vantage_planners vantage_engine)
set_target_properties(vantage PROPERTIES EXPORT_NAME vantage)

if(VANTAGE_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  # OpenMPI (libopenmpi-dev) lets `mpirun -np N vantage score` spread the candidates over processes
  # and machines (docs/SCALING.md). AUTO: use it when found; ON: require it; OFF: never.
  set(VANTAGE_WITH_MPI AUTO CACHE STRING "Build the program with MPI: AUTO, ON or OFF")
  set(VANTAGE_MPI_FOUND FALSE)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only; not the deprecated C++ bindings
  if(NOT VANTAGE_WITH_MPI STREQUAL "OFF")
    if(VANTAGE_WITH_MPI STREQUAL "ON")
      find_package(MPI REQUIRED COMPONENTS CXX)
    else()
      find_package(MPI QUIET COMPONENTS CXX)
    endif()
    set(VANTAGE_MPI_FOUND ${MPI_CXX_FOUND})
  endif()
  find_program(VANTAGE_MPIEXEC NAMES mpirun mpiexec)
  add_subdirectory(cli)
endif()

if(VANTAGE_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
endif()

if(VANTAGE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(VANTAGE_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(VANTAGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(VANTAGE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Unity build of the front ends only: the test files, the program's commands and the binding files
# each parse the same heavy headers (Catch2, CLI11, pybind11, Eigen, nlohmann/json) and compile the
# same inline code again, so a cold build of them takes about half the time in batches of 8. CI
# turns it on (.ci/run); day-to-day work leaves it off, where one edit would recompile a whole batch.
# The libraries stay one unit per file: they are the code under test, compiled as embedders do.
if(VANTAGE_UNITY_BUILD)
  foreach(_target vantage_tests vantage_cli vantage_python)
    if(TARGET ${_target})
      set_target_properties(${_target} PROPERTIES UNITY_BUILD ON)
    endif()
  endforeach()
endif()

# ---- install / export -------------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS vantage vantage_kernels vantage_io vantage_planners vantage_engine
        EXPORT vantageTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(_layer kernels io planners engine)
  install(DIRECTORY ${_layer}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/vantage/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vantage)
install(EXPORT vantageTargets NAMESPACE vantage::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
configure_package_config_file(cmake/vantageConfig.cmake.in
        ${PROJECT_BINARY_DIR}/vantageConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vantageConfig.cmake ${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
if(VANTAGE_BUILD_CLI)
  install(TARGETS vantage_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
