add_library(pursuit_perception
  src/bullseye.cpp
  src/template_tracker.cpp
  src/sad_tracker.cpp)
add_library(pursuit::perception ALIAS pursuit_perception)
target_include_directories(pursuit_perception PUBLIC include)
target_link_libraries(pursuit_perception
  PUBLIC pursuit::core opencv_core
  PRIVATE opencv_imgproc pursuit::warnings)
set_target_properties(pursuit_perception PROPERTIES POSITION_INDEPENDENT_CODE ON)
