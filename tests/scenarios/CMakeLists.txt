ecaif_add_test(ecaif_scenarios_tests
  SOURCES
    episode_runner_test.cc
    model_builder_test.cc
    symbolic_world_test.cc
    scenario_test.cc
  LIBS ecaif_scenarios ecaif_bench)
# the MuJoCo world (physics, about 20 s of simulated motion)
ecaif_add_test(ecaif_mujoco_world_test SOURCES mujoco_world_test.cc LIBS ecaif_scenarios LABELS sim)
