#include "worlds/mujoco_world.h"

#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "tests/sim/mujoco_fixture.h"

namespace ecaif::worlds {
namespace {

// Every test fails on any MuJoCo warning (sim::MujocoTest).
class MujocoWorldTest : public sim::MujocoTest {
 protected:
  int P(const char* name) const { return scenarios::FindPoint(scenario_.grid, name); }
  int R(const char* name) const { return scenarios::FindRobot(scenario_, name); }
  scenarios::ActionResult Move(MujocoWorld& world, const char* robot, const char* point) {
    scenarios::ActionResult result = world.Apply({R(robot), P(point)});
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

  scenarios::Scenario scenario_ =
      scenarios::LoadScenario(sim::RepoPath("scenarios/data/paper.yaml"));
  double sim_seconds_ = 0.0;
};

TEST_F(MujocoWorldTest, ObservesTheInitialStateAfterReset) {
  MujocoWorld world(scenario_);
  for (std::uint64_t seed : {0u, 1u, 2u}) {
    world.Reset(scenarios::FindCase(scenario_, "S1a"), seed);
    const scenarios::WorldObservation obs = world.Observe();
    EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("UO"))) << "seed " << seed;
    EXPECT_EQ(obs.hands[R("COBOTTA")], std::optional<int>(P("CO"))) << "seed " << seed;
    ASSERT_EQ(obs.objects.size(), 1u);
    EXPECT_EQ(obs.objects[0], std::optional<int>(P("P7"))) << "seed " << seed;
    EXPECT_EQ(world.sim_time(), 0.0);
    EXPECT_FALSE(world.IsSuccess({P("P12")}));
    EXPECT_TRUE(world.IsSuccess({P("P7")}));
  }
  // the start pose is jittered from the seed alone: the same seed gives the same pose, another
  // seed another pose, within 2 mm (+ settling) of P7
  world.Reset(scenarios::FindCase(scenario_, "S1a"), 1);
  const Eigen::Vector3d first = world.simulation().Observe().objects[0].p_WO;
  world.Reset(scenarios::FindCase(scenario_, "S1b"), 1);
  EXPECT_EQ(world.simulation().Observe().objects[0].p_WO, first);
  world.Reset(scenarios::FindCase(scenario_, "S1a"), 2);
  EXPECT_NE(world.simulation().Observe().objects[0].p_WO, first);
  const scenarios::GridPoint& p7 = scenario_.grid.points[P("P7")];
  EXPECT_LT(std::hypot(first.x() - p7.xy[0], first.y() - p7.xy[1]), 0.0035);
  // the posture of S2b: COBOTTA's hand rests above P14 and observes as its home CO
  world.Reset(scenarios::FindCase(scenario_, "S2b"), 0);
  const scenarios::WorldObservation obs = world.Observe();
  EXPECT_EQ(obs.hands[R("COBOTTA")], std::optional<int>(P("CO")));
  EXPECT_EQ(obs.postures[R("COBOTTA")],
            scenarios::FindPosture(scenario_.robots[R("COBOTTA")], "toward_P14"));
}

// Friction coefficients of a geom of the world's model.
Eigen::Vector3d Friction(const MujocoWorld& world, const char* geom) {
  const mjModel& model = world.simulation().model();
  return Eigen::Map<const Eigen::Vector3d>(model.geom_friction +
                                           3 * mj_name2id(&model, mjOBJ_GEOM, geom));
}

TEST_F(MujocoWorldTest, FrictionJitterComesFromTheSeedAndIsRestoredEveryReset) {
  MujocoWorldOptions no_jitter;
  no_jitter.friction_jitter = 0.0;
  MujocoWorld nominal(scenario_, no_jitter);
  MujocoWorld world(scenario_);
  const scenarios::Case& s1a = scenarios::FindCase(scenario_, "S1a");
  world.Reset(s1a, 1);
  const Eigen::Vector3d object1 = Friction(world, "object_geom");
  const Eigen::Vector3d pad1 = Friction(world, "ur5e_pad_left");
  // within 5% of the nominal values, one factor per group: both pads of a robot alike
  for (const char* geom : {"object_geom", "ur5e_pad_left", "cobotta_pad_right"}) {
    const Eigen::Vector3d f = Friction(world, geom);
    const Eigen::Vector3d f0 = Friction(nominal, geom);
    EXPECT_LE((f - f0).cwiseAbs().maxCoeff(), 0.05 * f0.maxCoeff() + 1e-12) << geom;
    EXPECT_NEAR(f.x() / f0.x(), f.z() / f0.z(), 1e-12) << geom;
  }
  EXPECT_EQ(Friction(world, "ur5e_pad_right"), pad1);
  EXPECT_NE(object1, Friction(nominal, "object_geom"));
  // another seed gives other values; the first seed gives exactly the first values again
  world.Reset(s1a, 2);
  EXPECT_NE(Friction(world, "object_geom"), object1);
  world.Reset(scenarios::FindCase(scenario_, "S1b"), 1);
  EXPECT_EQ(Friction(world, "object_geom"), object1);
  EXPECT_EQ(Friction(world, "ur5e_pad_left"), pad1);
}

TEST_F(MujocoWorldTest, ReusedWorldGivesTheSameEpisodeAsAFreshOne) {
  const scenarios::Case& s1a = scenarios::FindCase(scenario_, "S1a");
  const scenarios::CaseModels models =
      scenarios::BuildCaseModels(scenario_, s1a, scenarios::AgentKind::kEcaif);
  // the reused world first runs another case and seed (other friction, other motions)
  MujocoWorld reused(scenario_);
  const scenarios::Case& s2c = scenarios::FindCase(scenario_, "S2c");
  scenarios::RunEpisode(scenario_, s2c,
                        scenarios::BuildCaseModels(scenario_, s2c, scenarios::AgentKind::kEcaif), 9,
                        reused);
  const scenarios::EpisodeResult again = scenarios::RunEpisode(scenario_, s1a, models, 5, reused);
  MujocoWorld fresh(scenario_);
  const scenarios::EpisodeResult first = scenarios::RunEpisode(scenario_, s1a, models, 5, fresh);
  // byte-identical: the final state, the simulated time, every outcome
  const sim::SimState a = fresh.simulation().SaveState();
  const sim::SimState b = reused.simulation().SaveState();
  ASSERT_EQ(a.qpos.size(), b.qpos.size());
  EXPECT_EQ(std::memcmp(a.qpos.data(), b.qpos.data(), a.qpos.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.qvel.data(), b.qvel.data(), a.qvel.size() * sizeof(double)), 0);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(first.episode.sim_time_s, again.episode.sim_time_s);
  EXPECT_EQ(first.episode.object_routes[0], again.episode.object_routes[0]);
  ASSERT_EQ(first.decisions.size(), again.decisions.size());
  for (std::size_t i = 0; i < first.decisions.size(); ++i) {
    EXPECT_EQ(first.decisions[i].outcome_text, again.decisions[i].outcome_text) << i;
  }
  EXPECT_TRUE(first.episode.success);
}

TEST_F(MujocoWorldTest, Ur5eGraspsAtP7AndPlacesAtP12) {
  MujocoWorld world(scenario_);
  world.Reset(scenarios::FindCase(scenario_, "S1a"), 7);
  EXPECT_EQ(Move(world, "UR5e", "P7").outcome, scenarios::Outcome::kGrasped);
  scenarios::WorldObservation obs = world.Observe();
  EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("P7")));
  EXPECT_EQ(obs.objects[0], std::optional<int>(P("P7")));
  EXPECT_TRUE(Holding(world, "ur5e_"));
  EXPECT_FALSE(world.IsSuccess({P("P7")}));

  const scenarios::ActionResult place = Move(world, "UR5e", "P12");
  EXPECT_EQ(place.outcome, scenarios::Outcome::kPlaced) << place.text;
  obs = world.Observe();
  EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("UO")));
  EXPECT_EQ(obs.objects[0], std::optional<int>(P("P12")));
  EXPECT_TRUE(world.IsSuccess({P("P12")}));
  EXPECT_EQ(world.simulation().Status(), sim::SimStatus::kOk);
  EXPECT_NEAR(world.sim_time(), sim_seconds_, 1e-9);
  RecordProperty("sim_time_s", std::to_string(world.sim_time()));
}

