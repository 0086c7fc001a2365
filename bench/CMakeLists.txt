# Google Benchmark executables. Always measure a Release build (scripts/bench.sh does); every
# benchmark checks its result before timing and reports against a baseline in the same run.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "Benchmarks are built in ${CMAKE_BUILD_TYPE}; figures are only meaningful in Release")
endif()

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE vantage::vantage benchmark::benchmark)
vantage_set_warnings(bench_kernels)

# --- planners: elevation, traversability, RRT/RRT*, costs ---
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE vantage::vantage benchmark::benchmark)
vantage_set_warnings(bench_planning)
