#include "scenarios/model_builder.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/agent.h"
#include "core/generative_model.h"
#include "io/model_file.h"
#include "scenarios/rules.h"
#include "scenarios/scenario.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";
constexpr char kEcaifFixture[] = "tests/testdata/pymdp/world_ecaif_P5_L1.json";
constexpr char kBaselineFixture[] = "tests/testdata/pymdp/world_baseline_ur5e_P12_L2.json";
constexpr double kTolerance = 1e-9;

// largest absolute entry difference of two sparse matrices of equal shape (column-major: the
// outer index is the column), over the columns for which `compared` holds (all when empty)
double MaxDifference(const core::SparseMatrix& a, const core::SparseMatrix& b,
                     const std::function<bool(int)>& compared = {}) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  const core::SparseMatrix d = a - b;
  double worst = 0.0;
  for (int k = 0; k < d.outerSize(); ++k) {
    if (compared && !compared(k)) continue;
    for (core::SparseMatrix::InnerIterator it(d, k); it; ++it)
      worst = std::max(worst, std::abs(it.value()));
  }
  return worst;
}

// The fixtures' world strands an object on a home point: a hand resting at its home never holds,
// so (UO, CO, UO) is a fixed point of every action. This project's rules let the resting robot
// carry it (docs/semantics.md, "Holding"), so B differs from the fixture's exactly in the columns
// of the states with an object on the home point of the robot resting there; every other column
// must equal the fixture's. `home_held(k)` says whether column k is such a state.
void ExpectSameModel(const core::GenerativeModel& built, const core::GenerativeModel& fixture,
                     const std::function<bool(int)>& home_held) {
  ASSERT_EQ(built.num_states, fixture.num_states);
  ASSERT_EQ(built.num_obs, fixture.num_obs);
  ASSERT_EQ(built.A.size(), fixture.A.size());
  for (std::size_t m = 0; m < built.A.size(); ++m) {
    EXPECT_EQ(MaxDifference(built.A[m], fixture.A[m]), 0.0) << "A[" << m << "]";
  }
  ASSERT_EQ(built.B.size(), 1u);
  ASSERT_EQ(built.B[0].size(), fixture.B[0].size());
  const auto other_states = [&](int k) { return !home_held(k); };
  int differing_actions = 0;
  for (std::size_t u = 0; u < built.B[0].size(); ++u) {
    EXPECT_EQ(MaxDifference(built.B[0][u], fixture.B[0][u], other_states), 0.0)
        << "B[0][" << u << "] " << built.control_names[0][u];
    if (MaxDifference(built.B[0][u], fixture.B[0][u]) > 0.0) ++differing_actions;
  }
  // the home-held columns do differ (the resting robot's moves carry the object away)
  EXPECT_GT(differing_actions, 0);
  ASSERT_EQ(built.C.size(), fixture.C.size());
  for (std::size_t m = 0; m < built.C.size(); ++m) {
    EXPECT_EQ((built.C[m] - fixture.C[m]).cwiseAbs().maxCoeff(), 0.0) << "C[" << m << "]";
  }
  EXPECT_LE((built.D[0] - fixture.D[0]).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(built.E.size(), 0);
  EXPECT_NO_THROW(core::ValidateModel(built));
}

// `built` with the columns k for which `taken(k)` holds replaced by `fixture`'s
core::SparseMatrix WithColumnsOf(const core::SparseMatrix& built, const core::SparseMatrix& fixture,
                                 const std::function<bool(int)>& taken) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < built.outerSize(); ++k) {
    const core::SparseMatrix& from = taken(k) ? fixture : built;
    for (core::SparseMatrix::InnerIterator it(from, k); it; ++it) {
      entries.emplace_back(static_cast<int>(it.row()), k, it.value());
    }
  }
  core::SparseMatrix m(built.rows(), built.cols());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// the built model with the fixture's B in the home-held columns: the fixture's world
ControllerModel InFixtureWorld(ControllerModel cm, const io::ModelFile& file,
                               const std::function<bool(int)>& home_held) {
  for (std::size_t u = 0; u < cm.model.B[0].size(); ++u) {
    cm.model.B[0][u] = WithColumnsOf(cm.model.B[0][u], file.model.B[0][u], home_held);
  }
  return cm;
}

