# Grasp quality (friction cones, Ferrari-Canny epsilon): a library of its own, on libqhull_r.
find_package(Qhull REQUIRED)
add_library(primgrasp_quality
  quality.cc
  friction.cc
)
target_include_directories(primgrasp_quality PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_quality PUBLIC Eigen3::Eigen PRIVATE Qhull::qhull_r)

# The planner: the paper's grasp-generation rules, the grasp tester (FCL), ranking.
find_package(fcl REQUIRED)
add_library(primgrasp_planning
  grasp_generation.cc
  grasp_tester.cc
  graspability.cc
  planner.cc
  ranking_keys.cc
  arm_reach.cc
)
target_include_directories(primgrasp_planning PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_planning PUBLIC primgrasp_model primgrasp_hand primgrasp_arm
                      primgrasp_quality
                      Threads::Threads PRIVATE fcl)
