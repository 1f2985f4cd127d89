// Sophisticated inference (core/sophisticated.h): pymdp.legacy 1.0.2's fixtures reproduced step
// by step by the reference and the fast search, the two searches against each other on seeded
// random models and on the paper's world model, and the refusals.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "core/agent.h"
#include "core/component_layout.h"
#include "core/planners/sophisticated_common.h"
#include "core/sophisticated.h"
#include "io/model_file.h"
#include "tests/core/expect_near.h"

namespace ecaif::core {
namespace {

using test::ExpectNear;
using test::kTolerance;

// (fixture name, reference search)
class SophisticatedFixtureTest : public testing::TestWithParam<std::tuple<std::string, bool>> {};

TEST_P(SophisticatedFixtureTest, ReproducesPymdpLegacyStepByStep) {
  const auto& [name, reference] = GetParam();
  const io::ModelFile file = io::LoadModelFile("tests/testdata/" + name + ".json");
  AgentOptions options = file.options;
  ASSERT_EQ(options.planner.kind, PlannerKind::kSophisticatedPymdp);
  // the inductive files hold a goal prior, the legacy ones none
  EXPECT_EQ(options.planner.si.inductive.empty(), name.rfind("inductive/", 0) != 0);
  options.planner.si.reference = reference;

  Rng rng(0);
  AgentBeliefs beliefs;
  ASSERT_FALSE(file.steps.empty());
  std::size_t searched = 0;
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const io::ModelFileStep& step = file.steps[k];
    const Decision decision = Decide(file.model, options, beliefs, step.obs, rng);
    ExpectNear(decision.qs, *step.qs, "qs");
    ExpectNear(decision.policies.G, *step.G, "G");
    ExpectNear(decision.policies.q_pi, *step.q_pi, "q_pi");
    ExpectNear(decision.policies.action_marginals, *step.action_marginals, "action_marginals");
    ExpectNear(decision.action_probabilities, *step.action_probabilities, "action_probabilities");
    EXPECT_EQ(decision.action, *step.action);
    searched += decision.policies.nodes_evaluated;
    beliefs = Remember(decision, *step.action);
  }
  // the files search below their roots
  EXPECT_GT(searched, file.steps.size());
}

// pymdp/: made by pymdp.legacy 1.0.2; inductive/: inductive planning, made by
// tests/testdata/inductive/make_fixtures.py from pymdp.legacy's definitions (no pymdp run)
INSTANTIATE_TEST_SUITE_P(PymdpLegacy, SophisticatedFixtureTest,
                         testing::Combine(testing::Values("pymdp/si_random_2f_H2",
                                                          "pymdp/si_tmaze_H3",
                                                          "inductive/si_inductive_chain_H3",
                                                          "inductive/si_inductive_chain_H2_depth3"),
                                          testing::Bool()),
                         [](const testing::TestParamInfo<SophisticatedFixtureTest::ParamType>& i) {
                           std::string name = std::get<0>(i.param);
                           name = name.substr(name.find('/') + 1);
                           return name + (std::get<1>(i.param) ? "_reference" : "_fast");
                         });

// Returns a random column-stochastic matrix; with `deterministic`, each column is one-hot.
Eigen::MatrixXd RandomStochastic(int rows, int cols, bool deterministic, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.01, 1.0);
  std::uniform_int_distribution<int> pick(0, rows - 1);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
  for (int c = 0; c < cols; ++c) {
    if (deterministic) {
      m(pick(rng), c) = 1.0;
    } else {
      for (int r = 0; r < rows; ++r) m(r, c) = uniform(rng);
      m.col(c) /= m.col(c).sum();
    }
  }
  return m;
}

// The shape of a random model. With `components`, modality m reads only component m of the
// joint state (components multiply to the joint size) and the model gets its layout.
struct Shape {
  std::vector<int> num_states, num_obs, num_controls;
  bool deterministic_b = false;
  std::vector<int> components;
};

