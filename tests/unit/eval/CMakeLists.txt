pursuit_add_gtest(pursuit_eval_tests LABEL unit
  SOURCES lag_test.cpp plot_test.cpp success_test.cpp
  LIBS pursuit::eval opencv_imgproc opencv_imgcodecs)
