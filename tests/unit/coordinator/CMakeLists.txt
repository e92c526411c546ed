pursuit_add_gtest(pursuit_coordinator_tests LABEL unit
  SOURCES training_tally_test.cpp episode_log_test.cpp
  LIBS pursuit::coordinator_service)
