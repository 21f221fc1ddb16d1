a4d_test(map_gaze_test LIBS attention4d::pipeline)
a4d_test(synth_camera_test LIBS attention4d::pipeline)
