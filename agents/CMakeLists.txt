# ecaif_agents: every agent a batch can run, found by name (agents/registry.h): the built-in
# agents of scenarios/ and agents from outside as processes speaking the protocol of
# docs/agent-protocol.md (JSON lines over stdin and stdout; POSIX pipes). It needs the scenarios
# and nlohmann-json only: no MuJoCo, OMPL or rendering.
add_library(ecaif_agents
  agent_protocol.cc
  child_process.cc
  process_agent.cc
  registry.cc
)
add_library(ecaif::agents ALIAS ecaif_agents)
target_link_libraries(ecaif_agents
  PUBLIC ecaif_scenarios nlohmann_json::nlohmann_json
  PRIVATE ecaif_options)
