pursuit_add_gtest(pursuit_sim_tests LABEL unit
  SOURCES head_scenario_test.cpp head_joint_test.cpp head_pendulum_test.cpp head_render_test.cpp
          head_env_test.cpp snake_gait_test.cpp snake_track_test.cpp snake_render_test.cpp
          snake_env_test.cpp
  LIBS pursuit::sim PkgConfig::ODE opencv_imgproc)
# White-box tests of the private physics/camera classes.
target_include_directories(pursuit_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/sim/src)
