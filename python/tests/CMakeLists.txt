# The Python package's tests (pytest), run by CTest from the build tree. Every test carries exactly one
# category marker, unit or integration (conftest.py enforces it), and CTest labels follow the markers
# as they follow the Catch2 tags. None is slow yet: a `slow` marker would need its own CTest entry.
set(_env
  "PYTHONPATH=${VANTAGE_PYTHON_BUILD_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "VANTAGE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(TARGET vantage_cli)
  list(APPEND _env "VANTAGE_CLI=$<TARGET_FILE:vantage_cli>")  # the tests compare with the program
endif()
foreach(_category unit integration)
  add_test(NAME python_${_category}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -m ${_category}
            --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-${_category} ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${_category} PROPERTIES LABELS ${_category} ENVIRONMENT "${_env}" TIMEOUT 900)
endforeach()