// the home-held states of the S1b EC-AIF model and the S1a UR5e baseline model (see
// ExpectSameModel for the layouts)
bool EcaifHomeHeld(int k) {
  const int ur5e = k / 225, cobotta = k / 15 % 15, object = k % 15;
  return (ur5e == 1 && object == 1) || (cobotta == 3 && object == 3);
}
bool BaselineHomeHeld(int k) { return k / 12 == 1 && k % 12 == 1; }

// runs the fixture's steps on the built model and compares every number pymdp computed
void ExpectSameDecisions(const ControllerModel& cm, const io::ModelFile& file,
                         core::PlannerKind planner) {
  core::AgentOptions options = file.options;
  options.planner.kind = planner;
  core::AgentBeliefs beliefs;
  core::Rng rng(0);
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    const io::ModelFileStep& step = file.steps[k];
    const core::Decision d = core::Decide(cm.model, options, beliefs, step.obs, rng);
    ASSERT_TRUE(step.qs && step.G && step.q_pi && step.action);
    EXPECT_LE((d.qs[0] - (*step.qs)[0]).cwiseAbs().maxCoeff(), kTolerance) << "step " << k;
    ASSERT_EQ(d.policies.G.size(), step.G->size());
    EXPECT_LE((d.policies.G - *step.G).cwiseAbs().maxCoeff(), kTolerance) << "step " << k;
    EXPECT_LE((d.policies.q_pi - *step.q_pi).cwiseAbs().maxCoeff(), kTolerance) << "step " << k;
    EXPECT_EQ(d.action, *step.action) << "step " << k;
    // the fixture's names ("UR5e->P7") and the builder's ("Move(UR5e,P7)") name the same action
    const RobotAction& a = cm.controls[static_cast<std::size_t>(d.action[0])];
    EXPECT_NE(step.action_name.find(a.is_stop() ? "Stop(" : "->"), std::string::npos);
    beliefs = core::Remember(d, d.action);
  }
}

class ModelBuilderTest : public ::testing::Test {
 protected:
  Scenario scenario_ = LoadScenario(kPaper);
};

TEST_F(ModelBuilderTest, EcaifModelEqualsThePymdpFixture) {
  const io::ModelFile file = io::LoadModelFile(kEcaifFixture);
  // the fixture: target P5, each robot with one posture during the case: S1b
  const Case& c = FindCase(scenario_, "S1b");
  const ControllerModel cm = BuildEcaifModel(scenario_, c, 0);
  // joint index = UR5e's hand x 225 + COBOTTA's hand x 15 + the object (UO = 1, CO = 3)
  ExpectSameModel(cm.model, file.model, EcaifHomeHeld);
  // the stranded state of the fixture is left by UR5e's carry: (UO, CO, UO) -> (UO, CO, P7)
  const int ur5e_p7 = 4;  // control index of Move(UR5e,P7)
  ASSERT_EQ(cm.model.control_names[0][ur5e_p7], "Move(UR5e,P7)");
  const int stranded = 1 * 225 + 3 * 15 + 1, carried = 1 * 225 + 3 * 15 + 6;
  EXPECT_EQ(file.model.B[0][ur5e_p7].coeff(stranded, stranded), 1.0);
  EXPECT_EQ(cm.model.B[0][ur5e_p7].coeff(carried, stranded), 1.0);
  // its first observation is the case's initial state
  WorldObservation obs;
  const DiscreteState initial = InitialState(scenario_, c);
  for (int h : initial.hands) obs.hands.push_back(h);
  for (int o : initial.objects) obs.objects.push_back(o);
  obs.postures = initial.postures;
  EXPECT_EQ(ToModelObservation(cm, obs), file.steps[0].obs);
  EXPECT_EQ(JointIndex(cm, initial), 1 * 225 + 3 * 15 + 6);
}

TEST_F(ModelBuilderTest, BaselineModelEqualsThePymdpFixture) {
  const io::ModelFile file = io::LoadModelFile(kBaselineFixture);
  const ControllerModel cm = BuildBaselineModel(scenario_, FindCase(scenario_, "S1a"), 0);
  // joint index = UR5e's hand (its 11 reach points) x 12 + the object (its reach, or outside);
  // UO is the second point of the reach
  ExpectSameModel(cm.model, file.model, BaselineHomeHeld);
}

