# The perception tests write their PCD fixtures with PCL, so PCL is linked here too (tests only).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
primgrasp_test(perception_test SOURCES load_cloud_test.cc clean_cloud_test.cc
               support_plane_test.cc clusters_test.cc eigen_allocation_test.cc
               LIBS primgrasp_perception ${PCL_LIBRARIES})
target_include_directories(perception_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# Stages 6 and 7: the object mesh and the obstacle map, on synthetic single-view clouds
# (synthetic_view.h, ray cast by sim::IntersectRay).
primgrasp_test(object_mesh_test SOURCES object_mesh_test.cc LIBS primgrasp_perception primgrasp_sim)
find_package(octomap REQUIRED)
primgrasp_test(obstacle_map_test SOURCES obstacle_map_test.cc
               LIBS primgrasp_perception primgrasp_sim ${OCTOMAP_LIBRARIES})
target_include_directories(obstacle_map_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# Primitive fitting: synthetic single views (single_view.h, ray cast by sim::IntersectRay) and the
# recorded clouds.
primgrasp_test(fit_primitives_test SOURCES fit_primitives_test.cc
               LIBS primgrasp_perception primgrasp_sim)
# Touching objects split by the primitives that stand on the support.
primgrasp_test(object_split_test SOURCES object_split_test.cc LIBS primgrasp_perception)
# Objects standing on other objects split at the top face they stand on.
primgrasp_test(stack_split_test SOURCES stack_split_test.cc LIBS primgrasp_perception)
primgrasp_test(convex_split_test SOURCES convex_split_test.cc LIBS primgrasp_perception)
primgrasp_test(fit_recorded_test SOURCES fit_recorded_test.cc LIBS primgrasp_perception)
# The whole fit on every kind of shared cloud (world frames, mm, no table) against its truth.
primgrasp_test(recorded_scenes_test SOURCES recorded_scenes_test.cc LIBS primgrasp_perception)
