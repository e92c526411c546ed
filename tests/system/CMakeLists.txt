# System tests: short fixed-seed runs through the whole pipeline that show learning.
# pursuit_add_system_test(<name>): pursuit_<name>_test from <name>_test.cpp, running the real
# binaries of this build.
function(pursuit_add_system_test name)
  pursuit_add_gtest(pursuit_${name}_test LABEL system TIMEOUT 600
    SOURCES ${name}_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(pursuit_${name}_test PRIVATE
    PURSUIT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pursuit_${name}_test pursuit)
endfunction()

pursuit_add_system_test(wfnn_fixation)
pursuit_add_system_test(ppo_snake)
pursuit_add_system_test(wfnn_wander)
pursuit_add_system_test(wfnn_servo)