TEST_F(ModelBuilderTest, EcaifDecisionsEqualPymdp) {
  const io::ModelFile file = io::LoadModelFile(kEcaifFixture);
  const ControllerModel cm = InFixtureWorld(
      BuildEcaifModel(scenario_, FindCase(scenario_, "S1b"), 1), file, EcaifHomeHeld);
  ExpectSameDecisions(cm, file, core::PlannerKind::kTree);
  ExpectSameDecisions(cm, file, core::PlannerKind::kEnumerate);
}

TEST_F(ModelBuilderTest, BaselineDecisionsEqualPymdp) {
  const io::ModelFile file = io::LoadModelFile(kBaselineFixture);
  // in the fixture's world every number is pymdp's; in this project's (a carry from home is
  // possible, so the policies that set the object down at UO score differently) the actions
  // are still pymdp's
  const ControllerModel built = BuildBaselineModel(scenario_, FindCase(scenario_, "S1a"), 0);
  const ControllerModel cm = InFixtureWorld(built, file, BaselineHomeHeld);
  ExpectSameDecisions(cm, file, core::PlannerKind::kTree);
  ExpectSameDecisions(cm, file, core::PlannerKind::kEnumerate);
  core::AgentBeliefs beliefs;
  core::Rng rng(0);
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    const core::Decision d =
        core::Decide(built.model, file.options, beliefs, file.steps[k].obs, rng);
    EXPECT_EQ(d.action, *file.steps[k].action) << "step " << k;
    beliefs = core::Remember(d, d.action);
  }
}

TEST_F(ModelBuilderTest, ControlsFollowReachOrderThenStop) {
  const ControllerModel cm = BuildEcaifModel(scenario_, FindCase(scenario_, "S1a"), 0);
  ASSERT_EQ(cm.controls.size(), 20u);
  EXPECT_EQ(cm.model.control_names[0][0], "Move(UR5e,P1)");
  EXPECT_EQ(cm.model.control_names[0][2], "Move(UR5e,Int)");
  EXPECT_EQ(cm.model.control_names[0][11], "Stop(UR5e)");
  EXPECT_EQ(cm.model.control_names[0][12], "Move(COBOTTA,Int)");
  EXPECT_EQ(cm.model.control_names[0][19], "Stop(COBOTTA)");
}

TEST_F(ModelBuilderTest, PostureBecomesObservedStateOnlyWhenItCanChange) {
  // S2b: COBOTTA rests toward P14 all episode: no posture component, but the keep-out is in B
  const ControllerModel s2b = BuildEcaifModel(scenario_, FindCase(scenario_, "S2b"), 0);
  EXPECT_EQ(s2b.model.num_states[0], 3375);
  const int ur5e_p14 = 10;  // control index of Move(UR5e,P14)
  ASSERT_EQ(s2b.model.control_names[0][ur5e_p14], "Move(UR5e,P14)");
  const int holding_at_p7 = 6 * 225 + 3 * 15 + 6;  // UR5e holds the object at P7
  EXPECT_EQ(s2b.model.B[0][ur5e_p14].coeff(holding_at_p7, holding_at_p7), 1.0);  // blocked
  const ControllerModel s2a = BuildEcaifModel(scenario_, FindCase(scenario_, "S2a"), 0);
  EXPECT_EQ(s2a.model.B[0][ur5e_p14].coeff(1 * 225 + 3 * 15 + 13, holding_at_p7), 1.0);  // placed
  // S2c: COBOTTA turns during the episode: the posture is observed state and a 4th modality
  const ControllerModel s2c = BuildEcaifModel(scenario_, FindCase(scenario_, "S2c"), 0);
  EXPECT_EQ(s2c.model.num_states[0], 6750);
  ASSERT_EQ(s2c.model.num_obs, (std::vector<int>{15, 15, 15, 2}));
  EXPECT_NO_THROW(core::ValidateModel(s2c.model));
  const int away = 2 * holding_at_p7, toward = 2 * holding_at_p7 + 1;
  EXPECT_EQ(s2c.model.B[0][ur5e_p14].coeff(2 * (1 * 225 + 3 * 15 + 13), away), 1.0);
  EXPECT_EQ(s2c.model.B[0][ur5e_p14].coeff(toward, toward), 1.0);
  EXPECT_EQ(s2c.model.A[3].coeff(1, toward), 1.0);
}

