# The `vantage` command-line program: one executable, one subcommand per job.
add_executable(vantage_cli
  main.cpp
  arguments.cpp
  ranks.cpp
  cmd_info.cpp)
set_target_properties(vantage_cli PROPERTIES OUTPUT_NAME vantage)
target_link_libraries(vantage_cli PRIVATE vantage::vantage CLI11::CLI11 nlohmann_json::nlohmann_json)
vantage_set_warnings(vantage_cli)
# MPI (optional, VANTAGE_WITH_MPI): `mpirun -np N vantage score` shards the candidates (ranks.hpp).
if(VANTAGE_MPI_FOUND)
  target_link_libraries(vantage_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vantage_cli PRIVATE VANTAGE_HAVE_MPI=1)
endif()
# Subcommands are added per area with target_sources(vantage_cli PRIVATE cmd_<name>.cpp) below.

# --- mapping (map, coverage) ---
target_sources(vantage_cli PRIVATE cmd_map.cpp cmd_coverage.cpp)

# --- world (scene, scan, survey) ---
target_sources(vantage_cli PRIVATE cmd_scene.cpp cmd_scan.cpp cmd_survey.cpp ground_bound_cache.cpp
  ground_bound_cache.hpp)

# --- mission (simulate, experiments) ---
target_sources(vantage_cli PRIVATE cmd_simulate.cpp cmd_experiments.cpp mission_run.cpp mission_run.hpp
  run_record.cpp run_record.hpp)

# --- information-gain scoring ---
target_sources(vantage_cli PRIVATE cmd_score.cpp)
