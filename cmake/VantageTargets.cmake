# Helpers shared by Vantage's own targets. Warnings are applied per target, never globally, so an
# embedder's flags and third-party headers are left alone.

function(vantage_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  endif()
  if(VANTAGE_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

# vantage_add_layer(<name> SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Declares the library target vantage_<name> with alias vantage::<name>, its include directory
# <name>/include, and Vantage's warnings.
function(vantage_add_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target vantage_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(vantage::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME vantage_${name})
  target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  vantage_set_warnings(${target})
endfunction()
