# io: reads and writes files (meshes, point clouds, scene files, maps, CSV/JSON reports).
# Sits on kernels only.
vantage_add_layer(io
  SOURCES
    src/atomic_file.cpp
    src/candidates_csv.cpp
    src/config_tree.cpp
    src/svg.cpp
  PUBLIC_DEPS
    vantage::kernels
  PRIVATE_DEPS
    yaml-cpp)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
target_include_directories(vantage_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})

# Further sources are added per area with target_sources(vantage_io PRIVATE ...) below.

# --- point clouds ---
target_sources(vantage_io PRIVATE src/bzip2.cpp src/point_cloud_io.cpp)
target_link_libraries(vantage_io PRIVATE BZip2::BZip2)

# --- simulated world: meshes, scene files ---
target_sources(vantage_io PRIVATE
  src/mesh_io.cpp
  src/scene_file.cpp)
target_link_libraries(vantage_io PRIVATE assimp::assimp yaml-cpp)