TEST_F(ModelBuilderTest, NoiseAndPreferenceFollowTheSettings) {
  Scenario noisy = LoadScenario(kPaper, {"agent.a_noise=0.1", "agent.c_value=2.5"});
  const ControllerModel cm = BuildEcaifModel(noisy, FindCase(noisy, "S1a"), 0);
  EXPECT_NO_THROW(core::ValidateModel(cm.model));
  EXPECT_NEAR(cm.model.A[2].coeff(6, 6), 0.9, 1e-15);
  EXPECT_NEAR(cm.model.A[2].coeff(7, 6), 0.1 / 14, 1e-15);
  EXPECT_EQ(cm.model.C[2](FindPoint(noisy.grid, "P12")), 2.5);
  EXPECT_EQ(cm.model.C[2].sum(), 2.5);
  // the baseline's preference is flat when the target is outside its reach
  ControllerModel baseline = BuildBaselineModel(noisy, FindCase(noisy, "S1b"), 0);
  EXPECT_EQ(baseline.model.C[1].cwiseAbs().sum(), 0.0);
  SetTargets(noisy, {FindPoint(noisy.grid, "P12")}, &baseline);
  EXPECT_EQ(baseline.model.C[1](8), 2.5);  // P12 is UR5e's 9th reachable point
  const ControllerModel cobotta = BuildBaselineModel(noisy, FindCase(noisy, "S1b"), 1);
  EXPECT_EQ(cobotta.model.num_states[0], 7 * 8);
  EXPECT_EQ(cobotta.model.C[1](2), 2.5);  // P5 is COBOTTA's 3rd reachable point
}

TEST_F(ModelBuilderTest, EachObjectsModalityCarriesItsOwnTarget) {
  const Scenario two = LoadScenario("scenarios/data/two_objects.yaml");
  const auto at = [&](const char* name) { return FindPoint(two.grid, name); };
  // EC-AIF: hands, then one modality per object
  ControllerModel cm = BuildEcaifModel(two, FindCase(two, "O1"), 0);
  EXPECT_EQ(cm.object_modalities, (std::vector<int>{2, 3}));
  EXPECT_EQ(cm.model.num_states[0], 15 * 15 * 15 * 15);
  EXPECT_EQ(cm.model.C[2](at("P13")), 1.0);
  EXPECT_EQ(cm.model.C[3](at("P5")), 1.0);
  EXPECT_EQ(cm.model.C[2].sum() + cm.model.C[3].sum(), 2.0);
  EXPECT_EQ(cm.model.C[0].cwiseAbs().sum() + cm.model.C[1].cwiseAbs().sum(), 0.0);
  // an object without a target gets a flat preference
  SetTargets(two, {kNoTarget, at("P12")}, &cm);
  EXPECT_EQ(cm.model.C[2].cwiseAbs().sum(), 0.0);
  EXPECT_EQ(cm.model.C[3](at("P12")), 1.0);
  EXPECT_THROW(SetTargets(two, {at("P12")}, &cm), std::invalid_argument);
  // the baseline: its hand, then each object over its reach plus "outside"
  const ControllerModel ur5e = BuildBaselineModel(two, FindCase(two, "O1"), 0);
  EXPECT_EQ(ur5e.object_modalities, (std::vector<int>{1, 2}));
  EXPECT_EQ(ur5e.model.C[1].sum(), 1.0);            // P13 is in UR5e's reach
  EXPECT_EQ(ur5e.model.C[2].cwiseAbs().sum(), 0.0);  // P5 is not
}

TEST_F(ModelBuilderTest, BaselineSeesPointsOutsideItsReachAsOutside) {
  const ControllerModel cm = BuildBaselineModel(scenario_, FindCase(scenario_, "S1b"), 1);
  WorldObservation obs{{1, 3}, {6}, {0, 0}, {}};  // object at P7, outside COBOTTA's reach
  EXPECT_EQ(ToModelObservation(cm, obs), (core::Observation{1, 7}));
  obs.objects[0] = std::nullopt;
  EXPECT_EQ(ToModelObservation(cm, obs), (core::Observation{1, core::kMissingObservation}));
}

}  // namespace
}  // namespace ecaif::scenarios
