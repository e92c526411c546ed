pursuit_add_gtest(pursuit_perception_tests LABEL unit
  SOURCES bullseye_test.cpp template_tracker_test.cpp sad_tracker_test.cpp
  LIBS pursuit::perception opencv_imgproc)
