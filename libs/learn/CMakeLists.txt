add_library(pursuit_learn
  src/policy_registry.cpp
  src/head_controllers.cpp)
add_library(pursuit::learn ALIAS pursuit_learn)
target_include_directories(pursuit_learn PUBLIC include)
target_link_libraries(pursuit_learn
  PUBLIC pursuit::core Eigen3::Eigen
  PRIVATE pursuit::warnings)
set_target_properties(pursuit_learn PROPERTIES POSITION_INDEPENDENT_CODE ON)