// Returns a random model of `shape` with C drawn from N(0, 2^2).
GenerativeModel RandomModel(const Shape& shape, std::mt19937_64& rng) {
  GenerativeModel model;
  model.num_states = shape.num_states;
  model.num_obs = shape.num_obs;
  const int joint = static_cast<int>(NumJointStates(shape.num_states));
  std::normal_distribution<double> normal(0.0, 2.0);
  for (std::size_t m = 0; m < shape.num_obs.size(); ++m) {
    const int o = shape.num_obs[m];
    if (shape.components.empty()) {
      model.A.push_back(ToSparse(RandomStochastic(o, joint, false, rng)));
    } else {
      // column s is the column of its component value k_m(s)
      const Eigen::MatrixXd a = RandomStochastic(o, shape.components[m], false, rng);
      int stride = 1;
      for (std::size_t j = m + 1; j < shape.components.size(); ++j) stride *= shape.components[j];
      Eigen::MatrixXd full(o, joint);
      for (int s = 0; s < joint; ++s) full.col(s) = a.col((s / stride) % shape.components[m]);
      model.A.push_back(ToSparse(full));
    }
    Eigen::VectorXd c(o);
    for (int i = 0; i < o; ++i) c[i] = normal(rng);
    model.C.push_back(c);
  }
  for (std::size_t f = 0; f < shape.num_states.size(); ++f) {
    std::vector<SparseMatrix> b;
    b.reserve(static_cast<std::size_t>(shape.num_controls[f]));
    for (int u = 0; u < shape.num_controls[f]; ++u) {
      b.push_back(ToSparse(
          RandomStochastic(shape.num_states[f], shape.num_states[f], shape.deterministic_b, rng)));
    }
    model.B.push_back(std::move(b));
    model.D.push_back(RandomStochastic(shape.num_states[f], 1, false, rng).col(0));
  }
  ValidateModel(model);
  if (!shape.components.empty()) model.layout = MakeComponentLayout(model, shape.components);
  return model;
}

// Returns a random belief over the factors of `model`, sharpened so that the search branches.
Belief RandomBelief(const GenerativeModel& model, std::mt19937_64& rng) {
  Belief qs;
  for (int n : model.num_states) {
    Eigen::VectorXd q = RandomStochastic(n, 1, false, rng).col(0).array().pow(3.0).matrix();
    qs.push_back(q / q.sum());
  }
  return qs;
}

// (kind, horizon)
class FastVersusReferenceTest : public testing::TestWithParam<std::tuple<PlannerKind, int>> {};

TEST_P(FastVersusReferenceTest, SameGAndPosteriorOnRandomModels) {
  const auto& [kind, horizon] = GetParam();
  const std::vector<Shape> shapes = {
      {{4}, {3}, {3}, false, {}},
      {{6}, {3, 2}, {4}, true, {3, 2}},
      {{3, 2}, {3, 3}, {3, 2}, false, {}},
      {{3, 2}, {3, 2}, {2, 2}, false, {3, 2}},
      {{2, 3, 2}, {2, 3, 2}, {2, 1, 2}, true, {}},
  };
  std::mt19937_64 rng(77 + static_cast<unsigned>(horizon) * 5 + static_cast<unsigned>(kind));
  std::size_t searched = 0;
  for (std::size_t c = 0; c < shapes.size(); ++c) {
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE("shape " + std::to_string(c) + ", trial " + std::to_string(trial));
      const GenerativeModel model = RandomModel(shapes[c], rng);
      const Belief qs = RandomBelief(model, rng);
      PlannerOptions options;
      options.kind = kind;
      options.si.horizon = horizon;
      // looser thresholds in later trials, so that more of the tree is searched
      options.si.policy_prune_threshold = trial == 0 ? 1.0 / 16.0 : 0.01 * trial;
      options.si.state_prune_threshold = trial == 0 ? 1.0 / 16.0 : 0.02 * trial;
      options.si.window = trial == 2 ? std::numeric_limits<double>::infinity() : 16.0;
      options.gamma = 4.0;
      // the in-depth search cuts its nodes' beliefs in later trials (pymdp's search ignores it)
      options.prune_mass = 0.02 * trial;
      if (trial == 1) {
        // inductive planning toward a random goal state of every factor
        Belief goal;
        for (int size : model.num_states) {
          goal.push_back(Eigen::VectorXd::Zero(size));
          goal.back()[static_cast<Eigen::Index>(rng() % static_cast<unsigned>(size))] = 1.0;
        }
        options.si.inductive = BackwardsInduction(model, goal, 1.0 / 16.0, 4);
      }
      const PolicyPosterior fast = InferPoliciesSophisticated(model, qs, options);
      options.si.reference = true;
      const PolicyPosterior reference = InferPoliciesSophisticated(model, qs, options);
      ExpectNear(fast.G, reference.G, "G");
      ExpectNear(fast.q_pi, reference.q_pi, "q_pi");
      ExpectNear(fast.utility, reference.utility, "utility");
      ExpectNear(fast.info_gain, reference.info_gain, "info_gain");
      ExpectNear(fast.action_marginals, reference.action_marginals, "action_marginals");
      EXPECT_LE(fast.nodes_evaluated, reference.nodes_evaluated);
      EXPECT_NEAR(fast.q_pi.sum(), 1.0, 1e-12);
      searched += reference.nodes_evaluated;
    }
  }
  // the cases search below the root
  if (horizon > 1) {
    EXPECT_GT(searched, shapes.size() * 3);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Random, FastVersusReferenceTest,
    testing::Combine(testing::Values(PlannerKind::kSophisticatedPymdp, PlannerKind::kSophisticated),
                     testing::Values(1, 2, 3)),
    [](const testing::TestParamInfo<FastVersusReferenceTest::ParamType>& info) {
      return PlannerName(std::get<0>(info.param)) + "_H" + std::to_string(std::get<1>(info.param));
    });

