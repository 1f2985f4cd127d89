#include "agents/agent_protocol.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/scenario.h"

namespace ecaif::agents {
namespace {

using nlohmann::json;

class AgentProtocolTest : public ::testing::Test {
 protected:
  scenarios::Scenario paper_ = scenarios::LoadScenario("scenarios/data/paper.yaml");
  const scenarios::Case& s1b_ = scenarios::FindCase(paper_, "S1b");
};

TEST_F(AgentProtocolTest, ActionNamesFollowTheModelsControlOrder) {
  const std::vector<std::string> names = ActionNames(paper_);
  // every robot's Move to each of the 15 points, then its Stop
  ASSERT_EQ(names.size(), 2U * 16U);
  EXPECT_EQ(names[0], "Move(UR5e,P1)");
  EXPECT_EQ(names[1], "Move(UR5e,UO)");
  EXPECT_EQ(names[15], "Stop(UR5e)");
  EXPECT_EQ(names[16], "Move(COBOTTA,P1)");
  EXPECT_EQ(names[31], "Stop(COBOTTA)");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto action = FindAction(paper_, names[i]);
    ASSERT_TRUE(action) << names[i];
    EXPECT_EQ(scenarios::ActionName(paper_, *action), names[i]);
  }
}

TEST_F(AgentProtocolTest, FindActionTakesAPointsNameOrLabelAndNothingElse) {
  const auto by_name = FindAction(paper_, "Move(UR5e,P3)");
  const auto by_label = FindAction(paper_, "Move(UR5e,Int)");
  ASSERT_TRUE(by_name && by_label);
  EXPECT_EQ(by_name->point, by_label->point);
  for (const char* bad : {"Move(UR5e,P16)", "Move(UR6,P3)", "Stop(UR5e,P3)", "Move(UR5e)",
                          "Fly(UR5e,P3)", "Move UR5e P3", "", "Stop()"}) {
    EXPECT_FALSE(FindAction(paper_, bad)) << bad;
  }
}

TEST_F(AgentProtocolTest, TheEpisodeMessageTellsWhatAnAgentMayKnow) {
  const json m = EpisodeMessage(paper_, s1b_, 7, "mine");
  EXPECT_EQ(m["type"], "episode");
  EXPECT_EQ(m["protocol"], "ecaif-agent/1");
  EXPECT_EQ(m["seed"], 7);
  EXPECT_EQ(m["case"]["name"], "S1b");
  EXPECT_EQ(m["case"]["T"], s1b_.T);
  EXPECT_EQ(m["case"]["targets"]["object"], "P5");
  EXPECT_EQ(m["scenario"]["grid"]["points"].size(), 15U);
  EXPECT_EQ(m["scenario"]["grid"]["points"][2]["label"], "Int");
  EXPECT_EQ(m["scenario"]["grid"]["points"][2]["name"], "P3");
  const json& ur5e = m["scenario"]["robots"][0];
  EXPECT_EQ(ur5e["name"], "UR5e");
  EXPECT_EQ(ur5e["home"], "UO");
  EXPECT_EQ(ur5e["reach"].size(), paper_.robots[0].reach.size());
  EXPECT_EQ(m["actions"].size(), 32U);
  // no world state: the object's start is seen in the first observation, not told
  EXPECT_EQ(m["case"].find("starts"), m["case"].end());
}

TEST_F(AgentProtocolTest, TheStepMessageCarriesTheObservationEventsAndLastOutcome) {
  scenarios::WorldObservation obs;
  obs.hands = {0, std::nullopt};
  obs.objects = {6};
  obs.postures = {0, 0};
  scenarios::TimestepStart start;
  start.timestep = 3;
  start.targets = {8};
  scenarios::Event e;
  e.kind = scenarios::EventKind::kSetTarget;
  e.object = 0;
  e.point = 8;
  start.events = {e};
  LastAction last;
  last.action = scenarios::RobotAction{0, 6};
  last.sent = true;
  last.outcome = scenarios::Outcome::kGrasped;
  const json m = StepMessage(paper_, start, obs, last);
  EXPECT_EQ(m["t"], 3);
  EXPECT_EQ(m["observation"]["hands"]["UR5e"], "P1");
  EXPECT_TRUE(m["observation"]["hands"]["COBOTTA"].is_null());
  EXPECT_EQ(m["observation"]["objects"]["object"], "P7");
  EXPECT_EQ(m["observation"]["off_centre"]["object"], false);
  EXPECT_EQ(m["events"][0]["type"], "set_target");
  EXPECT_EQ(m["events"][0]["point"], "P9");
  EXPECT_EQ(m["targets"]["object"], "P9");
  EXPECT_EQ(m["last"]["action"], "Move(UR5e,P7)");
  EXPECT_EQ(m["last"]["outcome"], "grasped");
  EXPECT_TRUE(StepMessage(paper_, start, obs, std::nullopt)["last"].is_null());
}

TEST_F(AgentProtocolTest, AnswersAreReadStrictly) {
  EXPECT_EQ(ParseStepAnswer(paper_, R"j({"action": "Move(COBOTTA,P5)"})j").action->robot, 1);
  EXPECT_FALSE(ParseStepAnswer(paper_, R"j({"action": null})j").action);
  const StepAnswer a = ParseStepAnswer(paper_, R"j({"action": "Stop(UR5e)", "probability": 0.25,
                                                   "G": -1.5, "note": "ignored"})j");
  EXPECT_TRUE(a.action->is_stop());
  EXPECT_DOUBLE_EQ(a.probability, 0.25);
  EXPECT_DOUBLE_EQ(a.G, -1.5);
  const auto fails = [&](const std::string& line, const std::string& says) {
    try {
      ParseStepAnswer(paper_, line);
      ADD_FAILURE() << "accepted " << line;
    } catch (const ProtocolError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  fails("Move(UR5e,P7)", "expected one JSON object per line, found 'Move(UR5e,P7)'");
  fails("[1, 2]", "expected a JSON object");
  fails(R"j({"act": "Stop(UR5e)"})j", "expected an \"action\" key");
  fails(R"j({"action": 3})j", "found '3'");
  fails(R"j({"action": "Move(UR5e,P99)"})j", "found 'Move(UR5e,P99)'");
  fails(R"j({"action": null, "probability": 2})j", "in [0, 1]");
  fails(R"j({"action": null, "G": "high"})j", "finite number");
  EXPECT_NO_THROW(ParseReady(R"j({"type": "ready", "name": "x"})j"));
  EXPECT_THROW(ParseReady(R"j({"action": null})j"), ProtocolError);
  EXPECT_THROW(ParseReady("ready"), ProtocolError);
}

}  // namespace
}  // namespace ecaif::agents
