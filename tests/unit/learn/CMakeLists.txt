pursuit_add_gtest(pursuit_learn_tests LABEL unit
  SOURCES head_controllers_test.cpp
  LIBS pursuit::learn)
