# libFuzzer targets, one per loader (docs/RELIABILITY.md). Configured only with
# -DVANTAGE_BUILD_FUZZERS=ON and clang (cmake/VantageSanitizers.cmake), in the ASan + UBSan tree that
# the sanitizer test run also uses (build/asan; scripts/fuzz.sh). Each seed corpus is
# corpus/<target>/; inputs that once broke a loader are kept in tests/data/fuzz/<target>/ and
# replayed by the Catch2 suite.

# Coverage instrumentation for the library the targets fuzz (the loaders) and for the targets' own
# sources; only the targets link libFuzzer's main. The rest of the tree stays without it, so the tree
# that builds both the fuzzers and the test suite (build/asan, scripts/test.sh --sanitize
# address,undefined) runs the engine's tests at the speed of a plain ASan build.
target_compile_options(vantage_io PRIVATE -fsanitize=fuzzer-no-link)

function(vantage_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "DEFINITIONS;LIBRARIES;SOURCES" ${ARGN})
  add_executable(${name} ${source} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vantage::io ${ARG_LIBRARIES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  vantage_set_warnings(${name})
  set_property(GLOBAL APPEND PROPERTY VANTAGE_FUZZERS ${name})
endfunction()

foreach(_format pcd ply xyz)
  vantage_add_fuzzer(fuzz_${_format} fuzz_point_cloud.cpp DEFINITIONS VANTAGE_FUZZ_EXTENSION=".${_format}")
endforeach()
vantage_add_fuzzer(fuzz_bz2 fuzz_point_cloud.cpp
  DEFINITIONS VANTAGE_FUZZ_EXTENSION=".bz2" VANTAGE_FUZZ_COMPRESS
  LIBRARIES BZip2::BZip2)

# The map loader is the one part of the engine these need (the map, its file reader and the thread
# arena it reads in): compiling it here keeps Embree, OMPL and the rest of the engine out of the
# fuzzing build (and its build time).
foreach(_format bt ot)
  vantage_add_fuzzer(fuzz_octree_${_format} fuzz_octree.cpp
    SOURCES ${PROJECT_SOURCE_DIR}/engine/src/map/occupancy_map.cpp
            ${PROJECT_SOURCE_DIR}/engine/src/map/octree_file.cpp
            ${PROJECT_SOURCE_DIR}/engine/src/parallel.cpp
    DEFINITIONS VANTAGE_FUZZ_EXTENSION=".${_format}")
  target_include_directories(fuzz_octree_${_format} PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
endforeach()

vantage_add_fuzzer(fuzz_candidates_csv fuzz_candidates_csv.cpp)
vantage_add_fuzzer(fuzz_scene_file fuzz_scene_file.cpp)
vantage_add_fuzzer(fuzz_config_tree fuzz_config_tree.cpp)

get_property(_fuzzers GLOBAL PROPERTY VANTAGE_FUZZERS)
add_custom_target(fuzzers DEPENDS ${_fuzzers})
