# Perception: recorded clouds to values the planner can use. PCL stays inside this folder's .cc files;
# the public headers speak Eigen and model/ only.
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters kdtree search features sample_consensus segmentation)

add_library(primgrasp_perception
  load_cloud.cc
  clean_cloud.cc
  support_plane.cc
  clusters.cc
  object_mesh.cc
  obstacle_map.cc
  fit_primitives.cc
  planar_hull.cc
  object_split.cc
  stack_split.cc
  convex_split.cc
  scene_fit.cc
  pcl_templates.cc
)
target_include_directories(primgrasp_perception PUBLIC ${PRIMGRASP_SOURCE_ROOT})
find_package(octomap REQUIRED)
# Only these of PCL's libraries, as files: the templates of the others are compiled here
# (pcl_templates.cc, convex_split.cc), so that a program does not load libpcl_features and the rest
# at every start (docs/perception.md). PCL's imported targets would add their own dependencies
# (pcl_sample_consensus brings pcl_search, pcl_kdtree and pcl_octree), which a link without
# --as-needed (clang, or gcc with sanitizers) would load; a reference to another PCL library is a
# link error.
target_link_libraries(primgrasp_perception PUBLIC primgrasp_model Eigen3::Eigen
                      PRIVATE $<TARGET_FILE:pcl_sample_consensus> $<TARGET_FILE:pcl_io>
                              $<TARGET_FILE:pcl_common> FLANN::FLANN ${OCTOMAP_LIBRARIES})
# Both define PCL_NO_PRECOMPILE (pcl_templates.cc after some of its includes): never in a unity file.
set_source_files_properties(pcl_templates.cc convex_split.cc
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(primgrasp_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(primgrasp_perception PRIVATE ${PCL_DEFINITIONS})
