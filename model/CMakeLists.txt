# Value types every module shares: shapes, primitives, poses, meshes, the scene model format.
# Includes no other module of the project.
add_library(primgrasp_model
  pose.cc
  shapes.cc
  mesh.cc
  atomic_file.cc
  primitive.cc
  scene.cc
  mesh_properties.cc
  mesh_simplify.cc
  object_meshes.cc
  signed_distance.cc
  data_dir.cc
  input_limits.cc
  yaml_limits.cc
)
target_include_directories(primgrasp_model PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_model PUBLIC Eigen3::Eigen Threads::Threads PRIVATE yaml-cpp
                      ${CMAKE_DL_LIBS})
# FindBundledDir() falls back to the source tree's data/.
target_compile_definitions(primgrasp_model PRIVATE PRIMGRASP_SOURCE_ROOT="${PRIMGRASP_SOURCE_ROOT}")
