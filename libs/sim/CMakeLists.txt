# pursuit::sim: ODE worlds, scenarios (target motions), camera rendering, reward terms.
add_library(pursuit_sim
  src/ode_handles.cpp
  src/head_servo.cpp
  src/head_world.cpp
  src/hand_target.cpp
  src/bullseye.cpp
  src/board_texture.cpp
  src/head_camera.cpp
  src/head_scenario.cpp
  src/head_env.cpp
  src/snake_config.cpp
  src/snake_gait.cpp
  src/snake_track.cpp
  src/snake_world.cpp
  src/snake_camera.cpp
  src/snake_env.cpp)
add_library(pursuit::sim ALIAS pursuit_sim)
target_include_directories(pursuit_sim PUBLIC include)
target_link_libraries(pursuit_sim
  PUBLIC pursuit::core opencv_core
  PRIVATE PkgConfig::ODE opencv_imgproc pursuit::warnings)
set_target_properties(pursuit_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
