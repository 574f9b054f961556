# The synthetic scene generator; the PCD it writes is read back through perception::LoadCloud.
primgrasp_test(sim_test SOURCES ray_cast_test.cc render_depth_test.cc scene_generator_test.cc
               pcd_writer_test.cc perception_on_sim_test.cc
               LIBS primgrasp_sim primgrasp_perception primgrasp_model)

# `primgrasp generate` end to end (PRIMGRASP_BINARY).
primgrasp_test(generate_cli_test SOURCES generate_cli_test.cc
               LIBS primgrasp_perception primgrasp_model)
add_dependencies(generate_cli_test primgrasp)

# The scene kinds; PCL reads the VIEWPOINT back, the friction table names the materials.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
primgrasp_test(sim_kinds_test SOURCES scene_kinds_test.cc
               LIBS primgrasp_sim primgrasp_perception primgrasp_planning primgrasp_model
                    ${PCL_LIBRARIES})
target_include_directories(sim_kinds_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
