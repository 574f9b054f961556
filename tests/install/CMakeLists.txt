# `cmake --install` into a temporary prefix, moved, then used: the installed binary and Python
# module find the installed data, and consumer/ builds against find_package(primgrasp).
if(PRIMGRASP_BUILD_PYTHON)
  set(_python_dir ${PRIMGRASP_PYTHON_INSTALL_DIR})
else()
  set(_python_dir "")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
          ${PRIMGRASP_SOURCE_ROOT} ${Python3_EXECUTABLE} "${_python_dir}")
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)
