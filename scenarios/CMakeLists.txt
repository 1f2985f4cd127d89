# ecaif_scenarios: scenario files, the model builders (EC-AIF and agent-centric), the world
# interface with its symbolic implementation, and the episode runner (paper, Algorithm 1).
add_library(ecaif_scenarios
  episode_runner.cc
  model_builder.cc
  mujoco_world.cc
  reach.cc
  rules.cc
  scenario.cc
  symbolic_world.cc
)
add_library(ecaif::scenarios ALIAS ecaif_scenarios)
target_link_libraries(ecaif_scenarios
  PUBLIC ecaif_core ecaif_sim
  PRIVATE yaml-cpp ecaif_options)

if(ECAIF_BUILD_BENCHMARKS)
  # one EC-AIF decision at horizons 1..8 and the symbolic episode rate (bench/scenario_benchmark.cc)
  add_executable(ecaif_scenario_benchmark ${PROJECT_SOURCE_DIR}/bench/scenario_benchmark.cc)
  target_link_libraries(ecaif_scenario_benchmark
    PRIVATE ecaif_scenarios ecaif_options benchmark::benchmark)
  # wall and simulated time per MuJoCo episode and per action, current vs legacy settings
  add_executable(ecaif_mujoco_benchmark ${PROJECT_SOURCE_DIR}/bench/mujoco_benchmark.cc)
  target_link_libraries(ecaif_mujoco_benchmark
    PRIVATE ecaif_scenarios ecaif_options benchmark::benchmark)
endif()
