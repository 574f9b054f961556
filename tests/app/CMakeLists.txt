# The primgrasp command end to end.
primgrasp_test(plan_cli_test SOURCES plan_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(plan_cli_test primgrasp)
primgrasp_test(evaluate_cli_test SOURCES evaluate_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(evaluate_cli_test primgrasp)
primgrasp_test(world_plan_test SOURCES world_plan_test.cc
               LIBS nlohmann_json::nlohmann_json primgrasp_model primgrasp_arm)
add_dependencies(world_plan_test primgrasp)
primgrasp_test(cloud_cli_test SOURCES cloud_cli_test.cc
               LIBS nlohmann_json::nlohmann_json primgrasp_model primgrasp_hand primgrasp_perception)
add_dependencies(cloud_cli_test primgrasp)
# `primgrasp eval` end to end.
primgrasp_test(eval_cli_test SOURCES eval_cli_test.cc LIBS nlohmann_json::nlohmann_json primgrasp_model)
add_dependencies(eval_cli_test primgrasp)
# `primgrasp view` and the view.html that `plan` writes.
primgrasp_test(view_cli_test SOURCES view_cli_test.cc)
add_dependencies(view_cli_test primgrasp)
# `primgrasp simulate`: a plan's grasps in physics, the same for any --threads; bad input named.
primgrasp_test(simulate_cli_test SOURCES simulate_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(simulate_cli_test primgrasp)
# The programs start without PCL's heavy libraries (docs/perception.md).
set(_startup_bins $<TARGET_FILE:primgrasp> $<TARGET_FILE:primgrasp_library>)
if(TARGET primgrasp_python)
  list(APPEND _startup_bins $<TARGET_FILE:primgrasp_python>)
endif()
add_test(NAME startup_libs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/startup_libs_test.sh
                                        ${_startup_bins})
set_tests_properties(startup_libs_test PROPERTIES LABELS app)
