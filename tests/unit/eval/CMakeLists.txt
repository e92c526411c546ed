pursuit_add_gtest(pursuit_eval_tests LABEL unit
  SOURCES lag_test.cpp head_metrics_test.cpp summary_test.cpp plot_test.cpp probe_test.cpp
          snake_metrics_test.cpp snake_view_test.cpp
  LIBS pursuit::eval opencv_imgproc opencv_imgcodecs opencv_videoio)
