#include "sim/simulation.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/sim/mujoco_fixture.h"

namespace ecaif::sim {
namespace {

using SimulationTest = MujocoTest;

TEST_F(SimulationTest, EveryModelLoadsWithoutWarning) {
  for (const char* file : {"models/ur5e.xml", "models/cobotta.xml", "models/scene.xml"}) {
    Simulation simulation = Simulation::Load(RepoPath(file));
    EXPECT_EQ(simulation.Step(50), SimStatus::kOk) << file;
  }
}

TEST_F(SimulationTest, KeyframesSettleWithoutContactOrWarning) {
  for (const char* key : {"home", "cobotta_toward_P14"}) {
    Simulation simulation = Simulation::Load(RepoPath("models/scene.xml"), key);
    ASSERT_EQ(simulation.Step(500), SimStatus::kOk) << key;
    for (const ContactInfo& contact : simulation.Observe().contacts) {
      ADD_FAILURE() << key << ": " << contact.geom1 << " x " << contact.geom2;
    }
  }
}

TEST_F(SimulationTest, LoadErrorNamesTheFile) {
  try {
    Simulation::Load(RepoPath("models/no_such_model.xml"));
    FAIL() << "expected SimError";
  } catch (const SimError& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_model.xml"), std::string::npos);
  }
  EXPECT_THROW(Simulation::Load(RepoPath("models/scene.xml"), "no_such_key"), SimError);
}

TEST_F(SimulationTest, RestoredStateReplaysBitwise) {
  Simulation simulation = Simulation::Load(RepoPath("models/scene.xml"), "home");
  simulation.SetControl(0, 1.0);
  simulation.Step(20);
  const SimState start = simulation.SaveState();
  simulation.Step(200);
  const SimState first = simulation.SaveState();
  simulation.RestoreState(start);
  simulation.Step(200);
  const SimState second = simulation.SaveState();
  EXPECT_EQ(first.qpos, second.qpos);
  EXPECT_EQ(first.qvel, second.qvel);
  EXPECT_EQ(first.qacc_warmstart, second.qacc_warmstart);
  EXPECT_EQ(first.time, second.time);
}

TEST_F(SimulationTest, GravityCompensationHoldsTheRestPosture) {
  Simulation simulation = Simulation::Load(RepoPath("models/scene.xml"), "home");
  const WorldSnapshot before = simulation.Observe();
  simulation.Step(1000);
  const WorldSnapshot after = simulation.Observe();
  for (size_t h = 0; h < before.hands.size(); ++h) {
    EXPECT_LT((after.hands[h].p_WT - before.hands[h].p_WT).norm(), 1e-3) << before.hands[h].robot;
  }
}

TEST_F(SimulationTest, ObserveReportsHandsObjectAndTime) {
  Simulation simulation = Simulation::Load(RepoPath("models/scene.xml"), "home");
  const WorldSnapshot snapshot = simulation.Observe();
  ASSERT_EQ(snapshot.hands.size(), 2u);
  EXPECT_EQ(snapshot.hands[0].robot, "ur5e");
  EXPECT_EQ(snapshot.hands[1].robot, "cobotta");
  EXPECT_NEAR(snapshot.hands[0].gripper_opening, 0.05, 1e-9);
  EXPECT_NEAR(snapshot.p_WO.z(), 0.01, 1e-9);
  EXPECT_FALSE(snapshot.hands[0].holding);
  EXPECT_EQ(snapshot.time, 0.0);
}

}  // namespace
}  // namespace ecaif::sim
