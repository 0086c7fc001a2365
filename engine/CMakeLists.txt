# engine: the occupancy map, the Embree scene built from octree leaves, TBB arenas, the simulated
# world and the mission loop that ties planners and scoring together. Sits on io, planners, kernels.
# Sources by room, in the pipeline's order: src/map/ (the occupancy map, sweeps into it, coverage),
# src/scoring/ (the Embree scene of the map's leaves, rays integrated over it), src/world/ (scenes and
# the simulated LiDAR), src/mission/ (the loop, its configuration, reports and the simulated mission).
vantage_add_layer(engine
  SOURCES
    src/build_info.cpp
    src/map/occupancy_map.cpp
    src/map/map_file.cpp
    src/map/octree_file.cpp
    src/map/octree_file.hpp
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
target_sources(vantage_engine PRIVATE
  src/scoring/brick_grid.cpp
  src/scoring/brick_grid.hpp
  src/scoring/scene_build.cpp
  src/scoring/scorer.cpp
  src/scoring/scorer_impl.hpp
  src/scoring/score_settings.cpp)



# --- simulated world: scenes, LiDAR ---
# The Gazebo models of the fixture scenes (scenes/models/, each with its PROVENANCE and licence) are
# compiled into the library, so built-in scenes need no files at run time.
set(_vantage_models
  embedded_suv_obj ${PROJECT_SOURCE_DIR}/scenes/models/car_suv/suv.obj
  embedded_house_1_dae ${PROJECT_SOURCE_DIR}/scenes/models/house_1/house_1.dae
  embedded_water_tower_dae ${PROJECT_SOURCE_DIR}/scenes/models/industrial_water_tower/water_tower.dae)
set(_names "")
set(_files "")
list(LENGTH _vantage_models _len)
math(EXPR _last "${_len} - 1")
foreach(_i RANGE 0 ${_last} 2)
  math(EXPR _j "${_i} + 1")
  list(GET _vantage_models ${_i} _name)
  list(GET _vantage_models ${_j} _file)
  list(APPEND _names ${_name})
  list(APPEND _files ${_file})
endforeach()
string(REPLACE ";" "|" _names "${_names}")  # "|"-separated: a ";" would split the command line
string(REPLACE ";" "|" _files_arg "${_files}")
set(_embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_models.cpp)
add_custom_command(OUTPUT ${_embedded}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${_embedded}" "-DNAMES=${_names}" "-DFILES=${_files_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the built-in scenes' meshes"
  VERBATIM)
# The scene collections (scenes/corpus, scenes/held_out) are files read at run time: the source
# tree's when it is there, else the installed copy.
include(GNUInstallDirs)
set_source_files_properties(src/world/scene.cpp PROPERTIES COMPILE_DEFINITIONS
  "VANTAGE_SOURCE_SCENES_DIR=\"${PROJECT_SOURCE_DIR}/scenes\";VANTAGE_INSTALLED_SCENES_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/vantage/scenes\"")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage/scenes
  PATTERN "*.py" EXCLUDE)
target_sources(vantage_engine PRIVATE
  src/world/scene.cpp
  src/world/builtin_scenes.cpp
  src/world/ground_bound.cpp
  src/world/builtin_yard.cpp
  src/world/lidar.cpp
  src/world/path_safety.cpp
  ${_embedded})



# --- map building, sweep processing, coverage ---
target_sources(vantage_engine PRIVATE
  src/map/map_builder.cpp
  src/map/sweep_processing.cpp
  src/map/coverage.cpp)
target_link_libraries(vantage_engine PRIVATE nanoflann::nanoflann)



# --- mission loop ---
target_sources(vantage_engine PRIVATE
  src/mission/mission.cpp
  src/mission/terrain_occlusion.cpp
  src/mission/walk_map.cpp
  src/mission/mission_config.cpp
  src/mission/mission_report.cpp
  src/mission/simulation.cpp
  src/mission/simulation_checkpoint.cpp)
target_link_libraries(vantage_engine PRIVATE nlohmann_json::nlohmann_json)

set_source_files_properties(src/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "VANTAGE_OCTOMAP_VERSION=\"${octomap_VERSION}\";VANTAGE_OMPL_VERSION=\"${OMPL_VERSION}\"")
