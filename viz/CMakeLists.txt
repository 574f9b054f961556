# Headless pictures: a software z-buffer renderer of meshes, points, balls, arrows and text,
# written as PNG (libpng). OpenCV (core, imgproc) stays inside the .cc files; its image codecs
# are not linked: they pull in some 120 more shared libraries that every start would load.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
add_library(primgrasp_viz
  camera.cc
  canvas.cc
  image.cc
)
target_include_directories(primgrasp_viz PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_include_directories(primgrasp_viz SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(primgrasp_viz PUBLIC primgrasp_model Eigen3::Eigen
                      PRIVATE opencv_core opencv_imgproc PNG::PNG)

# A small demo picture, to look at: primgrasp_viz_demo /tmp/viz_demo.png
add_executable(primgrasp_viz_demo demo.cc)
target_link_libraries(primgrasp_viz_demo PRIVATE primgrasp_viz)
