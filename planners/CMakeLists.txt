# planners: elevation map, traversability, OMPL candidate sampling (RRT) and paths (RRT*), costs and
# utility. Knows scoring only through an interface it is handed. Sits on kernels only.
vantage_add_layer(planners
  SOURCES
    src/costs.cpp
    src/elevation_map.cpp
    src/nbv_selector.cpp
    src/terrain_planner.cpp
    src/traversability.cpp
  PUBLIC_DEPS
    vantage::kernels
  PRIVATE_DEPS
    ${OMPL_LIBRARIES})
target_include_directories(vantage_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# Further sources are added per area with target_sources(vantage_planners PRIVATE ...) below.
