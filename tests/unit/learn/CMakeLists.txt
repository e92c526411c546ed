file(GLOB learn_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
pursuit_add_gtest(pursuit_learn_tests LABEL unit
  SOURCES ${learn_tests}
  LIBS pursuit::learn)
