// Parameter learning with planning (core/learning.h, core/planner.h): the tree and enumeration
// against each other on seeded random models that learn over several trials with the parameter
// information gain, and the tree's dense walk with it on the paper's noisy model.

#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "core/component_layout.h"
#include "core/learning.h"
#include "core/learning_agent.h"
#include "io/model_file.h"
#include "tests/core/expect_near.h"

namespace ecaif::core {
namespace {

using test::Dense;
using test::ExpectNear;
using test::kTolerance;

// Returns a random model of the given sizes with Dirichlet-like concentrations, about a fifth of
// the A and B entries 0 (never a whole column), and the arrays normalised from them.
GenerativeModel RandomLearningModel(const std::vector<int>& num_states,
                                    const std::vector<int>& num_obs,
                                    const std::vector<int>& num_controls, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.1, 3.0);
  std::bernoulli_distribution zero(0.2);
  const auto random_columns = [&](Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd p(rows, cols);
    for (Eigen::Index c = 0; c < cols; ++c) {
      for (Eigen::Index r = 0; r < rows; ++r) p(r, c) = zero(rng) ? 0.0 : unit(rng);
      p(static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(rows)), c) = unit(rng);
    }
    return p;
  };
  const auto normalised = [](Eigen::MatrixXd p) {
    for (Eigen::Index c = 0; c < p.cols(); ++c) p.col(c) /= p.col(c).sum();
    return p;
  };
  const auto random_vector = [&](int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = unit(rng);
    return v;
  };
  GenerativeModel model;
  model.num_states = num_states;
  model.num_obs = num_obs;
  const auto joint = static_cast<Eigen::Index>(NumJointStates(num_states));
  for (int o : num_obs) {
    const Eigen::MatrixXd p = random_columns(o, joint);
    model.A.push_back(ToSparse(normalised(p)));
    model.pA.push_back(MakeOnPattern(model.A.back(), ToSparse(p)));
    model.C.push_back(random_vector(o));
  }
  for (std::size_t f = 0; f < num_states.size(); ++f) {
    model.B.emplace_back();
    model.pB.emplace_back();
    for (int u = 0; u < num_controls[f]; ++u) {
      const Eigen::MatrixXd p = random_columns(num_states[f], num_states[f]);
      model.B[f].push_back(ToSparse(normalised(p)));
      model.pB[f].push_back(MakeOnPattern(model.B[f].back(), ToSparse(p)));
    }
    const Eigen::VectorXd d = random_vector(num_states[f]);
    model.pD.push_back(d);
    model.D.push_back(d / d.sum());
  }
  ValidateModel(model);
  return model;
}

// (seed, policy_len): two learners, one per planner, see the same observations over three
// trials; with the parameter information gain their G, q_pi and actions agree, and the models
// they learn stay valid and keep every zero of A and B.
class PlannersAgreeWhileLearningTest : public testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(PlannersAgreeWhileLearningTest, WithParamInfoGain) {
  const auto& [seed, policy_len] = GetParam();
  const GenerativeModel model =
      RandomLearningModel({3, 2}, {3, 2}, {3, 3}, static_cast<std::uint64_t>(seed));
  AgentOptions options;
  options.planner.policy_len = policy_len;
  options.planner.use_param_info_gain = true;
  options.learning.lr_pA = 0.7;
  options.learning.lr_pB = 1.3;
  options.learning.trial_start = seed % 2 == 0 ? TrialStart::kKeepLastAction : TrialStart::kFromD;
  AgentOptions tree_options = options;
  options.planner.kind = PlannerKind::kEnumerate;
  tree_options.planner.kind = PlannerKind::kTree;
  LearnerState reference = MakeLearner(model);
  LearnerState tree = MakeLearner(model);
  std::mt19937_64 world(static_cast<std::uint64_t>(seed) + 1000);
  Rng rng(0);
  for (int trial = 0; trial < 3; ++trial) {
    if (trial > 0) {
      BeginTrial(reference, options.learning);
      BeginTrial(tree, tree_options.learning);
      EXPECT_EQ(reference.model.pD[0], tree.model.pD[0]);
    }
    for (int t = 0; t < 4; ++t) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " step " + std::to_string(t));
      const Observation obs = {static_cast<int>(world() % 3), static_cast<int>(world() % 2)};
      const Decision r = LearnAndDecide(reference, options, obs, rng);
      const Decision d = LearnAndDecide(tree, tree_options, obs, rng);
      if (trial > 0 && t == 0 && options.learning.trial_start == TrialStart::kFromD) {
        ExpectNear(r.prior, reference.model.D, "prior", 0.0);
      }
      ASSERT_GT(r.policies.param_info_gain.size(), 0);
      EXPECT_GT(r.policies.param_info_gain.minCoeff(), 0.0);
      ExpectNear(d.policies.G, r.policies.G, "G");
      ExpectNear(d.policies.q_pi, r.policies.q_pi, "q_pi");
      ExpectNear(d.policies.param_info_gain, r.policies.param_info_gain, "param_info_gain");
      EXPECT_EQ(d.action, r.action);
      // the tree's log-sum-exp path, which scores no single policy, agrees too
      PlannerOptions lean = tree_options.planner;
      lean.max_materialized_policies = 0;
      const PolicyPosterior marginals_only = InferPolicies(tree.model, d.qs, lean);
      EXPECT_EQ(marginals_only.G.size(), 0);
      ExpectNear(marginals_only.action_marginals, r.policies.action_marginals, "marginals");
      RememberLearned(reference, r, r.action);
      RememberLearned(tree, d, r.action);
    }
  }
  ValidateModel(reference.model, 1e-12);
  for (std::size_t f = 0; f < model.B.size(); ++f) {
    for (std::size_t u = 0; u < model.B[f].size(); ++u) {
      const Eigen::MatrixXd before = Dense(model.B[f][u]);
      const Eigen::MatrixXd after = Dense(reference.model.B[f][u]);
      EXPECT_EQ((before.array() == 0.0).count(), (after.array() == 0.0).count());
      EXPECT_TRUE(((before.array() == 0.0) == (after.array() == 0.0)).all());
    }
  }
  for (std::size_t m = 0; m < model.A.size(); ++m) {
    const Eigen::MatrixXd before = Dense(model.A[m]);
    const Eigen::MatrixXd after = Dense(reference.model.A[m]);
    EXPECT_GT((before.array() == 0.0).count(), 0);
    EXPECT_TRUE(((before.array() == 0.0) == (after.array() == 0.0)).all());
  }
  EXPECT_NE(Dense(reference.model.pA[0]), Dense(model.pA[0]));
}

