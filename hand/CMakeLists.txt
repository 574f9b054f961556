# Hand description (URDF + grasp.yaml), kinematics, preshapes, collision geometry.
find_package(urdfdom REQUIRED)
add_library(primgrasp_hand
  hand_model.cc
  kinematics.cc
  bundled_hand.cc
)
target_include_directories(primgrasp_hand PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_hand PUBLIC primgrasp_model Eigen3::Eigen
                      PRIVATE ${urdfdom_LIBRARIES} yaml-cpp tinyxml)
target_include_directories(primgrasp_hand SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
