# The service layer: the only code besides libs/transport that sees DDS and generated types.
add_library(pursuit_services STATIC
  common/src/child_process.cpp
  common/src/service_supervisor.cpp
  common/src/convert.cpp
  common/src/coordinator.cpp
  common/src/episode_runner.cpp
  common/src/evaluator_service.cpp
  common/src/experiment.cpp
  common/src/learner_service.cpp
  common/src/main_support.cpp
  common/src/perception_service.cpp
  common/src/report.cpp
  common/src/simulator_service.cpp
  common/src/status_board.cpp)
add_library(pursuit::services ALIAS pursuit_services)
target_include_directories(pursuit_services PUBLIC common/include)
target_link_libraries(pursuit_services
  PUBLIC pursuit::transport pursuit::msg pursuit::robots pursuit::sim pursuit::perception
         pursuit::learn pursuit::eval pursuit::coord pursuit::core CLI11::CLI11
  PRIVATE pursuit::warnings)

foreach(service simulator perception learner evaluator)
  add_executable(pursuit-${service} ${service}/main.cpp)
  target_link_libraries(pursuit-${service} PRIVATE pursuit::services pursuit::warnings)
endforeach()

add_executable(pursuit-coordinator coordinator/main.cpp pursuit/train_command.cpp)
target_link_libraries(pursuit-coordinator PRIVATE pursuit::services pursuit::warnings)

add_executable(pursuit pursuit/main.cpp pursuit/train_command.cpp pursuit/eval_command.cpp
                       pursuit/status_command.cpp pursuit/probe_command.cpp
                       pursuit/help_text.cpp)
target_link_libraries(pursuit PRIVATE pursuit::services pursuit::warnings)
add_dependencies(pursuit pursuit-simulator pursuit-perception pursuit-learner pursuit-evaluator
                 pursuit-coordinator)
