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
# Only these of PCL's libraries: the templates of the others are compiled here (pcl_templates.cc,
# convex_split.cc), so that a program does not load libpcl_features and the rest at every start
# (docs/perception.md); a reference to one of them is a link error.
target_link_libraries(primgrasp_perception PUBLIC primgrasp_model Eigen3::Eigen
                      PRIVATE pcl_common pcl_io pcl_sample_consensus FLANN::FLANN ${OCTOMAP_LIBRARIES})
target_include_directories(primgrasp_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(primgrasp_perception PRIVATE ${PCL_DEFINITIONS})