TEST_F(MujocoWorldTest, CobottaTowardP14BlocksTheHeldObject) {
  MujocoWorld world(scenario_);
  world.Reset(scenarios::FindCase(scenario_, "S2b"), 3);
  ASSERT_EQ(Move(world, "UR5e", "P7").outcome, scenarios::Outcome::kGrasped);
  const double before = world.sim_time();
  const scenarios::ActionResult blocked = Move(world, "UR5e", "P14");
  EXPECT_EQ(blocked.outcome, scenarios::Outcome::kBlocked) << blocked.text;
  // nothing moved: no simulated time passed, the object is still held above P7
  EXPECT_EQ(world.sim_time(), before);
  EXPECT_TRUE(Holding(world, "ur5e_"));
  const scenarios::WorldObservation obs = world.Observe();
  EXPECT_EQ(obs.hands[R("UR5e")], std::optional<int>(P("P7")));
  EXPECT_EQ(obs.objects[0], std::optional<int>(P("P7")));
  EXPECT_EQ(obs.hands[R("COBOTTA")], std::optional<int>(P("CO")));
}

TEST_F(MujocoWorldTest, StopAndSafetyZoneMoveNothing) {
  MujocoWorld world(scenario_);
  world.Reset(scenarios::FindCase(scenario_, "S1b"), 0);
  EXPECT_EQ(world.Apply({R("UR5e"), -1}).outcome, scenarios::Outcome::kNothing);
  EXPECT_EQ(Move(world, "UR5e", "P5").outcome, scenarios::Outcome::kInfeasible);
  EXPECT_EQ(world.sim_time(), 0.0);
  EXPECT_THROW(world.Apply({5, 0}), std::invalid_argument);
}