// Expects, from every other posterior of the world model's fixture at si_horizon 2, the fast
// search with the layout (`with_layout`) and without it (`file.model`) to equal the reference
// search, with the planner `kind` and the cut `prune_mass`.
void ExpectFastEqualsReferenceOnTheWorldModel(const io::ModelFile& file,
                                              const GenerativeModel& with_layout, PlannerKind kind,
                                              double prune_mass) {
  for (std::size_t k = 0; k < file.steps.size(); k += 2) {
    SCOPED_TRACE(PlannerName(kind) + ", step " + std::to_string(k));
    PlannerOptions options = file.options.planner;
    options.kind = kind;
    options.si.horizon = 2;
    options.prune_mass = prune_mass;
    const Belief& qs = *file.steps[k].qs;
    const PolicyPosterior fast = InferPoliciesSophisticated(with_layout, qs, options);
    const PolicyPosterior general = InferPoliciesSophisticated(file.model, qs, options);
    options.si.reference = true;
    const PolicyPosterior reference = InferPoliciesSophisticated(file.model, qs, options);
    ExpectNear(fast.G, reference.G, "G");
    ExpectNear(fast.q_pi, reference.q_pi, "q_pi");
    ExpectNear(general.G, reference.G, "G without layout");
  }
}

// The paper's noisy world model (3375 states, 20 actions) from every posterior of the fixture:
// the fast search through the component layout equals the reference, at si_horizon 2, in both
// modes.
TEST(SophisticatedWorldTest, FastEqualsReferenceOnTheNoisyWorldModel) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/world_ecaif_P5_L1_noisyA.json");
  GenerativeModel with_layout = file.model;
  with_layout.layout = MakeComponentLayout(file.model, {15, 15, 15});
  for (PlannerKind kind : {PlannerKind::kSophisticatedPymdp, PlannerKind::kSophisticated}) {
    ExpectFastEqualsReferenceOnTheWorldModel(file, with_layout, kind, 0.0);
  }
}

// The same with the in-depth search's node beliefs cut to 1 - 1e-3 of their mass (the
// default of its scenario setting): the fast search, with and without the layout, equals the
// reference, and the cut merges the beliefs of moves that only shift the noise's tails, so the
// search scores a fraction of the exact search's nodes.
TEST(SophisticatedWorldTest, TheCutSearchEqualsItsReferenceAndScoresFewNodes) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/world_ecaif_P5_L1_noisyA.json");
  GenerativeModel with_layout = file.model;
  with_layout.layout = MakeComponentLayout(file.model, {15, 15, 15});
  ExpectFastEqualsReferenceOnTheWorldModel(file, with_layout, PlannerKind::kSophisticated, 1e-3);
  PlannerOptions options = file.options.planner;
  options.kind = PlannerKind::kSophisticated;
  options.si.horizon = 3;
  const Belief& qs = *file.steps.front().qs;
  const PolicyPosterior exact = InferPoliciesSophisticated(with_layout, qs, options);
  options.prune_mass = 1e-3;
  const PolicyPosterior cut = InferPoliciesSophisticated(with_layout, qs, options);
  EXPECT_LT(cut.nodes_evaluated * 4, exact.nodes_evaluated);
  Eigen::Index exact_best = 0;
  Eigen::Index cut_best = 0;
  exact.q_pi.maxCoeff(&exact_best);
  cut.q_pi.maxCoeff(&cut_best);
  EXPECT_EQ(cut_best, exact_best);
}