// policy_len 3 gives 729 policies: above exact_tree_policies, where the tree merges beliefs and
// drops tails within its budget
INSTANTIATE_TEST_SUITE_P(Random, PlannersAgreeWhileLearningTest,
                         testing::Combine(testing::Values(1, 2, 3, 4), testing::Values(1, 2, 3)));

// Returns `m` with every column multiplied by 1 + (column % period): concentrations whose
// normalisation is `m` (within rounding) and whose weights differ from column to column.
SparseMatrix ScaledColumns(const SparseMatrix& concentrations, int period) {
  SparseMatrix m = concentrations;
  for (Eigen::Index c = 0; c < m.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(m, c); it; ++it) {
      it.valueRef() *= 1.0 + static_cast<double>(c % period);
    }
  }
  return m;
}

// The tree's dense walk with the parameter information gain on the paper's noisy model with
// concentrations of A and B: at policy_len 2 (400 policies, beliefs merged on the memo grid)
// the tree equals enumeration within 1e-9 from every posterior of the fixture's steps, and it
// takes the dense walk on dense ones.
TEST(LearningTest, TheDenseWalkWithParamInfoGainMatchesEnumeration) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/world_ecaif_P5_L1_noisyA.json");
  GenerativeModel& model = file.model;
  model.layout = MakeComponentLayout(model, {15, 15, 15});
  for (const SparseMatrix& a : model.A) model.pA.push_back(ScaledColumns(a, 5));
  model.pB.emplace_back();
  for (const SparseMatrix& b : model.B[0]) model.pB[0].push_back(ScaledColumns(b, 7));
  ValidateModel(model);
  int dense_walks = 0;
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    PlannerOptions options = file.options.planner;
    options.policy_len = 2;
    options.use_param_info_gain = true;
    options.kind = PlannerKind::kEnumerate;
    const Belief& qs = *file.steps[k].qs;
    const PolicyPosterior reference = InferPolicies(model, qs, options);
    options.kind = PlannerKind::kTree;
    const PolicyPosterior tree = InferPolicies(model, qs, options);
    dense_walks += tree.dense_walk ? 1 : 0;
    EXPECT_GT(reference.param_info_gain.minCoeff(), 0.0);
    ExpectNear(tree.param_info_gain, reference.param_info_gain, "param_info_gain");
    ExpectNear(tree.G, reference.G, "G");
    ExpectNear(tree.q_pi, reference.q_pi, "q_pi");
    ExpectNear(tree.action_marginals, reference.action_marginals, "action_marginals");
  }
  EXPECT_GE(dense_walks, 1);
}

}  // namespace
}  // namespace ecaif::core