TEST_F(MujocoWorldTest, EcaifEpisodeOfS1aMatchesThePaper) {
  MujocoWorld world(scenario_);
  const scenarios::Case& s1a = scenarios::FindCase(scenario_, "S1a");
  const scenarios::CaseModels models =
      scenarios::BuildCaseModels(scenario_, s1a, scenarios::AgentKind::kEcaif);
  const scenarios::EpisodeResult result = scenarios::RunEpisode(scenario_, s1a, models, 0, world);
  EXPECT_TRUE(result.episode.success);
  EXPECT_EQ(result.episode.failures, 0);
  EXPECT_EQ(scenarios::RouteText(scenario_, result.episode.object_routes[0]), "P7 -> P12");
  std::vector<std::string> sent;
  for (const scenarios::DecisionRecord& d : result.decisions) {
    if (d.sent)
      sent.push_back(scenarios::ActionName(scenario_, d.action) + " " +
                     scenarios::OutcomeName(d.outcome));
  }
  EXPECT_EQ(sent, (std::vector<std::string>{"Move(UR5e,P7) grasped", "Move(UR5e,P12) placed"}));
  EXPECT_GT(result.episode.sim_time_s, 0.0);
}

}  // namespace
}  // namespace ecaif::worlds

namespace ecaif::worlds {
namespace {

TEST_F(MujocoWorldTest, AHeldObjectIsPlacedBackWhereItWasGrasped) {
  // the semantics' rule 3 at the hand's own point: carried nowhere, set down, released
  scenarios::Scenario s = scenario_;
  s.objects[0].start = P("Int");
  MujocoWorld world(s);
  scenarios::Case c = scenarios::FindCase(s, "S1b");
  c.starts = {P("Int")};
  world.Reset(c, 0);
  ASSERT_EQ(Move(world, "COBOTTA", "Int").outcome, scenarios::Outcome::kGrasped);
  const scenarios::ActionResult back = Move(world, "COBOTTA", "Int");
  EXPECT_EQ(back.outcome, scenarios::Outcome::kPlaced) << back.text;
  EXPECT_EQ(world.Observe().objects[0], std::optional<int>(P("Int")));
}

}  // namespace
}  // namespace ecaif::worlds
