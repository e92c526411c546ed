# System tests: short fixed-seed runs through the whole pipeline that show learning.
pursuit_add_gtest(pursuit_wfnn_fixation_test LABEL system TIMEOUT 600
  SOURCES wfnn_fixation_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(pursuit_wfnn_fixation_test PRIVATE
  PURSUIT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pursuit_wfnn_fixation_test pursuit)

pursuit_add_gtest(pursuit_ppo_snake_test LABEL system TIMEOUT 600
  SOURCES ppo_snake_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(pursuit_ppo_snake_test PRIVATE
  PURSUIT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pursuit_ppo_snake_test pursuit)

pursuit_add_gtest(pursuit_wfnn_wander_test LABEL system TIMEOUT 600
  SOURCES wfnn_wander_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(pursuit_wfnn_wander_test PRIVATE
  PURSUIT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pursuit_wfnn_wander_test pursuit)