// pymdp's search cuts no belief: prune_mass changes none of its numbers.
TEST(SophisticatedTest, PymdpModeIgnoresTheCut) {
  std::mt19937_64 rng(11);
  const GenerativeModel model = RandomModel({{4}, {3}, {3}, false, {}}, rng);
  const Belief qs = RandomBelief(model, rng);
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticatedPymdp;
  options.si.horizon = 3;
  options.si.policy_prune_threshold = 0.01;
  options.si.state_prune_threshold = 0.01;
  const PolicyPosterior exact = InferPoliciesSophisticated(model, qs, options);
  options.prune_mass = 0.3;
  const PolicyPosterior cut = InferPoliciesSophisticated(model, qs, options);
  EXPECT_EQ(cut.G, exact.G);
  EXPECT_EQ(cut.nodes_evaluated, exact.nodes_evaluated);
  options.kind = PlannerKind::kSophisticated;
  EXPECT_NE(InferPoliciesSophisticated(model, qs, options).G, exact.G);
}

// The in-depth search's node cut, hand-computed: the most probable states up to 1 - mass of the
// total, with the states tied with the least of them, rescaled to the total.
TEST(SophisticatedTest, NodeBeliefKeepsTheLikelyStatesAndTheirTies) {
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticated;
  const auto cut = [&](const Eigen::VectorXd& q, double mass) {
    options.prune_mass = mass;
    return planners::NodeBelief({q}, options).at(0);
  };
  Eigen::VectorXd q(5);
  q << 0.05, 0.5, 0.1, 0.3, 0.05;
  // 0.5 + 0.3 = 0.8 < 0.88, + 0.1 = 0.9 >= 0.88
  Eigen::VectorXd expected(5);
  expected << 0.0, 0.5 / 0.9, 0.1 / 0.9, 0.3 / 0.9, 0.0;
  ExpectNear(cut(q, 0.12), expected, "mass 0.12");
  // needing one of two equal states keeps both: nothing is cut
  Eigen::VectorXd tied(5);
  tied << 0.1, 0.4, 0.1, 0.3, 0.1;
  EXPECT_EQ(cut(tied, 0.25), tied);
  expected << 0.0, 0.4 / 0.7, 0.0, 0.3 / 0.7, 0.0;
  ExpectNear(cut(tied, 0.35), expected, "mass 0.35");
  // exact at 0, and in pymdp's search whatever the mass
  EXPECT_EQ(cut(q, 0.0), q);
  options.kind = PlannerKind::kSophisticatedPymdp;
  EXPECT_EQ(planners::NodeBelief({q}, options).at(0), q);
}

TEST(SophisticatedTest, RefusesPolicyLenAboveOneAndBadSettings) {
  std::mt19937_64 rng(5);
  const GenerativeModel model = RandomModel({{3}, {2}, {2}, false, {}}, rng);
  const Belief qs = model.D;
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticatedPymdp;
  options.policy_len = 2;
  try {
    InferPolicies(model, qs, options);
    ADD_FAILURE() << "policy_len 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("policy_len is 2, expected 1"), std::string::npos)
        << e.what();
  }
  options.policy_len = 1;
  options.si.horizon = 0;
  EXPECT_THROW(InferPolicies(model, qs, options), std::invalid_argument);
  options.si.horizon = 2;
  options.si.state_prune_threshold = 1.5;
  EXPECT_THROW(InferPolicies(model, qs, options), std::invalid_argument);
  options.si.state_prune_threshold = 0.1;
  options.kind = PlannerKind::kSophisticated;
  options.si.window = 0.5;
  EXPECT_THROW(InferPolicies(model, qs, options), std::invalid_argument);
  options.si.window = 2.0;
  options.prune_mass = 1.0;
  EXPECT_THROW(InferPolicies(model, qs, options), std::invalid_argument);
  options.prune_mass = 0.5;
  EXPECT_NO_THROW(InferPolicies(model, qs, options));
}

