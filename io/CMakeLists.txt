# io: reads and writes files (meshes, point clouds, scene files, maps, CSV/JSON reports).
# Sits on kernels only.
vantage_add_layer(io
  SOURCES
    src/candidates_csv.cpp
  PUBLIC_DEPS
    vantage::kernels)

# Further sources are added per area with target_sources(vantage_io PRIVATE ...) below.

# --- simulated world: meshes, scene files ---
target_sources(vantage_io PRIVATE
  src/mesh_io.cpp
  src/scene_file.cpp)
target_link_libraries(vantage_io PRIVATE assimp::assimp yaml-cpp)
