pursuit_add_gtest(pursuit_perception_tests LABEL unit
  SOURCES bullseye_test.cpp template_tracker_test.cpp head_features_test.cpp snake_features_test.cpp
  LIBS pursuit::perception opencv_imgproc)
