# The registry and policies (toy robot included), then each robot's white-box tests of its
# private physics, camera and world classes.
file(GLOB robot_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
pursuit_add_gtest(pursuit_robot_tests LABEL unit
  SOURCES ${robot_tests}
  LIBS pursuit::robots)

foreach(robot head snake mobile)
  file(GLOB ${robot}_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${robot}/*_test.cpp")
  pursuit_add_gtest(pursuit_${robot}_tests LABEL unit
    SOURCES ${${robot}_tests}
    LIBS pursuit::robots opencv_imgproc opencv_imgcodecs opencv_videoio)
  target_include_directories(pursuit_${robot}_tests PRIVATE
    ${PROJECT_SOURCE_DIR}/robots/${robot}/src)
endforeach()