// A corridor of 5 states (left, stay, right; clipped at the ends) with the goal at 4: row i of
// the induction marks the states within i steps of 4, and from a belief at state s the cost
// weighs the predicted mass outside the row before the first one that reaches s.
TEST(InductivePlanningTest, BackwardsInductionAndCostOnACorridor) {
  GenerativeModel model;
  model.num_states = {5};
  model.num_obs = {5};
  model.A = {ToSparse(Eigen::MatrixXd::Identity(5, 5))};
  std::vector<SparseMatrix> moves;
  for (int step : {-1, 0, 1}) {
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(5, 5);
    for (int s = 0; s < 5; ++s) b(std::clamp(s + step, 0, 4), s) = 1.0;
    moves.push_back(ToSparse(b));
  }
  model.B = {moves};
  model.C = {Eigen::VectorXd::Zero(5)};
  model.D = {Eigen::VectorXd::Constant(5, 0.2)};
  ValidateModel(model);
  Eigen::VectorXd goal = Eigen::VectorXd::Zero(5);
  goal[4] = 1.0;
  const std::vector<Eigen::MatrixXd> I = BackwardsInduction(model, {goal}, 1.0 / 16.0, 6);
  ASSERT_EQ(I.size(), 1u);
  ASSERT_EQ(I[0].rows(), 6);
  for (int i = 0; i < 6; ++i) {
    for (int s = 0; s < 5; ++s) {
      EXPECT_EQ(I[0](i, s), s >= 4 - i ? 1.0 : 0.0) << "row " << i << ", state " << s;
    }
  }
  // at state 1 (first reached by row 3): predicted mass outside row 2 = {2, 3, 4} costs
  // log(1e-3) per unit
  Eigen::VectorXd at = Eigen::VectorXd::Zero(5);
  at[1] = 1.0;
  Eigen::VectorXd predicted(5);
  predicted << 0.1, 0.2, 0.3, 0.25, 0.15;
  EXPECT_NEAR(InductiveCost({at}, {predicted}, I, 1e-3), std::log(1e-3) * (0.1 + 0.2), 1e-15);
  // at the goal itself row 0 (H) is the first: everything off the goal costs
  at.setZero();
  at[4] = 1.0;
  EXPECT_NEAR(InductiveCost({at}, {predicted}, I, 1e-3), std::log(1e-3) * 0.85, 1e-15);
  // a shallower induction that never reaches state 0: no cost from there
  const std::vector<Eigen::MatrixXd> shallow = BackwardsInduction(model, {goal}, 1.0 / 16.0, 3);
  at.setZero();
  at[0] = 1.0;
  EXPECT_EQ(InductiveCost({at}, {predicted}, shallow, 1e-3), 0.0);
  // the classic planners refuse it
  PlannerOptions options;
  options.si.inductive = I;
  EXPECT_THROW(InferPolicies(model, model.D, options), std::invalid_argument);
}

// In a deterministic, fully observed world every searched outcome has probability 1 and the
// beliefs stay one-hot, so with every branch kept (window infinity) the search's value of a node
// is the softmax average of its policies' G; as gamma grows it tends to their maximum, and the
// search's G of a first action to the classic planner's best G over the policies that start
// with it (policy_len = si_horizon). The gap is at most (n - 1) / (e gamma) per level for n
// policies per node.
TEST(SophisticatedInDepthTest, EqualsTheClassicPlannerInADeterministicObservedWorld) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const int num_states = 5;
    const int num_controls = 3;
    const int horizon = 2 + trial % 2;
    GenerativeModel model =
        RandomModel({{num_states}, {num_states}, {num_controls}, true, {}}, rng);
    model.A = {ToSparse(Eigen::MatrixXd::Identity(num_states, num_states))};
    Belief start = {Eigen::VectorXd::Zero(num_states)};
    start[0][trial] = 1.0;

    PlannerOptions classic;
    classic.kind = PlannerKind::kEnumerate;
    classic.policy_len = horizon;
    const PolicyPosterior reference = InferPolicies(model, start, classic);

    PlannerOptions options;
    options.kind = PlannerKind::kSophisticated;
    options.gamma = 1e9;
    options.si.horizon = horizon;
    options.si.window = std::numeric_limits<double>::infinity();
    const PolicyPosterior search = InferPoliciesSophisticated(model, start, options);
    const double bound = horizon * (num_controls - 1) / (std::exp(1.0) * options.gamma) + 1e-12;
    ExpectNear(search.G, reference.first_action_best_G, "G", bound);
    // every node was searched: no penalty anywhere
    EXPECT_GT(search.G.minCoeff(), -100.0);
  }
}

}  // namespace
}  // namespace ecaif::core
