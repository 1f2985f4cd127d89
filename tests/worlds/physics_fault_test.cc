// Physics faults end the episode, not the batch: a scene whose UR5e carries an absurdly stiff
// actuator (tests/testdata/faults/unstable_scene.xml) loads and rests normally, and goes
// unstable as soon as the UR5e moves. The MuJoCo world must throw WorldFault naming the cause,
// and the batch must record a failed row and run the next episode on a rebuilt world. And with
// every injected fault on, a batch gives the same episodes on 1 and 2 threads.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/run/batch.h"
#include "scenarios/scenario.h"
#include "sim/simulation.h"
#include "worlds/mujoco_world.h"

#include "tests/sanitizers.h"

namespace ecaif::worlds {
namespace {

const std::string kPaper = "scenarios/data/paper.yaml";

std::string UnstableScene() {
  return std::filesystem::absolute("tests/testdata/faults/unstable_scene.xml").string();
}

// Collects the episodes a batch delivers.
class CollectingReporter final : public bench::Reporter {
 public:
  void Begin(const bench::BatchInfo&) override {}
  void Episode(const bench::EpisodeReport& report) override { reports.push_back(report); }
  void End(const bench::BatchTotals& totals) override { failed = totals.failed; }

  std::vector<bench::EpisodeReport> reports;
  int failed = -1;
};

TEST(PhysicsFaultTest, AnUnstableMoveThrowsAWorldFaultNamingTheCause) {
  sim::InstallMujocoHandlers();
  const scenarios::Scenario s = scenarios::LoadScenario(kPaper, {"scene=" + UnstableScene()});
  MujocoWorld world(s);
  // at rest the broken actuator applies no force: the world resets and observes normally
  world.Reset(scenarios::FindCase(s, "S1a"), 0);
  EXPECT_EQ(world.Observe().objects[0], std::optional<int>(scenarios::FindPoint(s.grid, "P7")));
  try {
    world.Apply({scenarios::FindRobot(s, "UR5e"), scenarios::FindPoint(s.grid, "P7")});
    FAIL() << "expected a WorldFault";
  } catch (const scenarios::WorldFault& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("MuJoCo unstable during Move(UR5e,P7) at sim time "), std::string::npos)
        << message;
    EXPECT_NE(message.find("QACC"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // the world can be reset and used again
  world.Reset(scenarios::FindCase(s, "S1a"), 1);
  EXPECT_EQ(world.Observe().objects[0], std::optional<int>(scenarios::FindPoint(s.grid, "P7")));
  EXPECT_EQ(world.simulation().Status(), sim::SimStatus::kOk);
  sim::TakeMujocoMessages();
}

TEST(PhysicsFaultTest, TheBatchRecordsAFailedRowAndRunsTheNextEpisode) {
  // S1a moves the UR5e (unstable); S1b, with its target moved to the object's start, succeeds
  // at once without a move, on the world rebuilt after the fault
  bench::BatchRequest request;
  request.scenario_path = kPaper;
  request.overrides = {"scene=" + UnstableScene(), "cases.S1b.target=P7"};
  request.cases = {"S1a", "S1b"};
  request.agents = {{"ecaif", ""}};
  request.backend = "mujoco";
  request.seeds = 1;
  request.threads = 1;
  // the broken cell fails the reach check before any episode (every move is unstable): skip it
  // to see the fault inside a run
  request.check_reach = false;
  CollectingReporter reporter;
  bench::RunBatch(request, {&reporter});
  ASSERT_EQ(reporter.reports.size(), 2u);
  EXPECT_EQ(reporter.failed, 1);
  const bench::EpisodeReport& broken = reporter.reports[0];
  EXPECT_EQ(broken.result.episode.case_name, "S1a");
  EXPECT_NE(broken.error.find("MuJoCo unstable during Move(UR5e,P7)"), std::string::npos)
      << broken.error;
  const bench::EpisodeReport& next = reporter.reports[1];
  EXPECT_EQ(next.result.episode.case_name, "S1b");
  EXPECT_TRUE(next.error.empty()) << next.error;
  EXPECT_TRUE(next.result.episode.success);
  EXPECT_EQ(next.result.episode.timesteps, 0);
  sim::TakeMujocoMessages();
}

// Runs S1b and S2c with `threads` workers and every MuJoCo fault on; returns the reports.
std::vector<bench::EpisodeReport> RunFaulty(int threads) {
  bench::BatchRequest request;
  request.scenario_path = kPaper;
  request.overrides = {"faults.grasp_slip.probability=0.5", "faults.observation_noise=0.1",
                       "faults.disturbance={probability: 0.3, object_push: 0.02}",
                       "faults.disturbance.robot=COBOTTA", "faults.disturbance.joint_offset=0.03"};
  request.cases = {"S1b", "S2c"};
  request.agents = {{"ecaif", ""}};
  request.backend = "mujoco";
  request.seeds = 2;
  request.threads = threads;
  CollectingReporter reporter;
  bench::RunBatch(request, {&reporter});
  return reporter.reports;
}

TEST(PhysicsFaultTest, InjectedFaultsGiveTheSameEpisodesWhateverTheThreadCount) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const std::vector<bench::EpisodeReport> one = RunFaulty(1);
  const std::vector<bench::EpisodeReport> two = RunFaulty(2);
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(two.size(), one.size());
  int slips = 0, disturbances = 0, noisy = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    const scenarios::EpisodeRecord& a = one[i].result.episode;
    const scenarios::EpisodeRecord& b = two[i].result.episode;
    EXPECT_TRUE(one[i].error.empty()) << one[i].error;
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.success, b.success) << i;
    EXPECT_EQ(a.object_routes, b.object_routes) << i;
    EXPECT_EQ(a.sim_time_s, b.sim_time_s) << i;
    EXPECT_EQ(a.slips, b.slips) << i;
    EXPECT_EQ(a.disturbances, b.disturbances) << i;
    EXPECT_EQ(a.noisy_observations, b.noisy_observations) << i;
    ASSERT_EQ(one[i].result.decisions.size(), two[i].result.decisions.size()) << i;
    for (std::size_t k = 0; k < one[i].result.decisions.size(); ++k) {
      EXPECT_EQ(one[i].result.decisions[k].outcome_text, two[i].result.decisions[k].outcome_text);
    }
    slips += a.slips;
    disturbances += a.disturbances;
    noisy += a.noisy_observations;
  }
  // the faults did happen
  EXPECT_GT(slips, 0);
  EXPECT_GT(disturbances, 0);
  EXPECT_GT(noisy, 0);
}

}  // namespace
}  // namespace ecaif::worlds
