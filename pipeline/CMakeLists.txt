# The whole job as library calls: a cloud or a model -> obstacles -> ranked plans, re-executing
# grasps in another scene, the synthetic fit evaluation, batches over manifests. Wires perception,
# planning, hand and arm (which never include each other); prints nothing; writes the files of a
# plan (plan_files) and of a batch (batch_*) into the folders it is given.
add_library(primgrasp_pipeline
  plan_options.cc
  grasp_scene.cc
  scene_obstacles.cc
  cloud_options.cc
  plan_scene.cc
  plan_cloud.cc
  grasps_json.cc
  json_read.cc
  contacts_file.cc
  grasps_file.cc
  evaluate.cc
  simulate.cc
  fit_eval.cc
  synthetic_eval.cc
  view_data.cc
  plan_files.cc
  batch_manifest.cc
  batch_summary.cc
  batch_run.cc
  batch_merge.cc
)
target_include_directories(primgrasp_pipeline PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_pipeline PUBLIC primgrasp_model primgrasp_hand primgrasp_arm
                      primgrasp_planning primgrasp_perception primgrasp_sim primgrasp_physics
                      nlohmann_json::nlohmann_json)
