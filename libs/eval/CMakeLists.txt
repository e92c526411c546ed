add_library(pursuit_eval
  src/head_metrics.cpp
  src/lag.cpp
  src/summary.cpp
  src/plot.cpp
  src/plot_text.cpp
  src/probe.cpp
  src/snake_metrics.cpp
  src/snake_view.cpp)
add_library(pursuit::eval ALIAS pursuit_eval)
target_include_directories(pursuit_eval PUBLIC include)
target_link_libraries(pursuit_eval
  PUBLIC pursuit::core opencv_core nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio pursuit::warnings)
set_target_properties(pursuit_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)
