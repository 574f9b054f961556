# Synthetic tabletop scenes with known shapes: exact ray-cast depth images with Kinect-like noise,
# and their ground truth in the scene model format. Eigen and model/ only (no PCL).
add_library(primgrasp_sim
  random.cc
  ray_cast.cc
  render_depth.cc
  pcd_writer.cc
  scene_generator.cc
)
target_include_directories(primgrasp_sim PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_sim PUBLIC primgrasp_model Eigen3::Eigen)
