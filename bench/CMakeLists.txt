# Google Benchmark executables. Always measure a Release build (scripts/bench.sh does); every
# benchmark checks its result before timing and reports against a baseline in the same run.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "Benchmarks are built in ${CMAKE_BUILD_TYPE}; figures are only meaningful in Release")
endif()

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE vantage::vantage benchmark::benchmark)
vantage_set_warnings(bench_kernels)

# --- map building ---
add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE vantage::vantage benchmark::benchmark)
target_include_directories(bench_mapping PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_mapping PRIVATE VANTAGE_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
vantage_set_warnings(bench_mapping)

# --- simulated world: LiDAR ---
add_executable(bench_lidar bench_lidar.cpp)
target_link_libraries(bench_lidar PRIVATE vantage::vantage benchmark::benchmark)
vantage_set_warnings(bench_lidar)

# --- information-gain scoring ---
add_executable(bench_scoring bench_scoring.cpp)
target_link_libraries(bench_scoring PRIVATE vantage::vantage benchmark::benchmark)
vantage_set_warnings(bench_scoring)

# --- planners: elevation, traversability, RRT/RRT*, costs ---
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE vantage::vantage benchmark::benchmark)
vantage_set_warnings(bench_planning)
