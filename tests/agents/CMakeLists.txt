ecaif_add_test(ecaif_agents_tests
  SOURCES
    agent_protocol_test.cc
    registry_test.cc
  LIBS ecaif_agents)
