#include "scenarios/optimal_agent.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/episode_runner.h"
#include "scenarios/rules.h"
#include "scenarios/scenario.h"
#include "worlds/symbolic_world.h"

#include "tests/sanitizers.h"

namespace ecaif::scenarios {
namespace {

std::string PlanText(const Scenario& s, const std::vector<RobotAction>& plan) {
  std::string text;
  for (const RobotAction& a : plan) text += (text.empty() ? "" : ", ") + ActionName(s, a);
  return text;
}

// the sent moves of an episode
int Moves(const EpisodeResult& r) {
  int moves = 0;
  for (const DecisionRecord& d : r.decisions) moves += d.sent ? 1 : 0;
  return moves;
}

EpisodeResult RunSymbolic(const Scenario& s, const Case& c, AgentKind kind) {
  worlds::SymbolicWorld world(s);
  return RunEpisode(s, c, BuildCaseModels(s, c, kind), 0, world);
}

TEST(OptimalAgentTest, FindsTheShortestPlanOfEachPaperCase) {
  const Scenario s = LoadScenario("scenarios/data/paper.yaml");
  const Case& s1b = FindCase(s, "S1b");
  const auto plan = ShortestPlan(s, InitialState(s, s1b), s1b.targets);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(PlanText(s, *plan),
            "Move(UR5e,P7), Move(UR5e,Int), Move(COBOTTA,Int), Move(COBOTTA,P5)");
  // a state that already succeeds needs no move
  const Case& s1a = FindCase(s, "S1a");
  DiscreteState done = InitialState(s, s1a);
  done.objects[0] = s1a.targets[0];
  EXPECT_EQ(ShortestPlan(s, done, s1a.targets)->size(), 0u);
  // a target in no robot's reach: no plan (P5 with COBOTTA's reach cut to its home)
  const Scenario cut = LoadScenario("scenarios/data/paper.yaml", {"robots.COBOTTA.reach=[CO]"});
  EXPECT_FALSE(
      ShortestPlan(cut, InitialState(cut, FindCase(cut, "S1b")), FindCase(cut, "S1b").targets)
          .has_value());
}

TEST(OptimalAgentTest, EcaifMovesEqualTheOptimalAgentsInEveryPaperCase) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  for (const char* file : {"scenarios/data/paper.yaml", "scenarios/data/paper_variations.yaml",
                           "scenarios/data/two_objects.yaml"}) {
    const Scenario s = LoadScenario(file);
    for (const Case& c : s.cases) {
      const EpisodeResult optimal = RunSymbolic(s, c, AgentKind::kOptimal);
      const EpisodeResult ecaif = RunSymbolic(s, c, AgentKind::kEcaif);
      EXPECT_TRUE(optimal.episode.success) << file << " " << c.name;
      EXPECT_TRUE(ecaif.episode.success) << file << " " << c.name;
      EXPECT_EQ(Moves(ecaif), Moves(optimal)) << file << " " << c.name;
      // the optimal agent's decisions are its plan's first moves, probability 1
      for (const DecisionRecord& d : optimal.decisions) EXPECT_EQ(d.probability, 1.0);
    }
  }
}

TEST(OptimalAgentTest, StateOfObservationNeedsEveryWhatOnTheGrid) {
  WorldObservation obs{{1, 3}, {6}, {0, 0}, {}};
  const auto state = StateOfObservation(obs);
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->hands, (std::vector<int>{1, 3}));
  EXPECT_EQ(state->objects, (std::vector<int>{6}));
  obs.objects[0] = std::nullopt;
  EXPECT_FALSE(StateOfObservation(obs).has_value());
}

TEST(BaselineScheduleTest, EveryRobotLetsEachRobotMoveInOneTimestep) {
  const Scenario s = LoadScenario("scenarios/data/paper.yaml");
  const Case& s1a = FindCase(s, "S1a");
  const EpisodeResult every = RunSymbolic(s, s1a, AgentKind::kBaselineEveryRobot);
  // in some timestep both robots sent a move
  bool both = false;
  for (int tau = 0; tau < every.episode.timesteps; ++tau) {
    int sent = 0;
    for (const DecisionRecord& d : every.decisions) sent += d.timestep == tau && d.sent ? 1 : 0;
    both = both || sent == 2;
  }
  EXPECT_TRUE(both);
  EXPECT_TRUE(every.episode.success);
  // the scenario's setting turns the plain baseline into the same schedule
  const Scenario set =
      LoadScenario("scenarios/data/paper.yaml", {"agent.baseline_schedule=every_robot"});
  EXPECT_EQ(set.agent.baseline_schedule, BaselineSchedule::kEveryRobot);
  const EpisodeResult same = RunSymbolic(set, FindCase(set, "S1a"), AgentKind::kBaseline);
  ASSERT_EQ(same.decisions.size(), every.decisions.size());
  for (std::size_t i = 0; i < same.decisions.size(); ++i) {
    EXPECT_EQ(ActionName(s, same.decisions[i].action), ActionName(s, every.decisions[i].action));
  }
  // and the scenario file keeps it
  EXPECT_NE(SaveScenario(set).find("baseline_schedule: every_robot"), std::string::npos);
  EXPECT_EQ(SaveScenario(s).find("baseline_schedule"), std::string::npos);
  try {
    LoadScenario("scenarios/data/paper.yaml", {"agent.baseline_schedule=both"});
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "expected algorithm1 or every_robot for agent.baseline_schedule, found 'both'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ecaif::scenarios
