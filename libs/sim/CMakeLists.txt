# pursuit::sim: the Env interface every robot's world implements, and RAII handles for ODE.
# The worlds themselves live in their robot packages (robots/<robot>/).
add_library(pursuit_sim
  src/ode_handles.cpp)
add_library(pursuit::sim ALIAS pursuit_sim)
target_include_directories(pursuit_sim PUBLIC include)
# ODE is public: ode_handles.hpp wraps its types for the robots' worlds.
target_link_libraries(pursuit_sim
  PUBLIC pursuit::core opencv_core PkgConfig::ODE
  PRIVATE pursuit::warnings)
set_target_properties(pursuit_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
