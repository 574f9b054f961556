primgrasp_test(model_test SOURCES shapes_test.cc mesh_test.cc pose_test.cc scene_test.cc
               mesh_properties_test.cc object_meshes_test.cc parallel_for_test.cc signed_distance_test.cc
               LIBS primgrasp_model)
