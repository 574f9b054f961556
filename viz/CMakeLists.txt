# Headless pictures: a software z-buffer renderer of meshes, points, balls, arrows and text,
# written as PNG. OpenCV (core, imgproc, imgcodecs) stays inside the .cc files.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(primgrasp_viz
  camera.cc
  canvas.cc
  image.cc
)
target_include_directories(primgrasp_viz PUBLIC ${PRIMGRASP_SOURCE_ROOT})
target_include_directories(primgrasp_viz SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(primgrasp_viz PUBLIC primgrasp_model Eigen3::Eigen
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

# A small demo picture, to look at: primgrasp_viz_demo /tmp/viz_demo.png
add_executable(primgrasp_viz_demo demo.cc)
target_link_libraries(primgrasp_viz_demo PRIVATE primgrasp_viz)
