add_library(a4d_rendered_grey STATIC rendered_grey.cpp)
target_link_libraries(a4d_rendered_grey PUBLIC attention4d::objects)
target_include_directories(a4d_rendered_grey PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

a4d_test(tag_test LIBS attention4d::objects a4d_rendered_grey opencv_core opencv_imgcodecs opencv_imgproc)
a4d_test(object_scene_test LIBS attention4d::objects a4d_rendered_grey opencv_core)
a4d_test(skinning_test LIBS attention4d::objects a4d_oracles)
a4d_test(tag_blur_bias_test LIBS attention4d::objects opencv_core opencv_imgproc)
