# The Python module's tests (pytest), with the module built into build/python.
add_test(NAME python.pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PRIMGRASP_BINARY=$<TARGET_FILE:primgrasp>;PRIMGRASP_SOURCE_ROOT=${PRIMGRASP_SOURCE_ROOT};PRIMGRASP_BUILD_DIR=${CMAKE_BINARY_DIR}")
