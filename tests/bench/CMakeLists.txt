# Benchmarks: run by name, they print their figures (docs/results/*.md quote them).
add_executable(pursuit_pipeline_bench pipeline_bench.cpp)
target_link_libraries(pursuit_pipeline_bench PRIVATE pursuit::services pursuit::warnings)
add_dependencies(pursuit_pipeline_bench pursuit)

# Evaluation soak: the same evaluation request N times in a row to the same services.
add_executable(pursuit_eval_soak_bench eval_soak_bench.cpp)
target_link_libraries(pursuit_eval_soak_bench PRIVATE pursuit::services CLI11::CLI11
  pursuit::warnings)
add_dependencies(pursuit_eval_soak_bench pursuit)

# Soak under load: a long run with bursts of load beside it (a CPU hog, a second training run).
add_executable(pursuit_load_soak_bench load_soak_bench.cpp)
target_link_libraries(pursuit_load_soak_bench PRIVATE pursuit::services CLI11::CLI11
  pursuit::warnings)
add_dependencies(pursuit_load_soak_bench pursuit)

# PPO learner: one Update with Table 5.1 shapes, single and batched policy forward passes.
add_executable(pursuit_ppo_bench ppo_bench.cpp)
target_link_libraries(pursuit_ppo_bench PRIVATE pursuit::learn benchmark::benchmark
  pursuit::warnings)

# Snake baseline: gait-steer on SnakeEnv in-process; success rate, episode length and steps/s.
add_executable(pursuit_snake_baseline_bench snake_baseline_bench.cpp)
target_link_libraries(pursuit_snake_baseline_bench PRIVATE pursuit::learn pursuit::robots
  pursuit::perception CLI11::CLI11 pursuit::warnings)

# Checkpoint store: Save and LoadNewestValid of an N MiB learner part, MiB/s.
add_executable(pursuit_checkpoint_store_bench checkpoint_store_bench.cpp)
target_link_libraries(pursuit_checkpoint_store_bench PRIVATE pursuit::core CLI11::CLI11
  pursuit::warnings)

# WFNN checkpoint with a full replay buffer (head-swing-wfnn shapes): size, write, load, restore.
add_executable(pursuit_wfnn_checkpoint_bench wfnn_checkpoint_bench.cpp)
target_link_libraries(pursuit_wfnn_checkpoint_bench PRIVATE pursuit::learn pursuit::core
  CLI11::CLI11 pursuit::warnings)

# WFNN on the active head in-process, replay in-line: deterministic per seed, for comparing
# learner settings (lag, steps until lag within one control period).
add_executable(pursuit_wfnn_head_study wfnn_head_study.cpp)
target_link_libraries(pursuit_wfnn_head_study PRIVATE pursuit::services CLI11::CLI11
  pursuit::warnings)

# Simulated worlds: head render and step, snake step, physics and ray cast, per frame or step.
# White-box (private classes of the robots' worlds), like the robots' unit tests.
add_executable(pursuit_sim_bench sim_step_bench.cpp)
target_include_directories(pursuit_sim_bench PRIVATE ${PROJECT_SOURCE_DIR}/robots/head/src
  ${PROJECT_SOURCE_DIR}/robots/snake/src)
target_link_libraries(pursuit_sim_bench PRIVATE pursuit::robots PkgConfig::ODE opencv_core
  benchmark::benchmark pursuit::warnings)

# Head template tracking: matchTemplate in the search window and over the frame, Track().
add_executable(pursuit_tracker_bench template_tracker_bench.cpp)
target_link_libraries(pursuit_tracker_bench PRIVATE pursuit::perception opencv_core
  opencv_imgproc benchmark::benchmark pursuit::warnings)

# Mobile robot: the vision's cost per frame (render, carpet grid, SAD tracking).
add_executable(pursuit_mobile_perception_bench mobile_perception_bench.cpp)
target_link_libraries(pursuit_mobile_perception_bench PRIVATE pursuit::robots CLI11::CLI11
  pursuit::warnings)

# Fast DDS data sharing: one sample's round trip between two processes, unbounded vs bounded types.
pursuit_generate_idl(pursuit_bench_msg IDL idl/ping.idl)
add_executable(pursuit_data_sharing_bench data_sharing_bench.cpp)
target_link_libraries(pursuit_data_sharing_bench PRIVATE pursuit_bench_msg pursuit::services
  CLI11::CLI11 pursuit::warnings)
