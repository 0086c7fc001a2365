# Catch2 v2 test suite. Every TEST_CASE carries exactly one category tag — [unit], [property],
# [determinism] or [integration] — and, when it takes more than a few seconds, also [slow].
# CTest labels follow the tags; the default run (scripts/test.sh) excludes the `slow` label.
include(Catch)

add_executable(vantage_tests
  main.cpp
  kernels/test_entropy.cpp
  kernels/test_information_weights.cpp
  kernels/test_ray_pattern.cpp
  kernels/test_tbb_parallel.cpp
  io/test_candidates_csv.cpp
  io/test_atomic_file.cpp
  io/test_config_tree.cpp
  io/test_fuzz_regressions.cpp
  io/test_svg.cpp
  planners/test_costs.cpp
  engine/test_occupancy_map.cpp
  engine/test_octree_reader.cpp
  engine/test_parallel.cpp
  cli/test_cli.cpp
  cli/test_cli_bad_input.cpp)

# --- information-gain scoring ---
target_sources(vantage_tests PRIVATE
  scoring/test_grid_build.cpp
  scoring/test_grid_ties.cpp
  scoring/test_incremental_scene.cpp
  scoring/test_ray_differential.cpp
  scoring/test_scoring.cpp
  scoring/test_score_cli.cpp)



# --- simulated world: meshes, scenes, LiDAR ---
target_sources(vantage_tests PRIVATE
  io/test_mesh_io.cpp
  engine/test_scene.cpp
  engine/test_ground_bound.cpp
  engine/test_corpus.cpp
  engine/test_lidar.cpp
  cli/test_scan_coverage.cpp)



# --- map building, sweep processing, coverage, point clouds ---
target_sources(vantage_tests PRIVATE
  engine/test_map_builder.cpp
  io/test_point_cloud_io.cpp
  engine/test_sweep_processing.cpp
  engine/test_coverage.cpp
  cli/test_cli_map.cpp)
target_link_libraries(vantage_tests PRIVATE BZip2::BZip2)



# --- planners: elevation, traversability, RRT/RRT*, costs ---
target_sources(vantage_tests PRIVATE
  planners/test_traversability.cpp
  planners/test_terrain_planner.cpp
  planners/test_nbv_selector.cpp)



# --- mission ---
target_sources(vantage_tests PRIVATE
  engine/test_mission_report.cpp
  engine/test_path_safety.cpp
  engine/test_mission.cpp
  engine/test_walk_map.cpp
  cli/test_experiments_compare.cpp
  engine/test_first_decision.cpp)



target_link_libraries(vantage_tests PRIVATE vantage::vantage Catch2::Catch2 nlohmann_json::nlohmann_json)
target_include_directories(vantage_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(vantage_tests PRIVATE
  VANTAGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VANTAGE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
  $<$<TARGET_EXISTS:vantage_cli>:VANTAGE_CLI_PATH="$<TARGET_FILE:vantage_cli>">)
if(VANTAGE_MPI_FOUND AND VANTAGE_MPIEXEC)
  # The program was built with MPI: the tests also run it under mpirun.
  target_compile_definitions(vantage_tests PRIVATE VANTAGE_CLI_MPI=1 VANTAGE_MPIEXEC="${VANTAGE_MPIEXEC}")
endif()
if(TARGET vantage_cli)
  add_dependencies(vantage_tests vantage_cli)
endif()
vantage_set_warnings(vantage_tests)

# The programs the tests run keep their caches (the ground-visible bounds) in the build tree, not
# in the user's home.
set(_test_env "VANTAGE_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/cache")
foreach(_category unit property determinism integration)
  catch_discover_tests(vantage_tests
    TEST_SPEC "[${_category}]~[slow]"
    PROPERTIES LABELS ${_category} ENVIRONMENT "${_test_env}")
endforeach()
catch_discover_tests(vantage_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow ENVIRONMENT "${_test_env}")

# Embedding check: install Vantage into a prefix inside the build tree, then configure, build and
# run the consumer project in tests/consumer against the installed package only: the smoke test, the
# two programs of docs/EMBEDDING.md (checked to be quoted there as they are), and the Python package.
set(_consumer_python "")
if(TARGET vantage_python)
  set(_consumer_python -D PYTHON=${VANTAGE_PYTHON_EXECUTABLE} -D PYTHON_DIR=${VANTAGE_PYTHON_INSTALL_DIR})
endif()
add_test(NAME consumer_project_against_installed_package
  COMMAND ${CMAKE_COMMAND}
    -D VANTAGE_BINARY_DIR=${PROJECT_BINARY_DIR}
    -D CONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -D WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -D BUILD_TYPE=$<CONFIG>
    -D EMBEDDING_DOC=${PROJECT_SOURCE_DIR}/docs/EMBEDDING.md
    -D MAP=${CMAKE_CURRENT_SOURCE_DIR}/data/octree_bt/geb079.bt
    ${_consumer_python}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer_project_against_installed_package PROPERTIES LABELS integration TIMEOUT 900)
