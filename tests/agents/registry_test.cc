#include "agents/registry.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ecaif::agents {
namespace {

std::vector<std::string> Texts(const std::vector<AgentSpec>& specs) {
  std::vector<std::string> texts;
  texts.reserve(specs.size());
  for (const AgentSpec& s : specs) texts.push_back(AgentSpecText(s));
  return texts;
}

TEST(RegistryTest, BuiltinsAreFoundByNameInRegistryOrder) {
  std::vector<std::string> names;
  for (const BuiltinAgent& a : BuiltinAgents()) names.push_back(a.name);
  EXPECT_EQ(names, (std::vector<std::string>{"ecaif", "aif", "aif_every_robot", "optimal"}));
  EXPECT_EQ(AgentTitle("ecaif"), "EC-AIF");
  EXPECT_EQ(AgentTitle("aif"), "AIF");
  EXPECT_EQ(AgentTitle("mine"), "mine");
  EXPECT_EQ(FindBuiltinAgent("mine"), nullptr);
}

TEST(RegistryTest, AgentListsTakeNamesGroupsAndProcesses) {
  EXPECT_EQ(Texts(ParseAgentList("both")), (std::vector<std::string>{"ecaif", "aif"}));
  EXPECT_EQ(Texts(ParseAgentList("all")).size(), 4U);
  EXPECT_EQ(Texts(ParseAgentList("optimal,ecaif")), (std::vector<std::string>{"optimal", "ecaif"}));
  // a process agent's command takes the rest of the value, commas included
  const std::vector<AgentSpec> specs = ParseAgentList("ecaif,mine=exec:python3 a.py --x 1,2");
  ASSERT_EQ(specs.size(), 2U);
  EXPECT_EQ(specs[1].name, "mine");
  EXPECT_EQ(specs[1].command, "python3 a.py --x 1,2");
  EXPECT_EQ(AgentSpecText(specs[1]), "mine=exec:python3 a.py --x 1,2");
  EXPECT_EQ(ParseAgentSpec(AgentSpecText(specs[1])), specs[1]);
}

TEST(RegistryTest, BadAgentsAreRefusedWithWhatWasExpected) {
  const auto refuses = [](const std::string& text, const std::string& says) {
    try {
      ParseAgentList(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refuses("ecaf",
          "expected an agent name (ecaif, aif, aif_every_robot, optimal) or "
          "NAME=exec:COMMAND, found 'ecaf'");
  refuses("ecaif,,aif", "an empty one");
  refuses("ecaif=exec:python3 x.py", "not a built-in agent's");
  refuses("my agent=exec:x", "letters, digits");
  refuses("mine=exec:  ", "expected a COMMAND");
}

TEST(RegistryTest, TheCanonicalOrderPutsBuiltinsFirstAndRefusesRepeats) {
  const std::vector<AgentSpec> ordered =
      CanonicalAgentOrder({{"zeta", "z"}, {"optimal", ""}, {"alpha", "a"}, {"ecaif", ""}});
  EXPECT_EQ(Texts(ordered),
            (std::vector<std::string>{"ecaif", "optimal", "zeta=exec:z", "alpha=exec:a"}));
  EXPECT_THROW(CanonicalAgentOrder({{"ecaif", ""}, {"ecaif", ""}}), std::invalid_argument);
  EXPECT_THROW(CanonicalAgentOrder({}), std::invalid_argument);
}

}  // namespace
}  // namespace ecaif::agents
