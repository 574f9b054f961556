find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
primgrasp_test(viz_test SOURCES camera_test.cc canvas_test.cc image_test.cc
               LIBS primgrasp_viz primgrasp_model opencv_core opencv_imgcodecs)
