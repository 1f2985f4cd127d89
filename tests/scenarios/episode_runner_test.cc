#include "scenarios/episode_runner.h"

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/inference.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "worlds/symbolic_world.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";

// the sent actions of an episode, as "UR5e->P7" (the paper's notation)
std::vector<std::string> SentTrace(const Scenario& s, const EpisodeResult& r) {
  std::vector<std::string> trace;
  for (const DecisionRecord& d : r.decisions) {
    if (d.sent)
      trace.push_back(s.robots[d.action.robot].name + "->" + PointLabel(s.grid, d.action.point));
  }
  return trace;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

EpisodeResult RunCase(const Scenario& s, const std::string& case_name, AgentKind kind,
                      std::uint64_t seed = 0) {
  const Case& c = FindCase(s, case_name);
  worlds::SymbolicWorld world(s);
  return RunEpisode(s, c, BuildCaseModels(s, c, kind), seed, world);
}

class EpisodeRunnerTest : public ::testing::Test {
 protected:
  Scenario scenario_ = LoadScenario(kPaper);
};

using Trace = std::vector<std::string>;

TEST_F(EpisodeRunnerTest, EcaifReproducesThePaperDeterministically) {
  const std::map<std::string, Trace> expected = {
      {"S1a", {"UR5e->P7", "UR5e->P12"}},
      {"S1b", {"UR5e->P7", "UR5e->Int", "COBOTTA->Int", "COBOTTA->P5"}},
      {"S2a", {"UR5e->P7", "UR5e->P14"}},
      {"S2b", {"UR5e->P7", "UR5e->Int", "COBOTTA->Int", "COBOTTA->P14"}},
  };
  for (const auto& [name, trace] : expected) {
    const EpisodeResult r = RunCase(scenario_, name, AgentKind::kEcaif);
    EXPECT_EQ(SentTrace(scenario_, r), trace) << name << ": " << Join(SentTrace(scenario_, r));
    EXPECT_TRUE(r.episode.success) << name;
    EXPECT_EQ(r.episode.timesteps, static_cast<int>(trace.size())) << name;
    EXPECT_EQ(r.episode.object_routes[0].back(), FindCase(scenario_, name).targets[0]) << name;
  }
}

TEST_F(EpisodeRunnerTest, EcaifSucceedsAfterTheEvents) {
  // S1c: the target moves from P12 to P5 at tau = 1, after UR5e grasped the object at P7
  const EpisodeResult s1c = RunCase(scenario_, "S1c", AgentKind::kEcaif);
  EXPECT_TRUE(s1c.episode.success);
  EXPECT_EQ(s1c.episode.final_targets[0], FindPoint(scenario_.grid, "P5"));
  EXPECT_EQ(s1c.episode.object_routes[0].back(), FindPoint(scenario_.grid, "P5"));
  EXPECT_GT(s1c.episode.timesteps, 1);
  // S2c: COBOTTA turns toward P14 at tau = 1; UR5e no longer goes to P14 itself
  const EpisodeResult s2c = RunCase(scenario_, "S2c", AgentKind::kEcaif);
  EXPECT_TRUE(s2c.episode.success);
  EXPECT_EQ(s2c.episode.object_routes[0].back(), FindPoint(scenario_.grid, "P14"));
  for (const DecisionRecord& d : s2c.decisions) {
    EXPECT_NE(d.outcome, Outcome::kBlocked) << "tau " << d.timestep;
  }
  const Trace trace = SentTrace(scenario_, s2c);
  ASSERT_FALSE(trace.empty());
  EXPECT_EQ(trace.front(), "UR5e->P7");
  EXPECT_EQ(trace.back(), "COBOTTA->P14");
}

TEST_F(EpisodeRunnerTest, BaselineSolvesOneRobotCasesAndFailsTheHandover) {
  for (const char* name : {"S1a", "S2a"}) {
    const EpisodeResult r = RunCase(scenario_, name, AgentKind::kBaseline);
    EXPECT_TRUE(r.episode.success) << name;
    EXPECT_EQ(SentTrace(scenario_, r).size(), 2u) << name;
  }
  const EpisodeResult s1b = RunCase(scenario_, "S1b", AgentKind::kBaseline);
  EXPECT_FALSE(s1b.episode.success);
  EXPECT_EQ(s1b.episode.timesteps, FindCase(scenario_, "S1b").T);
  EXPECT_EQ(s1b.episode.object_routes[0], std::vector<int>{FindPoint(scenario_.grid, "P7")});
  // S2b: UR5e holds the object and keeps trying P14, which COBOTTA's posture blocks
  const EpisodeResult s2b = RunCase(scenario_, "S2b", AgentKind::kBaseline);
  EXPECT_FALSE(s2b.episode.success);
  int blocked = 0;
  for (const DecisionRecord& d : s2b.decisions) blocked += d.sent && d.outcome == Outcome::kBlocked;
  EXPECT_GT(blocked, 0);
}

TEST_F(EpisodeRunnerTest, EveryObjectReachesItsTargetInTheTwoObjectCell) {
  const Scenario two = LoadScenario("scenarios/data/two_objects.yaml");
  for (const Case& c : two.cases) {
    const EpisodeResult r = RunCase(two, c.name, AgentKind::kEcaif);
    EXPECT_TRUE(r.episode.success) << c.name << ": " << Join(SentTrace(two, r));
    ASSERT_EQ(r.episode.object_routes.size(), 2u);
    const std::vector<int> targets = FinalTargets(c);
    for (std::size_t o = 0; o < targets.size(); ++o) {
      if (targets[o] != kNoTarget) {
        EXPECT_EQ(r.episode.object_routes[o].back(), targets[o]);
      }
    }
    EXPECT_EQ(r.episode.final_targets, targets) << c.name;
  }
  // O4: the red cube goes round the occupied Int; the blue one stays
  const EpisodeResult o4 = RunCase(two, "O4", AgentKind::kEcaif);
  EXPECT_EQ(RoutesText(two, o4.episode.object_routes), "object: P7 -> P9 -> P5; box2: Int");
  EXPECT_EQ(TargetsText(two, o4.episode.final_targets), "object: P5");
  EXPECT_EQ(ParseRoutesText(two, RoutesText(two, o4.episode.object_routes)),
            o4.episode.object_routes);
  EXPECT_THROW(ParseRoutesText(two, "ball: P7"), std::invalid_argument);
  EXPECT_THROW(ParseRoutesText(two, "object: P7 -> Q1"), std::invalid_argument);
  // one object: the plain forms
  EXPECT_EQ(RoutesText(scenario_, {{6, 2, 4}}), "P7 -> Int -> P5");
  EXPECT_EQ(TargetsText(scenario_, {4}), "P5");
  EXPECT_EQ(ParseRoutesText(scenario_, "P7 -> Int -> P5"),
            (std::vector<std::vector<int>>{{6, 2, 4}}));
}

TEST_F(EpisodeRunnerTest, DecisionsFollowAlgorithmOne) {
  const EpisodeResult r = RunCase(scenario_, "S1b", AgentKind::kEcaif);
  std::map<int, int> sent_per_timestep;
  for (const DecisionRecord& d : r.decisions) {
    EXPECT_GE(d.probability, 0.0);
    EXPECT_LE(d.probability, 1.0 + 1e-12);
    EXPECT_GE(d.latency_us, 0.0);
    sent_per_timestep[d.timestep] += d.sent;
    // sent exactly when the action moves the deciding controller
    EXPECT_EQ(d.sent, d.action.robot == d.controller && !d.action.is_stop());
    EXPECT_EQ(DecisionOutcomeName(d), d.sent ? OutcomeName(d.outcome) : "not_sent");
  }
  for (const auto& [tau, n] : sent_per_timestep) EXPECT_LE(n, 1) << "tau " << tau;
  // the handover: UR5e's model chooses COBOTTA's move, sends nothing, and COBOTTA makes it
  ASSERT_EQ(r.decisions.size(), 6u);
  EXPECT_EQ(r.decisions[2].controller, 0);
  EXPECT_EQ(ActionName(scenario_, r.decisions[2].action), "Move(COBOTTA,Int)");
  EXPECT_FALSE(r.decisions[2].sent);
  EXPECT_EQ(r.decisions[3].controller, 1);
  EXPECT_TRUE(r.decisions[3].sent);
  EXPECT_EQ(r.decisions[3].outcome, Outcome::kGrasped);
  EXPECT_EQ(r.episode.placements.size(), 2u);
}

TEST_F(EpisodeRunnerTest, ShortHorizonFailsTheHandover) {
  // scenarios/data/paper.yaml: S1b needs four moves; with policy_len 3 no policy reaches P5
  const Scenario s = LoadScenario(kPaper, {"agent.policy_len=3", "cases.S1b.T=6"});
  const EpisodeResult r = RunCase(s, "S1b", AgentKind::kEcaif);
  EXPECT_FALSE(r.episode.success);
}

TEST_F(EpisodeRunnerTest, SameSeedSameEpisode) {
  const Scenario s = LoadScenario(kPaper, {"agent.selection=stochastic"});
  const EpisodeResult a = RunCase(s, "S1b", AgentKind::kEcaif, 11);
  const EpisodeResult b = RunCase(s, "S1b", AgentKind::kEcaif, 11);
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  for (std::size_t i = 0; i < a.decisions.size(); ++i) {
    EXPECT_EQ(ActionName(s, a.decisions[i].action), ActionName(s, b.decisions[i].action));
    EXPECT_EQ(a.decisions[i].probability, b.decisions[i].probability);
  }
  EXPECT_EQ(a.episode.object_routes[0], b.episode.object_routes[0]);
}

// success rate of `n` stochastic episodes (seeds 0..n-1)
double SuccessRate(const Scenario& s, const std::string& name, AgentKind kind, int n) {
  const Case& c = FindCase(s, name);
  const CaseModels models = BuildCaseModels(s, c, kind);
  worlds::SymbolicWorld world(s);
  int ok = 0;
  for (int seed = 0; seed < n; ++seed) ok += RunEpisode(s, c, models, seed, world).episode.success;
  return static_cast<double>(ok) / n;
}

TEST_F(EpisodeRunnerTest, StochasticSelectionKeepsTheSameStory) {
  // measured over 200 seeds (docs/method.md): EC-AIF 100% in every case; baseline S1a, S2a
  // 100%, S1b 0.5%, S1c 3.5%, S2b and S2c 0%. Thresholds leave room for other seeds.
  const Scenario s = LoadScenario(kPaper, {"agent.selection=stochastic"});
  constexpr int kSeeds = 30;
  for (const char* name : {"S1a", "S1b", "S1c", "S2a", "S2b", "S2c"}) {
    EXPECT_GE(SuccessRate(s, name, AgentKind::kEcaif, kSeeds), 0.9) << name;
  }
  EXPECT_GE(SuccessRate(s, "S1a", AgentKind::kBaseline, kSeeds), 0.9);
  EXPECT_GE(SuccessRate(s, "S2a", AgentKind::kBaseline, kSeeds), 0.9);
  EXPECT_LE(SuccessRate(s, "S1b", AgentKind::kBaseline, kSeeds), 0.2);
  EXPECT_LE(SuccessRate(s, "S2b", AgentKind::kBaseline, kSeeds), 0.2);
}

}  // namespace
}  // namespace ecaif::scenarios

