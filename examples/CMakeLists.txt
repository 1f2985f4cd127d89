# The examples: agent processes that speak docs/agent-protocol.md (examples/agents/). The Python
# one needs no build; the C++ one is ecaif_example_random_agent (build/bin).
add_executable(ecaif_example_random_agent agents/random_agent.cc)
target_link_libraries(ecaif_example_random_agent PRIVATE nlohmann_json::nlohmann_json
                                                         ecaif_options)
