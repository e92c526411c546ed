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

add_library(pursuit_robot_head
  head/src/head_robot.cpp
  head/src/head_defaults.cpp
  head/src/head_scenario.cpp
  head/src/head_servo.cpp
  head/src/head_world.cpp
  head/src/hand_target.cpp
  head/src/bullseye_render.cpp
  head/src/board_texture.cpp
  head/src/head_camera.cpp
  head/src/head_env.cpp
  head/src/head_features.cpp
  head/src/head_controllers.cpp
  head/src/head_metrics.cpp
  head/src/summary.cpp
  head/src/probe.cpp
  head/src/head_trace.cpp
  head/src/head_probe.cpp
  head/src/head_plots.cpp)
add_library(pursuit::robot_head ALIAS pursuit_robot_head)
target_include_directories(pursuit_robot_head PUBLIC head/include)
target_link_libraries(pursuit_robot_head
  PUBLIC pursuit::robot_api
  PRIVATE opencv_imgproc pursuit::warnings)
set_target_properties(pursuit_robot_head PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(pursuit_robot_snake
  snake/src/snake_robot.cpp
  snake/src/snake_config.cpp
  snake/src/snake_scenario.cpp
  snake/src/snake_gait.cpp
  snake/src/snake_track.cpp
  snake/src/snake_world.cpp
  snake/src/snake_camera.cpp
  snake/src/snake_env.cpp
  snake/src/snake_features.cpp
  snake/src/snake_controllers.cpp
  snake/src/snake_metrics.cpp
  snake/src/snake_view.cpp
  snake/src/snake_trace.cpp)
add_library(pursuit::robot_snake ALIAS pursuit_robot_snake)
target_include_directories(pursuit_robot_snake PUBLIC snake/include)
target_link_libraries(pursuit_robot_snake
  PUBLIC pursuit::robot_api
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio pursuit::warnings)
set_target_properties(pursuit_robot_snake PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(pursuit_robots builtin_robots.cpp)
add_library(pursuit::robots ALIAS pursuit_robots)
target_link_libraries(pursuit_robots
  PUBLIC pursuit::robot_api pursuit::robot_head pursuit::robot_snake
  PRIVATE pursuit::warnings)
