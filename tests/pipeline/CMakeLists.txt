a4d_test(map_gaze_test LIBS attention4d::pipeline)
