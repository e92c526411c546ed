# pursuit::eval: metrics every robot can use (pursuit lag by cross-correlation, success over
# repeats) and plots (PNG line charts with their text). Each robot's own metrics, summaries and
# videos live in its package under robots/.
add_library(pursuit_eval
  src/lag.cpp
  src/plot.cpp
  src/plot_text.cpp
  src/success.cpp)
add_library(pursuit::eval ALIAS pursuit_eval)
target_include_directories(pursuit_eval PUBLIC include)
target_link_libraries(pursuit_eval
  PUBLIC pursuit::core opencv_core nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs pursuit::warnings)
set_target_properties(pursuit_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)
