# Generators for the data the project ships (run by hand; their output is committed).
add_executable(make_object_meshes make_object_meshes.cc)
target_link_libraries(make_object_meshes PRIVATE primgrasp_model)
