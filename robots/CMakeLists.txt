# Robots: one package per folder, each depending on libs/* only (never on DDS or on each other).
# pursuit::robot_api holds the interfaces every package implements and the registry type;
# pursuit::robots is every built-in robot, registered in builtin_robots.cpp.
add_library(pursuit_robot_api
  api/src/registry.cpp
  api/src/policies.cpp)
add_library(pursuit::robot_api ALIAS pursuit_robot_api)
target_include_directories(pursuit_robot_api PUBLIC api/include)
target_link_libraries(pursuit_robot_api
  PUBLIC pursuit::sim pursuit::perception pursuit::learn pursuit::eval pursuit::coord
         pursuit::core nlohmann_json::nlohmann_json opencv_core
  PRIVATE pursuit::warnings)
set_target_properties(pursuit_robot_api PROPERTIES POSITION_INDEPENDENT_CODE ON)

# pursuit_add_robot(<name> [LIBS ...]): pursuit::robot_<name>, the package in robots/<name>/
# (every src/*.cpp, public headers under include/), on the robot API; LIBS are its own private
# dependencies. Sources are globbed so that a package's files need no listing here.
function(pursuit_add_robot name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/*.cpp")
  add_library(pursuit_robot_${name} ${sources})
  add_library(pursuit::robot_${name} ALIAS pursuit_robot_${name})
  target_include_directories(pursuit_robot_${name} PUBLIC ${name}/include)
  target_link_libraries(pursuit_robot_${name}
    PUBLIC pursuit::robot_api
    PRIVATE ${ARG_LIBS} pursuit::warnings)
  set_target_properties(pursuit_robot_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

pursuit_add_robot(head LIBS opencv_imgproc)
pursuit_add_robot(snake LIBS opencv_imgproc opencv_imgcodecs opencv_videoio)
pursuit_add_robot(mobile LIBS opencv_imgproc opencv_imgcodecs opencv_videoio)

add_library(pursuit_robots builtin_robots.cpp)
add_library(pursuit::robots ALIAS pursuit_robots)
target_link_libraries(pursuit_robots
  PUBLIC pursuit::robot_api pursuit::robot_head pursuit::robot_snake pursuit::robot_mobile
  PRIVATE pursuit::warnings)
