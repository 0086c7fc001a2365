# Sanitizer and fuzzing builds, for people working on Vantage (scripts/test.sh --sanitize,
# scripts/fuzz.sh; docs/RELIABILITY.md). Both instrument every target of the tree, so they are
# set here for the whole build rather than per target, and only when asked for.
#
#   VANTAGE_SANITIZE=address,undefined   AddressSanitizer + UndefinedBehaviorSanitizer
#   VANTAGE_SANITIZE=thread              ThreadSanitizer
#   VANTAGE_BUILD_FUZZERS=ON             the libFuzzer targets of tests/fuzz (clang only); implies
#                                        address,undefined when VANTAGE_SANITIZE is empty, and may
#                                        share the tree with the test suite

set(VANTAGE_SANITIZE "" CACHE STRING "Comma-separated sanitizers for the whole tree (address,undefined or thread)")
option(VANTAGE_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (requires clang)" OFF)

set(_vantage_sanitize "${VANTAGE_SANITIZE}")
if(VANTAGE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VANTAGE_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(_vantage_sanitize STREQUAL "")
    set(_vantage_sanitize "address,undefined")
  endif()
  # Coverage instrumentation goes on the loaders only (tests/fuzz/CMakeLists.txt), so the same tree
  # can also build the test suite without slowing the engine's code down with it.
endif()

if(NOT _vantage_sanitize STREQUAL "")
  if(_vantage_sanitize MATCHES "thread" AND _vantage_sanitize MATCHES "address")
    message(FATAL_ERROR "VANTAGE_SANITIZE: thread cannot be combined with address")
  endif()
  # Frame pointers keep the reports' stacks whole; the build type decides optimisation and debug info.
  add_compile_options(-fsanitize=${_vantage_sanitize} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_vantage_sanitize})
  if(_vantage_sanitize MATCHES "thread")
    # TBB's headers then call tbb::detail::r1::call_itt_notify where a task tree is joined and a
    # wait ends; kernels/src/tbb_tsan.cpp turns those calls into TSan annotations (docs/RELIABILITY.md).
    add_compile_definitions(TBB_USE_PROFILING_TOOLS=2)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      # TBB's header code left as uninstrumented as its library (the list says why).
      add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/tsan_ignorelist.txt)
    endif()
  endif()
  if(_vantage_sanitize MATCHES "undefined")
    # A UBSan report fails the run instead of printing and carrying on.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
