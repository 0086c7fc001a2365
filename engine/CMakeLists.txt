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
target_sources(vantage_engine PRIVATE src/scorer.cpp)



# --- simulated world: scenes, LiDAR ---



# --- map building, sweep processing, coverage ---



# --- mission loop ---

set_source_files_properties(src/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "VANTAGE_OCTOMAP_VERSION=\"${octomap_VERSION}\";VANTAGE_OMPL_VERSION=\"${OMPL_VERSION}\"")
