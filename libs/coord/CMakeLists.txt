add_library(pursuit_coord
  src/episode_scheduler.cpp
  src/transition_assembler.cpp
  src/run_directory.cpp
  src/transition_ledger.cpp
  src/run_ledger.cpp
  src/best_checkpoint.cpp)
add_library(pursuit::coord ALIAS pursuit_coord)
target_include_directories(pursuit_coord PUBLIC include)
target_link_libraries(pursuit_coord
  PUBLIC pursuit::core nlohmann_json::nlohmann_json
  PRIVATE pursuit::warnings)
set_target_properties(pursuit_coord PROPERTIES POSITION_INDEPENDENT_CODE ON)
