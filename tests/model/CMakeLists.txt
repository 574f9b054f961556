primgrasp_test(model_test SOURCES shapes_test.cc mesh_test.cc pose_test.cc scene_test.cc
               mesh_properties_test.cc mesh_simplify_test.cc object_meshes_test.cc parallel_for_test.cc signed_distance_test.cc
               LIBS primgrasp_model)
# The OctoMap fill helper (header-only in model/; OctoMap linked for the test only).
find_package(octomap REQUIRED)
primgrasp_test(octree_fill_test SOURCES octree_fill_test.cc LIBS primgrasp_model ${OCTOMAP_LIBRARIES})
target_include_directories(octree_fill_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
