# Integration tests: real services talking DDS, each test on its own domain id.
pursuit_add_gtest(pursuit_in_process_tests LABEL integration
  SOURCES in_process_pipeline_test.cpp
  LIBS pursuit::services)

# A robot registered from the test tree, through services hosted in this process.
pursuit_add_gtest(pursuit_robot_plugin_test LABEL integration TIMEOUT 300
  SOURCES robot_plugin_test.cpp
  LIBS pursuit::services)

set(cli_tests cli_train_test cli_bad_input_test services_test transport_test fault_test
  resume_test recovery_test scale_test stop_test mobile_test multihost_test security_test
  hostile_peer_test)
foreach(t IN LISTS cli_tests)
  # The security tests run alone: on a CPU saturated by the tests beside them, Fast DDS 2.9
  # sometimes leaves a pair of participants unauthenticated, which the services mend by starting
  # again on a new participant at the cost of a lease (docs/decisions.md), and these tests are
  # about security, not load. The scale tests run alone too: one of them puts a CPU hog beside a
  # run for 3 s, which would load the tests beside it as well.
  set(serial)
  if(t STREQUAL "security_test" OR t STREQUAL "scale_test")
    set(serial RUN_SERIAL)
  endif()
  pursuit_add_gtest(pursuit_${t} LABEL integration TIMEOUT 300 ${serial}
    SOURCES ${t}.cpp
    LIBS pursuit::services)
  target_compile_definitions(pursuit_${t} PRIVATE
    PURSUIT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The tests run the real binaries.
  add_dependencies(pursuit_${t} pursuit)
endforeach()

# The hostile participant of hostile_peer_test (rogue_peer.cpp): a tool of the tests, not shipped.
add_executable(pursuit_rogue_peer rogue_peer.cpp)
target_link_libraries(pursuit_rogue_peer PRIVATE pursuit::services pursuit::warnings)
add_dependencies(pursuit_hostile_peer_test pursuit_rogue_peer)
