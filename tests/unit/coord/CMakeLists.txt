pursuit_add_gtest(pursuit_coord_tests LABEL unit
  SOURCES episode_scheduler_test.cpp transition_assembler_test.cpp run_directory_test.cpp
          transition_ledger_test.cpp run_ledger_test.cpp best_checkpoint_test.cpp
  LIBS pursuit::coord)
