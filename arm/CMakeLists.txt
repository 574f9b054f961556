# Robot arms as data (arm.yaml: DH rows, limits, collision shapes), forward kinematics and the
# closed-form inverse kinematics of the Puma 560.
add_library(primgrasp_arm
  arm_model.cc
  inverse_kinematics.cc
)
target_include_directories(primgrasp_arm PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_arm PUBLIC primgrasp_model Eigen3::Eigen PRIVATE yaml-cpp)
