ecaif_add_test(ecaif_scenarios_tests
  SOURCES
    episode_runner_test.cc
    faults_test.cc
    model_builder_test.cc
    model_transitions_test.cc
    optimal_agent_test.cc
    paper_layout_paths_test.cc
    planning_horizon_test.cc
    detected_layout_test.cc
    scenario_errors_test.cc
    scenario_test.cc
    unmodelled_test.cc
  LIBS ecaif_scenarios ecaif_worlds ecaif_io)
# fitted observation models (scenarios/observation_model.h) and the A the builders make of them
ecaif_add_test(ecaif_observation_model_test SOURCES observation_model_test.cc LIBS ecaif_scenarios)
