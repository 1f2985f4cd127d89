// Fault injection in the MuJoCo world: a grasp slip really drops the object, a disturbance really
// pushes the object and moves COBOTTA, a planner time limit reaches the planner, and every fault
// is seeded.

#include <cmath>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "scenarios/episode_runner.h"
#include "scenarios/scenario.h"
#include "sim/simulation.h"
#include "tests/sim/mujoco_fixture.h"
#include "worlds/mujoco_world.h"

namespace ecaif::worlds {
namespace {

// Every test fails on any MuJoCo warning (sim::MujocoTest): faults stay within honest physics.
class MujocoFaultsTest : public sim::MujocoTest {
 protected:
  static scenarios::Scenario Paper(const std::vector<std::string>& overrides,
                                   const char* file = "scenarios/data/paper.yaml") {
    return scenarios::LoadScenario(sim::RepoPath(file), overrides);
  }
  static int P(const scenarios::Scenario& s, const char* name) {
    return scenarios::FindPoint(s.grid, name);
  }
  static int R(const scenarios::Scenario& s, const char* name) {
    return scenarios::FindRobot(s, name);
  }
  static Eigen::Vector3d ObjectPosition(const MujocoWorld& world) {
    return world.simulation().Observe().objects[0].p_WO;
  }
  static Eigen::VectorXd CobottaQ(const MujocoWorld& world) {
    const mjModel& m = world.simulation().model();
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) {
      const std::string name = "cobotta_j" + std::to_string(j + 1);
      q[j] =
          world.simulation().data().qpos[m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, name.c_str())]];
    }
    return q;
  }
};

TEST_F(MujocoFaultsTest, AGraspSlipDropsTheCarriedObject) {
  // the slide fingers (where this seed's drop lands is the gripper's: the linkage's lands at P14)
  const scenarios::Scenario s =
      Paper({"faults.grasp_slip.probability=1", "faults.grasp_slip.force_scale=0",
             "faults.grasp_slip.duration=0.3"},
            "scenarios/grippers/paper_slide.yaml");
  MujocoWorld world(s);
  world.Reset(scenarios::FindCase(s, "S1a"), 0);
  ASSERT_EQ(world.Apply({R(s, "UR5e"), P(s, "P7")}).outcome, scenarios::Outcome::kGrasped);
  EXPECT_EQ(world.injected_faults().slips, 0);  // a pick is not a carry
  // (with seed 0 the slip starts early enough for the object to land off the grid; a late slip
  // may drop it onto the target, which then counts: the physics decides)
  const scenarios::ActionResult carry = world.Apply({R(s, "UR5e"), P(s, "P14")});
  EXPECT_EQ(world.injected_faults().slips, 1);
  EXPECT_EQ(carry.outcome, scenarios::Outcome::kFailed) << carry.text;
  EXPECT_NE(carry.text.find("grasp_lost"), std::string::npos) << carry.text;
  EXPECT_FALSE(world.IsSuccess({P(s, "P14")}));
  // the object is not in the hand: it lies below the height it was carried at
  for (const sim::HandSnapshot& hand : world.simulation().Observe().hands) {
    EXPECT_FALSE(hand.holding) << hand.robot;
  }
  const Eigen::Vector3d fell = ObjectPosition(world);
  EXPECT_LT(fell.z(), 0.05);
  // it lies between points, off every point's tolerance but within the recovery radius of its
  // nearest point, where it is observed; it is not lost
  const std::optional<int> seen = world.Observe().objects[0];
  ASSERT_TRUE(seen.has_value());
  const scenarios::GridPoint& nearest = s.grid.points[static_cast<std::size_t>(*seen)];
  const double off = std::hypot(fell.x() - nearest.xy[0], fell.y() - nearest.xy[1]);
  EXPECT_GT(off, s.grid.tolerance) << scenarios::PointLabel(s.grid, *seen);
  EXPECT_LE(off, s.grid.ObjectRadius());
  EXPECT_EQ(world.LostObject(), std::nullopt);
  // a Move to that point grasps it where it lies (at the nominal point the fingers would
  // close on nothing)
  const scenarios::ActionResult regrasp = world.Apply({R(s, "UR5e"), *seen});
  EXPECT_EQ(regrasp.outcome, scenarios::Outcome::kGrasped) << regrasp.text;
}

TEST_F(MujocoFaultsTest, TheNoisySeedThatStrandedTheObjectOnAHomePointNowSucceeds) {
  // S2b and S2c seed 98 at 5% observation noise: before, a noisy observation made EC-AIF set
  // the object down on UR5e's home point, which no action of its model could leave, and it
  // idled until T. A resting hand now carries an object from its home.
  const scenarios::Scenario s = Paper({"faults.observation_noise=0.05"});
  MujocoWorld world(s);
  for (const char* name : {"S2b", "S2c"}) {
    const scenarios::Case& c = scenarios::FindCase(s, name);
    const scenarios::EpisodeResult r = scenarios::RunEpisode(
        s, c, scenarios::BuildCaseModels(s, c, scenarios::AgentKind::kEcaif), 98, world);
    EXPECT_TRUE(r.episode.success) << name;
    EXPECT_EQ(r.episode.failure_cause, scenarios::FailureCause::kNone) << name;
    EXPECT_GT(r.episode.noisy_observations, 0) << name;
  }
}

