# io: reads and writes files (meshes, point clouds, scene files, maps, CSV/JSON reports).
# Sits on kernels only.
vantage_add_layer(io
  SOURCES
    src/candidates_csv.cpp
  PUBLIC_DEPS
    vantage::kernels)

# Further sources are added per area with target_sources(vantage_io PRIVATE ...) below.

# --- point clouds ---
target_sources(vantage_io PRIVATE src/point_cloud_io.cpp)
target_link_libraries(vantage_io PRIVATE BZip2::BZip2)
