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
#include "core/sophisticated.h"
#include "io/model_file.h"

namespace ecaif::core {
namespace {

constexpr double kTolerance = 1e-9;

void ExpectNear(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected,
                const std::string& what, double tolerance = kTolerance) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tolerance) << what << "[" << i << "]";
  }
}

void ExpectNear(const std::vector<Eigen::VectorXd>& actual,
                const std::vector<Eigen::VectorXd>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t f = 0; f < actual.size(); ++f) {
    ExpectNear(actual[f], expected[f], what + "[" + std::to_string(f) + "]");
  }
}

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

// The paper's noisy world model (3375 states, 20 actions) from every posterior of the fixture:
// the fast search through the component layout equals the reference, at si_horizon 2, in both
// modes.
TEST(SophisticatedWorldTest, FastEqualsReferenceOnTheNoisyWorldModel) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/world_ecaif_P5_L1_noisyA.json");
  GenerativeModel with_layout = file.model;
  with_layout.layout = MakeComponentLayout(file.model, {15, 15, 15});
  for (PlannerKind kind : {PlannerKind::kSophisticatedPymdp, PlannerKind::kSophisticated}) {
    for (std::size_t k = 0; k < file.steps.size(); k += 2) {
      SCOPED_TRACE(PlannerName(kind) + ", step " + std::to_string(k));
      PlannerOptions options = file.options.planner;
      options.kind = kind;
      options.si.horizon = 2;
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

// A two-state world, hand-computed: action 0 stays, action 1 switches, A is the identity and
// C = [0, 2], so from a one-hot belief every node's one-step G is lp[o] + iota, lp the
// log-preferences and iota = log(1 + exp(-16)) the information gain of a one-hot belief
// (pymdp's spm_MDP_G adds exp(-16) inside the log). The searched beliefs stay one-hot up to
// 1e-32, which changes no G by more than 1e-30.
struct TwoStates {
  GenerativeModel model;
  double lp0 = 0.0;  // log softmax(C)[0]
  double lp1 = 0.0;
  double iota = std::log1p(std::exp(-16.0));

  TwoStates() {
    model.num_states = {2};
    model.num_obs = {2};
    model.A = {ToSparse(Eigen::Matrix2d::Identity())};
    Eigen::Matrix2d swap;
    swap << 0.0, 1.0, 1.0, 0.0;
    model.B = {{ToSparse(Eigen::Matrix2d::Identity()), ToSparse(swap)}};
    model.C = {Eigen::Vector2d(0.0, 2.0)};
    model.D = {Eigen::Vector2d(0.5, 0.5)};
    ValidateModel(model);
    lp0 = std::log(1.0 / (1.0 + std::exp(2.0)));
    lp1 = std::log(std::exp(2.0) / (1.0 + std::exp(2.0)));
  }

  // Returns q . g with q = softmax(gamma g), for a node whose two policies score g0 and g1.
  static double Value(double gamma, double g0, double g1) {
    const double w0 = 1.0 / (1.0 + std::exp(gamma * (g1 - g0)));
    return w0 * g0 + (1.0 - w0) * g1;
  }
};

TEST(SophisticatedInDepthTest, HandComputedTreeWithAWindow) {
  const TwoStates w;
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticated;
  options.gamma = 1.0;
  options.si.horizon = 3;
  options.si.window = 4.0;
  const Belief start = {Eigen::Vector2d(1.0, 0.0)};
  // from state 0 staying scores lp0 + iota, switching lp1 + iota; at gamma 1 staying's q is
  // e^-2 = 0.135 times switching's, below 1/4: staying is pruned, at the root and in state 1
  // alike (where switching is the move away from the preferred outcome)
  const double stay = w.lp0 + w.iota;
  const double move = w.lp1 + w.iota;
  // state 1 at depth 2 (the last level): stay scores lp1 + iota, switch lp0 + iota
  const double leaf = TwoStates::Value(1.0, move, stay);
  // state 1 at depth 1: stay searched (to state 1 again), switch pruned
  const double middle = TwoStates::Value(1.0, move + leaf, stay - 512.0);
  const Eigen::Vector2d expected_G(stay - 512.0, move + middle);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference" : "fast");
    options.si.reference = reference;
    const PolicyPosterior posterior = InferPoliciesSophisticated(w.model, start, options);
    ExpectNear(posterior.G, expected_G, "G", 1e-12);
    const double q0 = 1.0 / (1.0 + std::exp(expected_G[1] - expected_G[0]));
    ExpectNear(posterior.q_pi, Eigen::Vector2d(q0, 1.0 - q0), "q_pi", 1e-12);
    EXPECT_EQ(posterior.nodes_evaluated, 3u);
  }

  // a window of 10 keeps both branches at every node: 1 + 2 + 4 nodes
  options.si.window = 10.0;
  options.si.reference = false;
  const double leaf0 = TwoStates::Value(1.0, stay, move);
  const double leaf1 = TwoStates::Value(1.0, move, stay);
  const double middle0 = TwoStates::Value(1.0, stay + leaf0, move + leaf1);
  const double middle1 = TwoStates::Value(1.0, move + leaf1, stay + leaf0);
  const PolicyPosterior wide = InferPoliciesSophisticated(w.model, start, options);
  ExpectNear(wide.G, Eigen::Vector2d(stay + middle0, move + middle1), "G", 1e-12);
  // the two depth-1 beliefs are searched once each, so are the two depth-2 ones
  EXPECT_EQ(wide.nodes_evaluated, 5u);
  EXPECT_EQ(wide.memo_hits, 2u);
}

TEST(SophisticatedInDepthTest, PymdpModeRunsAtGammaOneWithAnAbsoluteThreshold) {
  const TwoStates w;
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticatedPymdp;
  options.gamma = 16.0;  // not used by pymdp's search
  options.si.horizon = 2;
  const Belief start = {Eigen::Vector2d(1.0, 0.0)};
  // at gamma 1 staying's q is 1 / (1 + e^2) = 0.119 >= 1/16: both policies are searched
  const double stay = w.lp0 + w.iota;
  const double move = w.lp1 + w.iota;
  const Eigen::Vector2d expected_G(stay + TwoStates::Value(1.0, stay, move),
                                   move + TwoStates::Value(1.0, move, stay));
  const PolicyPosterior posterior = InferPoliciesSophisticated(w.model, start, options);
  ExpectNear(posterior.G, expected_G, "G", 1e-12);
  const double q0 = 1.0 / (1.0 + std::exp(expected_G[1] - expected_G[0]));
  ExpectNear(posterior.q_pi, Eigen::Vector2d(q0, 1.0 - q0), "q_pi", 1e-12);
  // at the agent's gamma 16 the search in depth prunes staying (q e^-32 times switching's)
  options.kind = PlannerKind::kSophisticated;
  const PolicyPosterior in_depth = InferPoliciesSophisticated(w.model, start, options);
  EXPECT_NEAR(in_depth.G[0], stay - 512.0, 1e-12);
  EXPECT_NEAR(in_depth.G[1], move + TwoStates::Value(16.0, move, stay), 1e-12);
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

// pymdp's T-maze (tests/testdata/pymdp/tmaze_L2.json: locations centre, left arm, right arm,
// cue; the rewarding arm pays 98% of the time) made epistemic in SPM's way: an arm, once
// entered, is never left, and visiting the cue costs a little (C of the location modality -0.5
// there). The one-step planner then prefers an arm (its reward observation also informs about
// the context, and nothing after it is seen), while sophisticated inference at si_horizon >= 2
// sees that after the cue it can choose the rewarding arm: it goes to the cue, then to that arm.
// (In the file's own T-maze, with arms one can leave and a free cue, the cue's information gain
// ln 2 beats an arm's, and even the one-step planner visits it first.)
TEST(SophisticatedTMazeTest, VisitsTheCueBeforeTheArmsWhereTheOneStepPlannerDoesNot) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/tmaze_L2.json");
  GenerativeModel model = file.model;
  constexpr int kCentre = 0;
  constexpr int kCue = 3;
  for (int u = 0; u < 4; ++u) {
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(4, 4);
    for (int from = 0; from < 4; ++from) b(from == 1 || from == 2 ? from : u, from) = 1.0;
    model.B[0][static_cast<std::size_t>(u)] = ToSparse(b);
  }
  model.C[0][kCue] = -0.5;
  ValidateModel(model);

  // runs up to three steps from the centre in context `context`, each observation the
  // likeliest outcome of the true state, and returns the locations chosen until an arm
  const auto run = [&](const GenerativeModel& world, const AgentOptions& options, int context) {
    std::vector<int> visited;
    AgentBeliefs beliefs;
    Rng rng(0);
    int location = kCentre;
    for (int t = 0; t < 3; ++t) {
      const auto state = static_cast<Eigen::Index>(location * 2 + context);
      Observation obs;
      for (const SparseMatrix& a : world.A) {
        Eigen::Index best = 0;
        Eigen::VectorXd column = Eigen::VectorXd(a.col(state));
        column.maxCoeff(&best);
        obs.push_back(static_cast<int>(best));
      }
      const Decision decision = Decide(world, options, beliefs, obs, rng);
      location = decision.action[0];
      visited.push_back(location);
      beliefs = Remember(decision, decision.action);
      if (location == 1 || location == 2) break;  // an arm is never left
    }
    return visited;
  };

  for (int context = 0; context < 2; ++context) {
    SCOPED_TRACE("context " + std::to_string(context));
    const int rewarding_arm = 1 + context;
    AgentOptions classic = file.options;
    classic.planner.kind = PlannerKind::kEnumerate;
    classic.planner.policy_len = 1;
    const std::vector<int> greedy = run(model, classic, context);
    ASSERT_FALSE(greedy.empty());
    EXPECT_TRUE(greedy.front() == 1 || greedy.front() == 2) << "first move " << greedy.front();
    // in the file's own T-maze the one-step planner goes to the cue first as well
    EXPECT_EQ(run(file.model, classic, context).front(), kCue);

    for (PlannerKind kind : {PlannerKind::kSophisticatedPymdp, PlannerKind::kSophisticated}) {
      for (int horizon : {2, 3}) {
        SCOPED_TRACE(PlannerName(kind) + ", si_horizon " + std::to_string(horizon));
        AgentOptions si = classic;
        si.planner.kind = kind;
        si.planner.si.horizon = horizon;
        // at gamma 16 the cue's one-step q is e^(-16 * 0.4) = 1/600 of an arm's: the search in
        // depth keeps it only with a window wider than that (with the default 16 it goes to an
        // arm at once, as the one-step planner does)
        si.planner.si.window = 1e3;
        const std::vector<int> visited = run(model, si, context);
        EXPECT_EQ(visited, (std::vector<int>{kCue, rewarding_arm}));
      }
    }
  }
}

}  // namespace
}  // namespace ecaif::core
