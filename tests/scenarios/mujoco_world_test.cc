#include "scenarios/mujoco_world.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "tests/sim/mujoco_fixture.h"

namespace ecaif::scenarios {
namespace {

// Every test fails on any MuJoCo warning (sim::MujocoTest).
class MujocoWorldTest : public sim::MujocoTest {
 protected:
  int P(const char* name) const { return FindPoint(scenario_.grid, name); }
  int R(const char* name) const { return FindRobot(scenario_, name); }
  ActionResult Move(MujocoWorld& world, const char* robot, const char* point) {
    const ActionResult result = world.Apply({R(robot), P(point)});
    for (const sim::SkillResult& skill : world.last_skills()) {
      sim_seconds_ += skill.sim_time;
    }
    return result;
  }
  // True when both pads of the robot's gripper touch the object.
  bool Holding(const MujocoWorld& world, const std::string& prefix) const {
    for (const sim::HandSnapshot& hand : world.simulation().Observe().hands) {
      if (hand.robot == prefix) return hand.holding;
    }
    return false;
  }

  Scenario scenario_ = LoadScenario(sim::RepoPath("scenarios/data/paper.yaml"));
  double sim_seconds_ = 0.0;
};

TEST_F(MujocoWorldTest, ObservesTheInitialStateAfterReset) {
  MujocoWorld world(scenario_);
  for (std::uint64_t seed : {0u, 1u, 2u}) {
    world.Reset(FindCase(scenario_, "S1a"), seed);
    const WorldObservation obs = world.Observe();
    EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("UO"))) << "seed " << seed;
    EXPECT_EQ(obs.hands[R("COBOTTA")], std::optional<int>(P("CO"))) << "seed " << seed;
    ASSERT_EQ(obs.objects.size(), 1u);
    EXPECT_EQ(obs.objects[0], std::optional<int>(P("P7"))) << "seed " << seed;
    EXPECT_EQ(world.sim_time(), 0.0);
    EXPECT_FALSE(world.IsSuccess(P("P12")));
    EXPECT_TRUE(world.IsSuccess(P("P7")));
  }
  // the start pose is jittered from the seed alone: the same seed gives the same pose, another
  // seed another pose, within 2 mm (+ settling) of P7
  world.Reset(FindCase(scenario_, "S1a"), 1);
  const Eigen::Vector3d first = world.simulation().Observe().p_WO;
  world.Reset(FindCase(scenario_, "S1b"), 1);
  EXPECT_EQ(world.simulation().Observe().p_WO, first);
  world.Reset(FindCase(scenario_, "S1a"), 2);
  EXPECT_NE(world.simulation().Observe().p_WO, first);
  const GridPoint& p7 = scenario_.grid.points[P("P7")];
  EXPECT_LT(std::hypot(first.x() - p7.xy[0], first.y() - p7.xy[1]), 0.0035);
  // the posture of S2b: COBOTTA's hand rests above P14 and observes as its home CO
  world.Reset(FindCase(scenario_, "S2b"), 0);
  const WorldObservation obs = world.Observe();
  EXPECT_EQ(obs.hands[R("COBOTTA")], std::optional<int>(P("CO")));
  EXPECT_EQ(obs.postures[R("COBOTTA")],
            FindPosture(scenario_.robots[R("COBOTTA")], "toward_P14"));
}

TEST_F(MujocoWorldTest, Ur5eGraspsAtP7AndPlacesAtP12) {
  MujocoWorld world(scenario_);
  world.Reset(FindCase(scenario_, "S1a"), 7);
  EXPECT_EQ(Move(world, "UR5e", "P7").outcome, Outcome::kGrasped);
  WorldObservation obs = world.Observe();
  EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("P7")));
  EXPECT_EQ(obs.objects[0], std::optional<int>(P("P7")));
  EXPECT_TRUE(Holding(world, "ur5e"));
  EXPECT_FALSE(world.IsSuccess(P("P7")));

  const ActionResult place = Move(world, "UR5e", "P12");
  EXPECT_EQ(place.outcome, Outcome::kPlaced) << place.text;
  obs = world.Observe();
  EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("UO")));
  EXPECT_EQ(obs.objects[0], std::optional<int>(P("P12")));
  EXPECT_TRUE(world.IsSuccess(P("P12")));
  EXPECT_EQ(world.simulation().Status(), sim::SimStatus::kOk);
  EXPECT_NEAR(world.sim_time(), sim_seconds_, 1e-9);
  RecordProperty("sim_time_s", std::to_string(world.sim_time()));
}

TEST_F(MujocoWorldTest, CobottaTowardP14BlocksTheHeldObject) {
  MujocoWorld world(scenario_);
  world.Reset(FindCase(scenario_, "S2b"), 3);
  ASSERT_EQ(Move(world, "UR5e", "P7").outcome, Outcome::kGrasped);
  const double before = world.sim_time();
  const ActionResult blocked = Move(world, "UR5e", "P14");
  EXPECT_EQ(blocked.outcome, Outcome::kBlocked) << blocked.text;
  // nothing moved: no simulated time passed, the object is still held above P7
  EXPECT_EQ(world.sim_time(), before);
  EXPECT_TRUE(Holding(world, "ur5e"));
  const WorldObservation obs = world.Observe();
  EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("P7")));
  EXPECT_EQ(obs.objects[0], std::optional<int>(P("P7")));
  EXPECT_EQ(obs.hands[R("COBOTTA")], std::optional<int>(P("CO")));
}

TEST_F(MujocoWorldTest, StopAndSafetyZoneMoveNothing) {
  MujocoWorld world(scenario_);
  world.Reset(FindCase(scenario_, "S1b"), 0);
  EXPECT_EQ(world.Apply({R("UR5e"), -1}).outcome, Outcome::kNothing);
  EXPECT_EQ(Move(world, "UR5e", "P5").outcome, Outcome::kInfeasible);
  EXPECT_EQ(world.sim_time(), 0.0);
  EXPECT_THROW(world.Apply({5, 0}), std::invalid_argument);
}

TEST_F(MujocoWorldTest, EcaifEpisodeOfS1aMatchesThePaper) {
  MujocoWorld world(scenario_);
  const Case& s1a = FindCase(scenario_, "S1a");
  const CaseModels models = BuildCaseModels(scenario_, s1a, AgentKind::kEcaif);
  const EpisodeResult result = RunEpisode(scenario_, s1a, models, 0, world);
  EXPECT_TRUE(result.episode.success);
  EXPECT_EQ(result.episode.failures, 0);
  EXPECT_EQ(RouteText(scenario_, result.episode.object_route), "P7 -> P12");
  std::vector<std::string> sent;
  for (const DecisionRecord& d : result.decisions) {
    if (d.sent) sent.push_back(ActionName(scenario_, d.action) + " " + OutcomeName(d.outcome));
  }
  EXPECT_EQ(sent, (std::vector<std::string>{"Move(UR5e,P7) grasped", "Move(UR5e,P12) placed"}));
  EXPECT_GT(result.episode.sim_time_s, 0.0);
}

}  // namespace
}  // namespace ecaif::scenarios
