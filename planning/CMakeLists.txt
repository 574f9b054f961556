# Grasp quality (friction cones, Ferrari-Canny epsilon): a library of its own, on libqhull_r.
find_package(Qhull REQUIRED)
add_library(primgrasp_quality
  quality.cc
  friction.cc
)
target_include_directories(primgrasp_quality PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_quality PUBLIC Eigen3::Eigen PRIVATE Qhull::qhull_r)
