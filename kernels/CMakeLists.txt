# kernels: the ground floor. Math and hot loops (entropy, closed-form segment gains, ray patterns,
# voxel walks); no knowledge of files, planners or the mission.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/vantage/version.hpp @ONLY)

vantage_add_layer(kernels
  SOURCES
    src/geometry.cpp
    src/ray_pattern.cpp
  PUBLIC_DEPS
    Eigen3::Eigen
    octomap
    TBB::tbb)

# Further sources are added per area with target_sources(vantage_kernels PRIVATE ...) below.

# --- information-gain scoring ---
target_sources(vantage_kernels PRIVATE
  src/gain.cpp
  src/information_weights.cpp
  src/reference_walk.cpp
  src/terrain.cpp)

# --- TBB under ThreadSanitizer (empty in other builds) ---
target_sources(vantage_kernels PRIVATE src/tbb_tsan.cpp)
