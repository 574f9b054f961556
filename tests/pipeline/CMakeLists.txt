# The evaluation's matching and metrics.
primgrasp_test(fit_eval_test SOURCES fit_eval_test.cc LIBS primgrasp_pipeline)
# A cloud's grasp scenes: the table's cells, the collision trees shared between targets.
primgrasp_test(scene_obstacles_test SOURCES scene_obstacles_test.cc LIBS primgrasp_pipeline)
