# engine: the occupancy map, the Embree scene built from octree leaves, TBB arenas, the simulated
# world and the mission loop that ties planners and scoring together. Sits on io, planners, kernels.
vantage_add_layer(engine
  SOURCES
    src/build_info.cpp
    src/occupancy_map.cpp
    src/parallel.cpp
  PUBLIC_DEPS
    vantage::kernels
    vantage::io
    vantage::planners
  PRIVATE_DEPS
    embree
    ${OMPL_LIBRARIES})
target_include_directories(vantage_engine SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# --- information-gain scoring (Embree over octree leaves) ---
# target_sources(vantage_engine PRIVATE ...)



# --- simulated world: scenes, LiDAR ---



# --- map building, sweep processing, coverage ---
target_sources(vantage_engine PRIVATE
  src/map_builder.cpp
  src/sweep_processing.cpp
  src/coverage.cpp)
target_link_libraries(vantage_engine PRIVATE nanoflann::nanoflann)



# --- mission loop ---
target_sources(vantage_engine PRIVATE
  src/mission_report.cpp)
target_link_libraries(vantage_engine PRIVATE nlohmann_json::nlohmann_json)

set_source_files_properties(src/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "VANTAGE_OCTOMAP_VERSION=\"${octomap_VERSION}\";VANTAGE_OMPL_VERSION=\"${OMPL_VERSION}\"")
