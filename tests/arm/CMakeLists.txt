primgrasp_test(arm_test SOURCES arm_model_test.cc inverse_kinematics_test.cc LIBS primgrasp_arm)
