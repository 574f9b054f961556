# The evaluation's matching and metrics.
primgrasp_test(fit_eval_test SOURCES fit_eval_test.cc LIBS primgrasp_pipeline)
# A cloud's grasp scenes: the table's cells, the collision trees shared between targets.
primgrasp_test(scene_obstacles_test SOURCES scene_obstacles_test.cc LIBS primgrasp_pipeline)
# A cloud's plan as a library call: from a file or from points, with a sensor pose.
primgrasp_test(plan_cloud_test SOURCES plan_cloud_test.cc LIBS primgrasp_pipeline)
# The fit on generated z-up world, lone-object, laser and floor scenes, with the default options.
primgrasp_test(scene_kinds_fit_test SOURCES scene_kinds_fit_test.cc LIBS primgrasp_pipeline)
# The browser view's data: the tester's hand and the arm at the grasps' joints; bad files named.
primgrasp_test(view_data_test SOURCES view_data_test.cc LIBS primgrasp_pipeline)
# Contact reduction on planned grasps: the hand-made box and recorded clouds of boxes.
primgrasp_test(contact_reduction_plan_test SOURCES contact_reduction_plan_test.cc
               LIBS primgrasp_pipeline)
# Hostile input: alias bombs, deep nesting, oversized files and counts are refused by name.
primgrasp_test(input_limits_test SOURCES input_limits_test.cc LIBS primgrasp_pipeline)
