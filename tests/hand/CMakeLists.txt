find_package(fcl REQUIRED)
primgrasp_test(hand_test SOURCES hand_model_test.cc kinematics_test.cc LIBS primgrasp_hand fcl)
