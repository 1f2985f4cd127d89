# ecaif_scenarios: scenario files, the model builders (EC-AIF and agent-centric), the world
# interface (its worlds are in worlds/), and the episode runner (paper, Algorithm 1). It needs
# the core and yaml-cpp only: no MuJoCo, OMPL or rendering.
add_library(ecaif_scenarios
  episode_runner.cc
  model_agent.cc
  model_builder.cc
  model_options.cc
  model_transitions.cc
  observation_model.cc
  optimal_agent.cc
  rules.cc
  scenario.cc
  scenario_agent.cc
  scenario_cases.cc
  scenario_cell.cc
  scenario_lookups.cc
  scenario_robots.cc
  scenario_settings.cc
  scenario_yaml.cc
  yaml_error.cc
)
add_library(ecaif::scenarios ALIAS ecaif_scenarios)
target_link_libraries(ecaif_scenarios
  PUBLIC ecaif_common ecaif_core yaml-cpp
  PRIVATE ecaif_options)

