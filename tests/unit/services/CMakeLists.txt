# The learner service hosting a learner registered from the test tree, in this process.
pursuit_add_gtest(pursuit_learner_host_tests LABEL unit TIMEOUT 120
  SOURCES fake_learner_host_test.cpp
  LIBS pursuit::services)

pursuit_add_gtest(pursuit_sample_checks_tests LABEL unit
  SOURCES handshake_recovery_test.cpp sample_checks_test.cpp step_order_test.cpp
  LIBS pursuit::services)

# Perception's routes and extractors, with the service in this process on private domains.
pursuit_add_gtest(pursuit_perception_service_tests LABEL unit TIMEOUT 60
  SOURCES perception_routes_test.cpp perception_extractors_test.cpp watch_batches_test.cpp
  LIBS pursuit::services)
