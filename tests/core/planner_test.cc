// Property tests of policy inference, and a randomised cross-check of the tree planner against
// enumeration on seeded random models (several factors, horizons 1 to 4).

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/expected_free_energy.h"
#include "core/inference.h"
#include "core/planner.h"

namespace ecaif::core {
namespace {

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

// Returns a random model: factor sizes, modality sizes and control counts as given.
GenerativeModel RandomModel(const std::vector<int>& num_states, const std::vector<int>& num_obs,
                            const std::vector<int>& num_controls, bool deterministic_b,
                            std::mt19937_64& rng) {
  GenerativeModel model;
  model.num_states = num_states;
  model.num_obs = num_obs;
  const int joint = static_cast<int>(NumJointStates(num_states));
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int o : num_obs) {
    model.A.push_back(ToSparse(RandomStochastic(o, joint, false, rng)));
    Eigen::VectorXd c(o);
    for (int i = 0; i < o; ++i) c[i] = normal(rng);
    model.C.push_back(c);
  }
  for (std::size_t f = 0; f < num_states.size(); ++f) {
    std::vector<SparseMatrix> b;
    b.reserve(static_cast<std::size_t>(num_controls[f]));
    for (int u = 0; u < num_controls[f]; ++u) {
      b.push_back(ToSparse(RandomStochastic(num_states[f], num_states[f], deterministic_b, rng)));
    }
    model.B.push_back(std::move(b));
    model.D.push_back(RandomStochastic(num_states[f], 1, false, rng).col(0));
  }
  ValidateModel(model);
  return model;
}

struct Case {
  std::vector<int> num_states, num_obs, num_controls;
  bool deterministic_b;
};

class TreeVersusEnumerationTest : public testing::TestWithParam<int> {};

TEST_P(TreeVersusEnumerationTest, SameTermsMarginalsAndAction) {
  const int horizon = GetParam();
  const std::vector<Case> cases = {
      {{4}, {3}, {3}, false},
      {{5}, {5, 2}, {4}, true},
      {{3, 2}, {4, 3}, {2, 2}, false},
      {{3, 4, 2}, {4, 3, 5}, {3, 1, 2}, true},
  };
  std::mt19937_64 rng(1234 + static_cast<unsigned>(horizon));
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE("case " + std::to_string(c) + ", horizon " + std::to_string(horizon));
    const Case& spec = cases[c];
    const GenerativeModel model =
        RandomModel(spec.num_states, spec.num_obs, spec.num_controls, spec.deterministic_b, rng);
    Observation obs;
    for (int o : spec.num_obs) obs.push_back(std::uniform_int_distribution<int>(0, o - 1)(rng));
    const Belief qs = InferStates(model, obs, model.D);

    PlannerOptions options;
    options.policy_len = horizon;
    options.kind = PlannerKind::kEnumerate;
    const PolicyPosterior reference = InferPolicies(model, qs, options);

    // the tree, materialising every policy
    options.kind = PlannerKind::kTree;
    const PolicyPosterior tree = InferPolicies(model, qs, options);
    ASSERT_EQ(tree.G.size(), reference.G.size());
    EXPECT_LT((tree.G - reference.G).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((tree.utility - reference.utility).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((tree.info_gain - reference.info_gain).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((tree.q_pi - reference.q_pi).cwiseAbs().maxCoeff(), 1e-9);

    // the tree by log-sum-exp alone, as for horizons too deep to enumerate, both with exact
    // beliefs and with the memo tolerance and belief floor of deep horizons
    options.max_materialized_policies = 0;
    for (const std::size_t exact_limit : {std::size_t{10'000}, std::size_t{0}}) {
      options.exact_tree_policies = exact_limit;
      const PolicyPosterior deep = InferPolicies(model, qs, options);
      EXPECT_EQ(deep.G.size(), 0);
      for (std::size_t f = 0; f < reference.action_marginals.size(); ++f) {
        EXPECT_LT((deep.action_marginals[f] - reference.action_marginals[f]).cwiseAbs().maxCoeff(),
                  1e-9);
      }
      EXPECT_LT((deep.first_action_best_G - reference.first_action_best_G).cwiseAbs().maxCoeff(),
                1e-9);
      for (Eigen::Index a = 0; a < reference.first_action_log_q.size(); ++a) {
        EXPECT_NEAR(std::exp(deep.first_action_log_q[a]), std::exp(reference.first_action_log_q[a]),
                    1e-9);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Horizons, TreeVersusEnumerationTest, testing::Values(1, 2, 3, 4));

TEST(PlannerPropertiesTest, NormalisedFiniteAndNonNegativeInformationGain) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const GenerativeModel model = RandomModel({3, 2}, {3, 2}, {3, 2}, trial % 2 == 0, rng);
    const Belief qs = InferStates(model, {trial % 3, trial % 2}, model.D);
    for (const auto& q : qs) EXPECT_NEAR(q.sum(), 1.0, 1e-12);
    PlannerOptions options;
    options.policy_len = 2;
    options.kind = PlannerKind::kEnumerate;
    const PolicyPosterior posterior = InferPolicies(model, qs, options);
    EXPECT_NEAR(posterior.q_pi.sum(), 1.0, 1e-12);
    EXPECT_TRUE(posterior.utility.allFinite());
    EXPECT_GE(posterior.info_gain.minCoeff(), -1e-12);
    for (const auto& m : posterior.action_marginals) EXPECT_NEAR(m.sum(), 1.0, 1e-12);
    // the one-step information gain is a mutual information: >= 0 and <= H(states)
    const double gain = StatesInfoGain(model, qs);
    EXPECT_GE(gain, -1e-12);
  }
}

TEST(PruneToMassTest, KeepsTheSmallestSupportHoldingTheMass) {
  const std::vector<std::pair<int, double>> entries = {
      {0, 0.05}, {2, 0.5}, {3, 0.3}, {5, 0.1}, {7, 0.05}};
  EXPECT_EQ(PruneToMass(entries, 0.0), entries);
  // 0.5 + 0.3 + 0.1 = 0.9 holds 1 - 0.1; the two 0.05 entries go, the rest is rescaled
  const auto kept = PruneToMass(entries, 0.1);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].first, 2);
  EXPECT_EQ(kept[1].first, 3);
  EXPECT_EQ(kept[2].first, 5);
  EXPECT_NEAR(kept[0].second, 0.5 / 0.9, 1e-15);
  EXPECT_NEAR(kept[0].second + kept[1].second + kept[2].second, 1.0, 1e-15);
  // ties go to the lower state: one of the two 0.05 entries is needed for 1 - 0.06
  const auto tie = PruneToMass(entries, 0.06);
  ASSERT_EQ(tie.size(), 4u);
  EXPECT_EQ(tie[0].first, 0);
}

// PruneToMass orders only the prefix it keeps; its result is the full sort's, bit for bit, on
// beliefs of every size with and without ties, whatever the mass.
TEST(PruneToMassTest, EqualsTheFullSortOnRandomBeliefs) {
  const auto full_sort = [](std::vector<std::pair<int, double>> entries, double mass) {
    if (mass == 0.0 || entries.size() <= 1) return entries;
    double total = 0.0;
    for (const auto& entry : entries) total += entry.second;
    std::vector<std::pair<int, double>> order = entries;
    std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) {
      return x.second != y.second ? x.second > y.second : x.first < y.first;
    });
    double kept = 0.0;
    std::size_t count = 0;
    while (count < order.size() && kept < (1.0 - mass) * total) kept += order[count++].second;
    if (count == order.size()) return entries;
    order.resize(count);
    std::sort(order.begin(), order.end());
    for (auto& entry : order) entry.second *= total / kept;
    return order;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int size : {2, 15, 16, 17, 64, 65, 300, 3375}) {
    for (int trial = 0; trial < 6; ++trial) {
      std::vector<std::pair<int, double>> entries;
      for (int s = 0; s < size; ++s) {
        // trials 3 to 5 draw from a few values, so that many entries tie
        const double u = uniform(rng);
        const double value = trial >= 3 ? std::floor(u * 4.0) / 4.0 + 0.25 : std::pow(u, 8.0);
        entries.emplace_back(s, value);
      }
      for (double mass : {1e-6, 1e-3, 0.02, 0.3, 0.9}) {
        EXPECT_EQ(PruneToMass(entries, mass), full_sort(entries, mass))
            << size << " states, trial " << trial << ", mass " << mass;
      }
    }
  }
}

TEST(PruneToMassTest, BothPlannersCutAlike) {
  std::mt19937_64 rng(31);
  double largest_change = 0.0;
  for (int trial = 0; trial < 4; ++trial) {
    const GenerativeModel model = RandomModel({6, 3}, {4, 3}, {3, 2}, trial % 2 == 0, rng);
    const Belief qs = InferStates(model, {trial % 4, trial % 3}, model.D);
    for (const double mass : {1e-3, 0.05, 0.3}) {
      PlannerOptions options;
      options.policy_len = 2;
      options.prune_mass = mass;
      options.kind = PlannerKind::kEnumerate;
      const PolicyPosterior reference = InferPolicies(model, qs, options);
      options.kind = PlannerKind::kTree;
      const PolicyPosterior tree = InferPolicies(model, qs, options);
      EXPECT_LT((tree.G - reference.G).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((tree.q_pi - reference.q_pi).cwiseAbs().maxCoeff(), 1e-9);
      options.prune_mass = 0.0;
      const PolicyPosterior exact = InferPolicies(model, qs, options);
      largest_change = std::max(largest_change, (exact.G - tree.G).cwiseAbs().maxCoeff());
    }
  }
  // the cut changes the answer somewhere, so it is not a no-op
  EXPECT_GT(largest_change, 1e-4);
}

TEST(PruneToMassTest, ACutThatLeavesTheBeliefDenseIsNotMade) {
  // one factor of 80 states: a belief spread evenly over 40 of them stays dense under a cut of
  // 1e-3 (the decision is exact, cut false), while a cut of 0.9 keeps 4 states, under an
  // eighth, and changes G
  std::mt19937_64 rng(5);
  const GenerativeModel model = RandomModel({80}, {6}, {3}, true, rng);
  Belief qs = {Eigen::VectorXd::Zero(80)};
  for (int s = 0; s < 40; ++s) qs[0][2 * s] = 1.0 / 40.0;
  EXPECT_TRUE(CutLeavesDense(qs, 1e-3));
  EXPECT_FALSE(CutLeavesDense(qs, 0.9));
  EXPECT_FALSE(
      CutLeavesDense({Eigen::VectorXd::Ones(6) / 6.0, Eigen::VectorXd::Ones(3) / 3.0}, 1e-3));
  for (const PlannerKind kind : {PlannerKind::kEnumerate, PlannerKind::kTree}) {
    PlannerOptions options;
    options.policy_len = 2;
    options.kind = kind;
    const PolicyPosterior exact = InferPolicies(model, qs, options);
    EXPECT_FALSE(exact.cut);
    options.prune_mass = 1e-3;
    const PolicyPosterior uncut = InferPolicies(model, qs, options);
    EXPECT_FALSE(uncut.cut);
    EXPECT_EQ(uncut.G, exact.G);
    options.prune_mass = 0.9;
    const PolicyPosterior cut = InferPolicies(model, qs, options);
    EXPECT_TRUE(cut.cut);
    EXPECT_GT((cut.G - exact.G).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(TreePlannerTest, DenseTailsAndDeepTreesMatchEnumeration) {
  // a permutation world over 400 states observed through one identity modality of 400 values:
  // the posterior of a uniform prior keeps a 1e-16 tail on every other state
  std::mt19937_64 rng(8);
  const int n = 400;
  GenerativeModel model;
  model.num_states = {n};
  model.num_obs = {n};
  model.A = {ToSparse(Eigen::MatrixXd::Identity(n, n))};
  model.C = {Eigen::VectorXd::LinSpaced(n, -1.0, 1.0)};
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::vector<SparseMatrix> b;
  for (int u = 0; u < 3; ++u) {
    std::shuffle(order.begin(), order.end(), rng);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (int s = 0; s < n; ++s) m(order[s], s) = 1.0;
    b.push_back(ToSparse(m));
  }
  model.B = {b};
  model.D = {Eigen::VectorXd::Constant(n, 1.0 / n)};
  ValidateModel(model);
  const Belief qs = InferStates(model, {17}, model.D);
  for (int horizon = 1; horizon <= 4; ++horizon) {
    PlannerOptions options;
    options.policy_len = horizon;
    options.kind = PlannerKind::kEnumerate;
    const PolicyPosterior reference = InferPolicies(model, qs, options);
    options.kind = PlannerKind::kTree;
    for (const std::size_t exact_limit : {std::size_t{10'000}, std::size_t{0}}) {
      options.exact_tree_policies = exact_limit;
      options.max_materialized_policies = 0;
      const PolicyPosterior deep = InferPolicies(model, qs, options);
      EXPECT_LT((deep.first_action_best_G - reference.first_action_best_G).cwiseAbs().maxCoeff(),
                1e-9);
      EXPECT_LT((deep.action_marginals[0] - reference.action_marginals[0]).cwiseAbs().maxCoeff(),
                1e-9);
    }
  }
}

TEST(PlannerPropertiesTest, RejectsBadOptions) {
  std::mt19937_64 rng(5);
  GenerativeModel model = RandomModel({3}, {3}, {2}, false, rng);
  PlannerOptions options;
  options.policy_len = 0;
  EXPECT_THROW(InferPolicies(model, model.D, options), std::invalid_argument);
  options.policy_len = 2;
  model.E = Eigen::VectorXd::Constant(3, 1.0 / 3);  // 4 policies, 3 entries
  options.kind = PlannerKind::kEnumerate;
  EXPECT_THROW(InferPolicies(model, model.D, options), std::invalid_argument);
  model.E.resize(0);
  options.prune_mass = 1.0;
  EXPECT_THROW(InferPolicies(model, model.D, options), std::invalid_argument);
  options.prune_mass = -0.1;
  EXPECT_THROW(InferPolicies(model, model.D, options), std::invalid_argument);
}

TEST(TreePlannerTest, WithoutThePolicyListTheNumbersAreTheSame) {
  // list_policies false leaves PolicyPosterior::policies empty; G, q_pi and the marginals (read
  // from the policy index) are those of the listed run, bit for bit
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 4; ++trial) {
    const GenerativeModel model = RandomModel({3, 2}, {3, 2}, {3, 2}, trial % 2 == 0, rng);
    PlannerOptions options;
    options.policy_len = 2 + trial % 2;
    const PolicyPosterior listed = InferPolicies(model, model.D, options);
    options.list_policies = false;
    const PolicyPosterior unlisted = InferPolicies(model, model.D, options);
    ASSERT_EQ(listed.policies.size(), listed.num_policies);
    EXPECT_TRUE(unlisted.policies.empty());
    ASSERT_EQ(unlisted.G.size(), listed.G.size());
    EXPECT_EQ(unlisted.G, listed.G);
    EXPECT_EQ(unlisted.q_pi, listed.q_pi);
    ASSERT_EQ(unlisted.action_marginals.size(), listed.action_marginals.size());
    for (std::size_t f = 0; f < listed.action_marginals.size(); ++f) {
      EXPECT_EQ(unlisted.action_marginals[f], listed.action_marginals[f]);
    }
    EXPECT_EQ(unlisted.first_action_best_G, listed.first_action_best_G);
  }
}

}  // namespace
}  // namespace ecaif::core
