# Google Benchmark micro-benchmarks of every layer (docs/performance.md).

# decisions of the models the builders make from paper.yaml (dense beliefs, bigger cells), with
# peak memory
add_executable(ecaif_core_benchmark core_benchmark.cc core_agreement_benchmark.cc
                                    core_benchmark_support.cc core_learning_benchmark.cc)
target_link_libraries(ecaif_core_benchmark PRIVATE ecaif_worlds ecaif_io ecaif_options
                      benchmark::benchmark)
# one EC-AIF decision at horizons 1..8 and the symbolic episode rate
add_executable(ecaif_scenario_benchmark scenario_benchmark.cc)
target_link_libraries(ecaif_scenario_benchmark
  PRIVATE ecaif_worlds ecaif_options benchmark::benchmark)
# wall and simulated time per MuJoCo episode and per action
add_executable(ecaif_mujoco_benchmark mujoco_benchmark.cc)
target_link_libraries(ecaif_mujoco_benchmark
  PRIVATE ecaif_worlds ecaif_options benchmark::benchmark)
# median planning time per move and IK time per pose in the paper's assembled cell
add_executable(ecaif_planning_benchmark planning_benchmark.cc)
target_link_libraries(ecaif_planning_benchmark PRIVATE ecaif_worlds ecaif_options
                      benchmark::benchmark)
# steps per second of the paper's cell in the harness vs mujoco-testspeed; planning per move
add_executable(ecaif_physics_benchmark physics_benchmark.cc)
target_link_libraries(ecaif_physics_benchmark PRIVATE ecaif_worlds ecaif_options
                      benchmark::benchmark)
# a process agent's decision over the protocol (docs/agent-protocol.md) vs a built-in's
add_executable(ecaif_agents_benchmark agents_benchmark.cc)
target_link_libraries(ecaif_agents_benchmark PRIVATE ecaif_agents ecaif_worlds ecaif_options benchmark::benchmark)
add_dependencies(ecaif_agents_benchmark ecaif_example_random_agent)
# one camera observation (two 640 x 480 OSMesa renders, segmentation, fusion) vs the ground truth
add_executable(ecaif_camera_benchmark camera_benchmark.cc)
target_link_libraries(ecaif_camera_benchmark PRIVATE ecaif_worlds ecaif_options
                      benchmark::benchmark)