namespace ecaif::scenarios {
namespace {

// The symbolic world with faults a physical world has: the object lost after a number of
// applied actions (off the table: no observation, World::LostObject says so), grasps that
// close on nothing, or a judge that never counts success.
class FaultyWorld final : public World {
 public:
  explicit FaultyWorld(const Scenario& s) : inner_(s) {}
  void Reset(const Case& c, std::uint64_t seed) override {
    inner_.Reset(c, seed);
    applied = 0;
    displaced = false;
  }
  WorldObservation Observe() const override {
    WorldObservation obs = inner_.Observe();
    if (Lost()) obs.objects[0] = std::nullopt;
    obs.objects_off_centre = {displaced};
    return obs;
  }
  ActionResult Apply(const RobotAction& action) override {
    ++applied;
    if (displaced && !action.is_stop() && inner_.Observe().objects[0] == action.point) {
      displaced = false;  // picked up: centred under the hand
    }
    const WorldObservation before = inner_.Observe();
    if (grasps_fail && !action.is_stop() && before.objects[0] == action.point &&
        before.hands[static_cast<std::size_t>(action.robot)] != action.point) {
      return {Outcome::kMoved, "found nothing to grasp"};
    }
    ActionResult result = inner_.Apply(action);
    if (applied == displace_after) displaced = true;
    return result;
  }
  void SetPosture(int robot, int posture) override { inner_.SetPosture(robot, posture); }
  bool IsSuccess(const std::vector<int>& targets) const override {
    return !never_success && !Lost() && !displaced && inner_.IsSuccess(targets);
  }
  double sim_time() const override { return 0.0; }
  std::optional<std::string> LostObject() const override {
    if (!Lost()) return std::nullopt;
    return std::string("object fell off the table");
  }

