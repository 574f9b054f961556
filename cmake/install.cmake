# What `cmake --install build --prefix P` puts in P:
#   bin/primgrasp                        the command line
#   lib/libprimgrasp.so                  the pipeline and every module under it, one library
#   include/primgrasp/<module>/*.h       their public headers (#include "pipeline/plan_scene.h")
#   share/primgrasp/{hands,arms,models,worlds}   the bundled data (model::DataDirCandidates)
#   lib/cmake/primgrasp/                 the package: find_package(primgrasp), primgrasp::primgrasp
# PCL, FCL, OctoMap, qhull, MuJoCo, urdfdom and yaml-cpp are private to the library; its headers
# need Eigen and nlohmann_json only.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PRIMGRASP_LIBRARY_PARTS primgrasp_model primgrasp_sim primgrasp_hand primgrasp_arm
    primgrasp_quality primgrasp_planning primgrasp_perception primgrasp_physics primgrasp_pipeline)
# The parts go into a shared library (and the Python module) as they are.
set_target_properties(${PRIMGRASP_LIBRARY_PARTS} PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The parts' objects, linked once more; linking the parts themselves after them brings their
# private dependencies and adds no object (each symbol is defined already).
set(_objects "")
foreach(part IN LISTS PRIMGRASP_LIBRARY_PARTS)
  list(APPEND _objects $<TARGET_OBJECTS:${part}>)
endforeach()
add_library(primgrasp_library SHARED ${_objects})
set_target_properties(primgrasp_library PROPERTIES
  OUTPUT_NAME primgrasp EXPORT_NAME primgrasp LINKER_LANGUAGE CXX
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_link_libraries(primgrasp_library
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE $<BUILD_INTERFACE:primgrasp_pipeline>)
target_include_directories(primgrasp_library PUBLIC
  $<BUILD_INTERFACE:${PRIMGRASP_SOURCE_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/primgrasp>)
target_compile_features(primgrasp_library PUBLIC cxx_std_17)
add_library(primgrasp::primgrasp ALIAS primgrasp_library)

install(TARGETS primgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS primgrasp_library EXPORT primgraspTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(module model sim hand arm planning perception physics pipeline)
  # fcl_mesh.h, octree_fill.h and yaml_limits.h speak FCL, OctoMap and yaml-cpp: internal.
  install(DIRECTORY ${module} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/primgrasp
    FILES_MATCHING PATTERN "*.h" PATTERN "fcl_mesh.h" EXCLUDE PATTERN "octree_fill.h" EXCLUDE
    PATTERN "yaml_limits.h" EXCLUDE)
endforeach()
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/primgrasp)

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/primgrasp)
install(EXPORT primgraspTargets NAMESPACE primgrasp:: DESTINATION ${_cmake_dir})
configure_package_config_file(cmake/primgraspConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/primgraspConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/primgraspConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/primgraspConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/primgraspConfigVersion.cmake DESTINATION ${_cmake_dir})
