a4d_test(map_gaze_test LIBS attention4d::pipeline)
a4d_test(synth_camera_test LIBS attention4d::pipeline)
a4d_test(synth_photographs_test LIBS attention4d::pipeline attention4d::objects opencv_imgcodecs opencv_imgproc)
a4d_test(synth_map_gap_test LIBS attention4d::pipeline)
