primgrasp_test(model_test SOURCES shapes_test.cc mesh_test.cc pose_test.cc scene_test.cc
               LIBS primgrasp_model)
