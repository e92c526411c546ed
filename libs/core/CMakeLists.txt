add_library(pursuit_core
  src/atomic_file.cpp
  src/base64.cpp
  src/checkpoint_store.cpp
  src/config_node.cpp
  src/logging.cpp
  src/seeding.cpp
  src/sha256.cpp
  src/work_sharing.cpp
  src/progress_bar.cpp)
add_library(pursuit::core ALIAS pursuit_core)
target_include_directories(pursuit_core PUBLIC include)
target_link_libraries(pursuit_core
  PUBLIC spdlog::spdlog yaml-cpp Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json pursuit::warnings)
set_target_properties(pursuit_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