  int lose_after = -1;         // applied actions after which the object is lost; -1: never
  bool grasps_fail = false;    // every grasp at the object's point closes on nothing
  bool never_success = false;  // the judge never counts success
  int displace_after = -1;     // applied actions after which the object lies off-centre, until
                               // it is picked up again; -1: never
  bool displaced = false;
  int applied = 0;

 private:
  bool Lost() const { return lose_after >= 0 && applied >= lose_after; }
  worlds::SymbolicWorld inner_;
};

EpisodeResult RunFaulty(const Scenario& s, const std::string& case_name, FaultyWorld& world) {
  const Case& c = FindCase(s, case_name);
  return RunEpisode(s, c, BuildCaseModels(s, c, AgentKind::kEcaif), 0, world);
}

TEST(FailureCauseTest, ASuccessHasNoCause) {
  const Scenario s = LoadScenario(kPaper);
  FaultyWorld world(s);
  const EpisodeResult r = RunFaulty(s, "S1b", world);
  EXPECT_TRUE(r.episode.success);
  EXPECT_EQ(r.episode.failure_cause, FailureCause::kNone);
  EXPECT_STREQ(FailureCauseName(r.episode.failure_cause), "none");
}

TEST(FailureCauseTest, ALostObjectEndsTheEpisodeAtOnceInsteadOfIdling) {
  // the carry of S1b's first handover step drops the object off the table: before, a missing
  // observation let EC-AIF believe its prediction (the object at Int, then the target) and idle
  // until T; now the episode ends after that timestep
  const Scenario s = LoadScenario(kPaper);
  FaultyWorld world(s);
  world.lose_after = 2;  // after Move(UR5e,P7) and Move(UR5e,Int)
  const EpisodeResult r = RunFaulty(s, "S1b", world);
  EXPECT_FALSE(r.episode.success);
  EXPECT_EQ(r.episode.failure_cause, FailureCause::kObjectLost);
  EXPECT_EQ(r.episode.failure_detail, "object fell off the table");
  EXPECT_EQ(r.episode.timesteps, 2);
  EXPECT_EQ(world.applied, 2);
  int sent = 0;
  for (const DecisionRecord& d : r.decisions) sent += d.sent ? 1 : 0;
  EXPECT_EQ(sent, 2);
}

TEST(FailureCauseTest, AnObjectLostBeforeAnyActionEndsTheEpisodeAtTimestepZero) {
  const Scenario s = LoadScenario(kPaper);
  FaultyWorld world(s);
  world.lose_after = 0;
  const EpisodeResult r = RunFaulty(s, "S1a", world);
  EXPECT_EQ(r.episode.failure_cause, FailureCause::kObjectLost);
  EXPECT_EQ(r.episode.timesteps, 0);
  EXPECT_TRUE(r.decisions.empty());
}

TEST(FailureCauseTest, GraspsThatFindNothingAreNamed) {
  const Scenario s = LoadScenario(kPaper);
  FaultyWorld world(s);
  world.grasps_fail = true;
  const EpisodeResult r = RunFaulty(s, "S1a", world);
  EXPECT_FALSE(r.episode.success);
  EXPECT_EQ(r.episode.timesteps, FindCase(s, "S1a").T);
  EXPECT_EQ(r.episode.failure_cause, FailureCause::kGraspFailedRepeatedly);
}

TEST(FailureCauseTest, ASuccessTheJudgeDoesNotCountIsAFalseSuccess) {
  // the agents' observation shows the object at its target; the world does not count it (a
  // physical world's object outside success_tolerance): T runs out and the cause says so
  const Scenario s = LoadScenario(kPaper);
  FaultyWorld world(s);
  world.never_success = true;
  const EpisodeResult r = RunFaulty(s, "S1a", world);
  EXPECT_FALSE(r.episode.success);
  EXPECT_EQ(r.episode.failure_cause, FailureCause::kFalseSuccess);
}

TEST(DisplacedObjectTest, AnObjectLeftOffCentreAtItsTargetIsPickedUpAndPlacedAgain) {
  // S1a's place at P12 leaves the object off-centre there (a slip late in the carry): with the
  // displaced-object values the agents see that it is not placed, and re-place it; without
  // them they see it at its target and idle (a false success)
  Scenario s = LoadScenario(kPaper, {"agent.displaced_objects=true"});
  FaultyWorld world(s);
  world.displace_after = 2;
  const EpisodeResult r = RunFaulty(s, "S1a", world);
  EXPECT_TRUE(r.episode.success) << Join(SentTrace(s, r));
  // the models expect a displacement with agent.displacement_probability, so the observation
  // is believed at once: the agent picks the object up and places it again
  EXPECT_EQ(SentTrace(s, r), (Trace{"UR5e->P7", "UR5e->P12", "UR5e->P12", "UR5e->P12"}));
  // with a displacement the models do not expect (neither at rest nor as a drop during the
  // carry), the observation contradicts a prior held with certainty: the first posterior after
  // it spreads and that timestep's move finds nothing, then the same repair follows
  Scenario unexpected = s;
  unexpected.agent.displacement_probability = 0.0;
  unexpected.agent.drop_probability = 0.0;
  FaultyWorld surprised(unexpected);
  surprised.displace_after = 2;
  const EpisodeResult late = RunFaulty(unexpected, "S1a", surprised);
  EXPECT_TRUE(late.episode.success);
  EXPECT_EQ(SentTrace(unexpected, late),
            (Trace{"UR5e->P7", "UR5e->P12", "UR5e->P1", "UR5e->P12", "UR5e->P12"}));

  s.agent.displaced_objects = DisplacedObjects::kOff;
  FaultyWorld blind(s);
  blind.displace_after = 2;
  const EpisodeResult idle = RunFaulty(s, "S1a", blind);
  EXPECT_FALSE(idle.episode.success);
  EXPECT_EQ(idle.episode.failure_cause, FailureCause::kFalseSuccess);
}

TEST(DisplacedObjectTest, TheModelsGetAnOffCentreValuePerPoint) {
  const Scenario off = LoadScenario(kPaper);
  const Scenario on = LoadScenario(kPaper, {"agent.displaced_objects=true"});
  const Case& c = FindCase(off, "S1b");
  EXPECT_EQ(BuildEcaifModel(off, c, 0).model.num_states[0], 15 * 15 * 15);
  EXPECT_EQ(BuildEcaifModel(on, c, 0).model.num_states[0], 15 * 15 * 30);
  // the baseline: its 11 reach points, outside, and an off-centre value per reach point
  EXPECT_EQ(BuildBaselineModel(on, c, 0).model.num_states[0], 11 * 23);
  // the preference stays on the centred target only
  const ControllerModel cm = BuildEcaifModel(on, c, 0);
  const Eigen::VectorXd& C = cm.model.C[static_cast<std::size_t>(cm.object_modalities[0])];
  EXPECT_EQ(C.sum(), on.agent.c_value);
  // an off-centre observation maps to its value
  WorldObservation obs{{1, 3}, {4}, {0, 0}, {true}};
  const core::Observation o = ToModelObservation(cm, obs);
  EXPECT_EQ(o[2], 15 + 4);
}

TEST(DisplacedObjectTest, BothControllersBelieveACarryThatDroppedTheObjectElsewhere) {
  // S2b seed 58 with 10 % slips: UR5e's carry from P7 to Int loses the cube, which comes to rest
  // off-centre near P8, and UR5e returns to rest at UO. A model that holds "a carry always
  // arrives" with certainty weighs that observation against its prediction evenly, so the two
  // controllers can settle on different states and send nothing; a model that expects a drop
  // (agent.drop_probability) believes the observation, in both controllers
  const auto dropped_belief = [](const Scenario& s, int controller) {
    const Case& c = FindCase(s, "S2b");
    const ControllerModel cm = BuildEcaifModel(s, c, controller);
    const int ur5e = FindRobot(s, "UR5e"), p7 = FindPoint(s.grid, "P7"),
              p8 = FindPoint(s.grid, "P8"), in = FindPoint(s.grid, "Int");
    DiscreteState holding = InitialState(s, c);
    holding.hands[static_cast<std::size_t>(ur5e)] = p7;  // grasped at P7
    DiscreteState dropped = InitialState(s, c);
    dropped.objects[0] = OffCentre(p8);
    const auto carry =
        std::find_if(cm.controls.begin(), cm.controls.end(),
                     [&](const RobotAction& a) { return a.robot == ur5e && a.point == in; }) -
        cm.controls.begin();
    core::Belief prior = {Eigen::VectorXd::Zero(cm.model.num_states[0])};
    prior[0](JointIndex(cm, holding)) = 1.0;
    const core::Belief predicted = core::PredictStates(cm.model, prior, {static_cast<int>(carry)});
    WorldObservation seen;
    seen.hands = {s.robots[0].home, s.robots[1].home};
    seen.objects = {p8};
    seen.postures = c.postures;
    seen.objects_off_centre = {true};
    const core::Belief posterior =
        core::InferStates(cm.model, ToModelObservation(cm, seen), predicted);
    return posterior[0](JointIndex(cm, dropped));
  };
  const Scenario slips = LoadScenario(kPaper, {"faults.grasp_slip.probability=0.1"});
  Scenario certain = slips;
  certain.agent.drop_probability = 0.0;
  for (int controller : {0, 1}) {
    EXPECT_GT(dropped_belief(slips, controller), 0.999) << controller;
    EXPECT_LT(dropped_belief(certain, controller), 0.6) << controller;
  }
}

TEST(DisplacedObjectTest, AutoGivesTheValuesExactlyWhenTheFaultsCanDisplaceAnObject) {
  // the number of joint states of S1b's EC-AIF model under `overrides`
  const auto states = [](const std::vector<std::string>& overrides) {
    const Scenario s = LoadScenario(kPaper, overrides);
    return BuildEcaifModel(s, FindCase(s, "S1b"), 0).model.num_states[0];
  };
  const int plain = 15 * 15 * 15;
  const int displaced = 15 * 15 * 30;
  EXPECT_EQ(states({}), plain);  // fault-free: the paper's models
  EXPECT_EQ(states({"faults.grasp_slip.probability=0.1"}), displaced);
  EXPECT_EQ(states({"faults.disturbance.probability=0.2", "faults.disturbance.object_push=0.03"}),
            displaced);
  // faults that move no object leave the models as they are
  EXPECT_EQ(states({"faults.disturbance.probability=0.2", "faults.disturbance.robot=COBOTTA",
                    "faults.disturbance.joint_offset=0.1"}),
            plain);
  EXPECT_EQ(states({"faults.observation_noise=0.05", "faults.dropped_observations=0.05"}), plain);
  EXPECT_EQ(states({"faults.disturbance.object_push=0.03"}), plain);  // probability 0: off
  // the file's choice wins over auto either way
  EXPECT_EQ(states({"faults.grasp_slip.probability=0.1", "agent.displaced_objects=false"}), plain);
  EXPECT_EQ(states({"agent.displaced_objects=true"}), displaced);
}

TEST(FailureCauseTest, TheBaselineThatCannotReachTheTargetTimesOut) {
  const Scenario s = LoadScenario(kPaper);
  const EpisodeResult r = RunCase(s, "S1b", AgentKind::kBaseline);
  EXPECT_FALSE(r.episode.success);
  EXPECT_EQ(r.episode.failure_cause, FailureCause::kTimeout);
}

TEST(HomePointTest, AnObjectOnAHomePointIsCarriedAwayByTheRobotResting) {
  // the object starts on UR5e's home point UO: the resting UR5e holds it by the rules, so its
  // first move carries it (before, no action of the model moved it, and every agent idled)
  const Scenario s = LoadScenario(kPaper, {"objects.object.start=UO"});
  for (const Case& c : s.cases) {
    if (c.name != "S1a" && c.name != "S1b") continue;
    const EpisodeResult r = RunCase(s, c.name, AgentKind::kEcaif);
    EXPECT_TRUE(r.episode.success) << c.name << ": " << Join(SentTrace(s, r));
    EXPECT_EQ(r.episode.object_routes[0].front(), FindPoint(s.grid, "UO")) << c.name;
    const EpisodeResult optimal = RunCase(s, c.name, AgentKind::kOptimal);
    EXPECT_EQ(SentTrace(s, r), SentTrace(s, optimal)) << c.name;
  }
}

}  // namespace
}  // namespace ecaif::scenarios
