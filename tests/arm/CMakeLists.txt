primgrasp_test(arm_test SOURCES arm_model_test.cc inverse_kinematics_test.cc LIBS primgrasp_arm)

# Runs the primgrasp binary (PRIMGRASP_BINARY).
primgrasp_test(cmd_arm_test SOURCES cmd_arm_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(cmd_arm_test primgrasp)