TEST_F(MujocoFaultsTest, WithoutTheSlipTheSameCarryPlaces) {
  // force_scale and duration set, probability 0: the fault is off and the carry is the usual one
  const scenarios::Scenario s = Paper({"faults.grasp_slip.force_scale=0"});
  MujocoWorld world(s);
  world.Reset(scenarios::FindCase(s, "S1a"), 0);
  ASSERT_EQ(world.Apply({R(s, "UR5e"), P(s, "P7")}).outcome, scenarios::Outcome::kGrasped);
  EXPECT_EQ(world.Apply({R(s, "UR5e"), P(s, "P12")}).outcome, scenarios::Outcome::kPlaced);
  EXPECT_TRUE(world.IsSuccess({P(s, "P12")}));
  EXPECT_EQ(world.injected_faults().slips, 0);
}

TEST_F(MujocoFaultsTest, ADisturbancePushesTheObjectAndMovesCobottaPhysically) {
  const scenarios::Scenario s =
      Paper({"faults.disturbance.probability=1", "faults.disturbance.object_push=0.06",
             "faults.disturbance.robot=COBOTTA", "faults.disturbance.joint_offset=0.1"});
  MujocoWorld world(s);
  std::optional<Eigen::Vector3d> first;
  for (int run = 0; run < 2; ++run) {
    world.Reset(scenarios::FindCase(s, "S1a"), 3);
    const Eigen::Vector3d p0 = ObjectPosition(world);
    const Eigen::VectorXd q0 = CobottaQ(world);
    world.BeginTimestep(0);
    EXPECT_EQ(world.injected_faults().disturbances, 1);
    const Eigen::Vector3d p1 = ObjectPosition(world);
    // pushed along the table (up to 6 cm, not lifted, not tipped over)
    const double moved = std::hypot(p1.x() - p0.x(), p1.y() - p0.y());
    EXPECT_GT(moved, 0.002);
    EXPECT_LT(moved, 0.08);
    EXPECT_NEAR(p1.z(), p0.z(), 0.002);
    // COBOTTA rests elsewhere, within the offset, and got there by moving
    const Eigen::VectorXd q1 = CobottaQ(world);
    EXPECT_GT((q1 - q0).cwiseAbs().maxCoeff(), 0.005);
    EXPECT_LT((q1 - q0).cwiseAbs().maxCoeff(), 0.1 + 0.02);
    EXPECT_GT(world.sim_time(), 0.5);
    // the same seed gives the same disturbance
    if (first) {
      EXPECT_EQ(p1, *first);
    }
    first = p1;
  }
}

TEST_F(MujocoFaultsTest, DisturbancesAreSeeded) {
  const scenarios::Scenario s =
      Paper({"faults.disturbance.probability=1", "faults.disturbance.object_push=0.06"});
  MujocoWorld world(s);
  auto pushed = [&](std::uint64_t seed) {
    world.Reset(scenarios::FindCase(s, "S1a"), seed);
    world.BeginTimestep(0);
    return ObjectPosition(world);
  };
  const Eigen::Vector3d a = pushed(5);
  EXPECT_EQ(pushed(5), a);
  EXPECT_GT((pushed(6) - a).norm(), 1e-4);
}

TEST_F(MujocoFaultsTest, APlannerTimeLimitReachesTheSkills) {
  // (the paper's cell plans every move as a straight joint-space line, which OMPL's time limit
  // does not bound: the limit matters only for paths that need a search)
  EXPECT_EQ(MujocoWorld(Paper({})).options().skills.plan_time_limit,
            sim::SkillOptions{}.plan_time_limit);
  EXPECT_EQ(MujocoWorld(Paper({"faults.planner_time_limit=0.05"})).options().skills.plan_time_limit,
            0.05);
}

TEST_F(MujocoFaultsTest, AnEpisodeCountsItsSlips) {
  const scenarios::Scenario s = Paper({"faults.grasp_slip.probability=1", "cases.S2a.T=4"});
  const scenarios::Case& c = scenarios::FindCase(s, "S2a");
  MujocoWorld world(s);
  const scenarios::EpisodeResult r = scenarios::RunEpisode(
      s, c, scenarios::BuildCaseModels(s, c, scenarios::AgentKind::kEcaif), 0, world);
  EXPECT_GE(r.episode.slips, 1);
  EXPECT_GE(r.episode.failures, 1);
  bool lost = false;
  for (const scenarios::DecisionRecord& d : r.decisions) {
    lost = lost || d.outcome_text.find("grasp_lost") != std::string::npos;
  }
  EXPECT_TRUE(lost);
  EXPECT_EQ(r.episode.disturbances, 0);
}

}  // namespace
}  // namespace ecaif::worlds
