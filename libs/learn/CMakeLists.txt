# Sources are globbed so that several people can add learners side by side without editing this.
file(GLOB learn_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(pursuit_learn ${learn_sources})
add_library(pursuit::learn ALIAS pursuit_learn)
target_include_directories(pursuit_learn PUBLIC include)
target_link_libraries(pursuit_learn
  PUBLIC pursuit::core Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json pursuit::warnings)
set_target_properties(pursuit_learn PROPERTIES POSITION_INDEPENDENT_CODE ON)
