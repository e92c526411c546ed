# The service layer: the only code besides libs/transport that sees DDS and generated types.
#
# What goes where (decided by who includes each file):
#   services/<name>/   one service's own code, one library each, headers in
#                      <name>/include/pursuit/services/ (include paths are the same everywhere):
#                        simulator    SimulatorService, LatencyRecorder (only the simulator times)
#                        perception   PerceptionService
#                        learner      LearnerService
#                        evaluator    EvaluatorService
#                        coordinator  RunTraining (a TrainingRun of parts with one job each: see
#                                     training_run.hpp) and the report it writes (report is also
#                                     read by the `pursuit` CLI, which links the coordinator anyway)
#                      and a thin main.cpp that links its own library and nothing of the others.
#   services/common/   what several services share: Service, status board and peers, topic
#                      names, conversions, main support (all services); the experiment (learner,
#                      coordinator, CLI); the episode runner (coordinator and evaluator); child
#                      processes and the service supervisor (`pursuit` and pursuit-coordinator).
#   services/pursuit/  the `pursuit` CLI; train_command.cpp is also built into
#                      pursuit-coordinator.
#   pursuit::services  an INTERFACE target with every service library, for tests and benches
#                      only: no binary here links it.

# --- common -----------------------------------------------------------------------------------
add_library(pursuit_services_common STATIC
  common/src/child_process.cpp
  common/src/action_batches.cpp
  common/src/convert.cpp
  common/src/episode_runner.cpp
  common/src/experiment.cpp
  common/src/handshake_recovery.cpp
  common/src/main_support.cpp
  common/src/service_supervisor.cpp
  common/src/status_board.cpp)
add_library(pursuit::services_common ALIAS pursuit_services_common)
target_include_directories(pursuit_services_common PUBLIC common/include)
target_link_libraries(pursuit_services_common
  PUBLIC pursuit::transport pursuit::msg pursuit::sim pursuit::learn pursuit::coord pursuit::core
         CLI11::CLI11 opencv_core
  PRIVATE pursuit::robots pursuit::warnings)

# --- one library per service ------------------------------------------------------------------
add_library(pursuit_simulator_service STATIC simulator/src/simulator_service.cpp)
add_library(pursuit::simulator_service ALIAS pursuit_simulator_service)
target_include_directories(pursuit_simulator_service PUBLIC simulator/include)
target_link_libraries(pursuit_simulator_service
  PUBLIC pursuit::services_common pursuit::sim pursuit::msg
  PRIVATE pursuit::robots pursuit::core pursuit::warnings)

add_library(pursuit_perception_service STATIC perception/src/perception_service.cpp
            perception/src/watch_batches.cpp)
add_library(pursuit::perception_service ALIAS pursuit_perception_service)
target_include_directories(pursuit_perception_service PUBLIC perception/include)
target_link_libraries(pursuit_perception_service
  PUBLIC pursuit::services_common pursuit::robot_api pursuit::msg
  PRIVATE pursuit::robots pursuit::core pursuit::warnings)

add_library(pursuit_learner_service STATIC learner/src/learner_service.cpp
            learner/src/learner_checkpoints.cpp)
add_library(pursuit::learner_service ALIAS pursuit_learner_service)
target_include_directories(pursuit_learner_service PUBLIC learner/include)
target_link_libraries(pursuit_learner_service
  PUBLIC pursuit::services_common pursuit::learn pursuit::coord pursuit::transport pursuit::msg
  PRIVATE pursuit::robots pursuit::core pursuit::warnings)

add_library(pursuit_evaluator_service STATIC evaluator/src/evaluator_service.cpp)
add_library(pursuit::evaluator_service ALIAS pursuit_evaluator_service)
target_include_directories(pursuit_evaluator_service PUBLIC evaluator/include)
target_link_libraries(pursuit_evaluator_service
  PUBLIC pursuit::services_common pursuit::learn pursuit::transport pursuit::msg pursuit::core
         nlohmann_json::nlohmann_json opencv_core
  PRIVATE pursuit::robots pursuit::warnings)

add_library(pursuit_coordinator_service STATIC
  coordinator/src/checkpoint_client.cpp
  coordinator/src/coordinator.cpp
  coordinator/src/episode_log.cpp
  coordinator/src/eval_curve.cpp
  coordinator/src/experience_publisher.cpp
  coordinator/src/learner_watch.cpp
  coordinator/src/metrics_log.cpp
  coordinator/src/report.cpp
  coordinator/src/report_builder.cpp
  coordinator/src/training_run.cpp
  coordinator/src/training_tally.cpp)
add_library(pursuit::coordinator_service ALIAS pursuit_coordinator_service)
target_include_directories(pursuit_coordinator_service PUBLIC coordinator/include)
target_link_libraries(pursuit_coordinator_service
  PUBLIC pursuit::services_common pursuit::coord pursuit::transport nlohmann_json::nlohmann_json
  PRIVATE pursuit::robots pursuit::eval pursuit::msg pursuit::core pursuit::warnings)

# --- binaries: each links its own service and common ------------------------------------------
foreach(service simulator perception learner evaluator)
  add_executable(pursuit-${service} ${service}/main.cpp)
  target_link_libraries(pursuit-${service}
    PRIVATE pursuit::${service}_service pursuit::services_common pursuit::warnings)
endforeach()

add_executable(pursuit-coordinator coordinator/main.cpp pursuit/train_command.cpp)
target_link_libraries(pursuit-coordinator PRIVATE pursuit::coordinator_service
  pursuit::services_common pursuit::coord pursuit::core pursuit::warnings)

add_executable(pursuit pursuit/main.cpp pursuit/train_command.cpp pursuit/eval_command.cpp
                       pursuit/status_command.cpp pursuit/probe_command.cpp
                       pursuit/help_text.cpp)
target_link_libraries(pursuit PRIVATE pursuit::coordinator_service pursuit::services_common
  pursuit::robots pursuit::learn pursuit::eval pursuit::coord pursuit::transport pursuit::msg
  pursuit::core pursuit::warnings)
add_dependencies(pursuit pursuit-simulator pursuit-perception pursuit-learner pursuit-evaluator
                 pursuit-coordinator)

# --- for tests and benches: every service library and what pursuit_services exposed before -----
add_library(pursuit_services INTERFACE)
add_library(pursuit::services ALIAS pursuit_services)
target_link_libraries(pursuit_services INTERFACE
  pursuit::simulator_service pursuit::perception_service pursuit::learner_service
  pursuit::evaluator_service pursuit::coordinator_service pursuit::services_common
  pursuit::transport pursuit::msg pursuit::robots pursuit::sim pursuit::perception pursuit::learn
  pursuit::eval pursuit::coord pursuit::core CLI11::CLI11)
