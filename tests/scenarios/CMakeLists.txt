ecaif_add_test(ecaif_scenarios_tests
  SOURCES
    episode_runner_test.cc
    model_builder_test.cc
    symbolic_world_test.cc
    scenario_test.cc
  LIBS ecaif_scenarios ecaif_bench)
