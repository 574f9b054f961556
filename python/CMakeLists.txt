# The Python module `primgrasp` (pybind11): build/python/primgrasp*.so, importable with
# PYTHONPATH=build/python; installed into <prefix>/${PRIMGRASP_PYTHON_INSTALL_DIR}.
# Debian's interpreter, the one python3-numpy and python3-pytest (scripts/setup.sh) are for, unless
# another is given; a python3 found first on PATH (pyenv, a venv) may lack them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

pybind11_add_module(primgrasp_python MODULE primgrasp_module.cc)
set_target_properties(primgrasp_python PROPERTIES
  OUTPUT_NAME primgrasp LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(primgrasp_python PRIVATE primgrasp_pipeline)

# Debian's layout (python3 finds <prefix>/lib/python3/dist-packages for /usr and /usr/local).
set(PRIMGRASP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the Python module goes, relative to the install prefix")
install(TARGETS primgrasp_python LIBRARY DESTINATION ${PRIMGRASP_PYTHON_INSTALL_DIR})
