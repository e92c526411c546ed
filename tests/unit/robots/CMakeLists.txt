file(GLOB robot_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
pursuit_add_gtest(pursuit_robot_tests LABEL unit
  SOURCES ${robot_tests}
  LIBS pursuit::robots)
