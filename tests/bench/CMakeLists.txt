# Benchmarks: run by name, they print their figures (README "Performance" quotes them).
add_executable(pursuit_head_pipeline_bench head_pipeline_bench.cpp)
target_link_libraries(pursuit_head_pipeline_bench PRIVATE pursuit::services pursuit::warnings)
add_dependencies(pursuit_head_pipeline_bench pursuit)

# PPO learner: one Update with Table 5.1 shapes, single and batched policy forward passes.
add_executable(pursuit_ppo_bench ppo_bench.cpp)
target_link_libraries(pursuit_ppo_bench PRIVATE pursuit::learn benchmark::benchmark
  pursuit::warnings)
