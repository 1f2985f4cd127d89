// The component layout's fast path against the general path on seeded random structured models:
// predicted observations, state information gain (both the per-state expansion and the axis
// contraction, with beliefs straddling pymdp's exp(-16) support threshold) and whole policy
// posteriors with both planners; and the layout's checks of A.

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/component_layout.h"
#include "core/expected_free_energy.h"
#include "core/inference.h"
#include "core/maths.h"
#include "core/planner.h"

namespace ecaif::core {
namespace {

// Kinds of per-component likelihood a_m.
enum class Likelihood { kDense, kNoisyIdentity, kOneHot, kSparse };

// Returns a column-stochastic n x c matrix of the given kind.
Eigen::MatrixXd RandomLikelihood(int n, int c, Likelihood kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.01, 1.0);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, c);
  for (int k = 0; k < c; ++k) {
    switch (kind) {
      case Likelihood::kDense:
        for (int o = 0; o < n; ++o) a(o, k) = uniform(rng);
        break;
      case Likelihood::kNoisyIdentity:
        for (int o = 0; o < n; ++o) a(o, k) = o == k % n ? 0.95 : 0.05 / std::max(n - 1, 1);
        break;
      case Likelihood::kOneHot:
        a(pick(rng), k) = 1.0;
        break;
      case Likelihood::kSparse:
        a(pick(rng), k) += uniform(rng);
        a(pick(rng), k) += uniform(rng);
        break;
    }
    a.col(k) /= a.col(k).sum();
  }
  return a;
}

// A random model whose joint state is the product of `sizes`, modality m reading component m
// through a_m. With `factors_are_components` every component is its own hidden-state factor,
// otherwise the model has one factor over the whole product.
GenerativeModel StructuredModel(const std::vector<int>& sizes, const std::vector<int>& num_obs,
                                const std::vector<Likelihood>& kinds, bool factors_are_components,
                                std::mt19937_64& rng) {
  GenerativeModel model;
  model.num_states =
      factors_are_components ? sizes : std::vector<int>{static_cast<int>(NumJointStates(sizes))};
  model.num_obs = num_obs;
  const std::size_t joint = NumJointStates(sizes);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    const Eigen::MatrixXd a = RandomLikelihood(num_obs[m], sizes[m], kinds[m], rng);
    Eigen::MatrixXd full(num_obs[m], static_cast<Eigen::Index>(joint));
    for (std::size_t s = 0; s < joint; ++s) {
      full.col(static_cast<Eigen::Index>(s)) = a.col(StateTuple(sizes, s)[m]);
    }
    model.A.push_back(ToSparse(full));
    Eigen::VectorXd c(num_obs[m]);
    for (int i = 0; i < num_obs[m]; ++i) c[i] = normal(rng);
    model.C.push_back(c);
  }
  std::uniform_int_distribution<int> controls(1, 3);
  for (int n : model.num_states) {
    std::vector<SparseMatrix> b;
    const int count = controls(rng);
    b.reserve(static_cast<std::size_t>(count));
    for (int u = 0; u < count; ++u) {
      // deterministic moves, the builders' kind of B
      b.push_back(ToSparse(RandomLikelihood(n, n, Likelihood::kOneHot, rng)));
    }
    model.B.push_back(std::move(b));
    model.D.push_back(Eigen::VectorXd::Constant(n, 1.0 / n));
  }
  ValidateModel(model);
  return model;
}

// Returns a random sparse joint belief over `joint` states of one of several shapes: dense,
// a few states, or entries placed just above and below exp(-16).
JointSupport RandomJoint(std::size_t joint, int shape, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> q(joint, 0.0);
  const double threshold = InfoGainThreshold();
  if (shape == 0) {
    for (double& x : q) x = uniform(rng);
  } else if (shape == 1) {
    for (int i = 0; i < 3; ++i)
      q[std::uniform_int_distribution<std::size_t>(0, joint - 1)(rng)] = 1;
  } else {
    q[0] = 1.0;
    for (std::size_t s = 1; s < joint; ++s) {
      q[s] = threshold * (s % 2 == 0 ? 1.0 + 1e-9 : 1.0 - 1e-9) * (s % 3 == 0 ? 1.0 : 0.0);
    }
  }
  double total = 0.0;
  for (double x : q) total += x;
  JointSupport support;
  for (std::size_t s = 0; s < joint; ++s) {
    // the tail keeps its position relative to the threshold after normalising
    const double value = shape == 2 && s > 0 ? q[s] : q[s] / total;
    if (value != 0.0) support.emplace_back(static_cast<Eigen::Index>(s), value);
  }
  return support;
}

// Returns x in scientific notation (for the recorded properties).
std::string Scientific(double x) {
  std::ostringstream out;
  out << std::scientific << x;
  return out.str();
}

struct Spec {
  std::vector<int> sizes, num_obs;
  std::vector<Likelihood> kinds;
};

const std::vector<Spec>& Specs() {
  static const std::vector<Spec> specs = {
      {{3, 4, 2}, {3, 4, 2}, {Likelihood::kDense, Likelihood::kNoisyIdentity, Likelihood::kOneHot}},
      {{5, 5}, {5, 5}, {Likelihood::kNoisyIdentity, Likelihood::kNoisyIdentity}},
      {{2, 3, 2, 3},
       {4, 2, 3, 3},
       {Likelihood::kSparse, Likelihood::kDense, Likelihood::kOneHot, Likelihood::kSparse}},
      {{6, 4}, {2, 7}, {Likelihood::kOneHot, Likelihood::kDense}},
      {{7}, {7}, {Likelihood::kNoisyIdentity}},
  };
  return specs;
}

TEST(ComponentLayoutTest, FastPathEqualsGeneralPath) {
  std::mt19937_64 rng(77);
  double largest = 0.0;
  int checks = 0;
  for (const Spec& spec : Specs()) {
    for (const bool factors : {false, true}) {
      GenerativeModel general = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, factors, rng);
      GenerativeModel fast = general;
      fast.layout = MakeComponentLayout(fast, spec.sizes);
      ValidateModel(fast);
      const std::size_t joint = NumJointStates(spec.sizes);
      for (int trial = 0; trial < 9; ++trial) {
        const JointSupport q = RandomJoint(joint, trial % 3, rng);
        const double expected = StatesInfoGain(general, q);
        const double actual = StatesInfoGain(fast, q);
        EXPECT_NEAR(actual, expected, 1e-12 * std::max(1.0, std::abs(expected)));
        largest = std::max(largest, std::abs(actual - expected));
        const auto qo_general = PredictObservations(general, q);
        const auto qo_fast = PredictObservations(fast, q);
        for (std::size_t m = 0; m < qo_general.size(); ++m) {
          EXPECT_LT((qo_general[m] - qo_fast[m]).cwiseAbs().maxCoeff(), 1e-14);
        }
        ++checks;
      }
    }
  }
  EXPECT_EQ(checks, 90);
  RecordProperty("largest_difference", Scientific(largest));
}

TEST(ComponentLayoutTest, JointLikelihoodIsBitwiseTheGeneralPaths) {
  // the same entries of A multiplied in the same order, with and without missing modalities
  std::mt19937_64 rng(41);
  int checks = 0;
  for (const Spec& spec : Specs()) {
    for (const bool factors : {false, true}) {
      GenerativeModel general = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, factors, rng);
      GenerativeModel fast = general;
      fast.layout = MakeComponentLayout(fast, spec.sizes);
      for (int trial = 0; trial < 6; ++trial) {
        Observation obs;
        for (int o : spec.num_obs) {
          const int value = std::uniform_int_distribution<int>(-1, o - 1)(rng);
          obs.push_back(value < 0 ? kMissingObservation : value);
        }
        const Eigen::VectorXd expected = JointLikelihood(general, obs);
        const Eigen::VectorXd actual = JointLikelihood(fast, obs);
        ASSERT_EQ(actual.size(), expected.size());
        for (Eigen::Index s = 0; s < expected.size(); ++s) EXPECT_EQ(actual[s], expected[s]);
        ++checks;
      }
    }
  }
  EXPECT_EQ(checks, 60);
}

TEST(ComponentLayoutTest, PredictedObservationsAreBitwiseTheFormerLoops) {
  // the marginals summed in a register per run of equal values: the same additions in the same
  // order as the former one store per state and modality
  std::mt19937_64 rng(43);
  int checks = 0;
  std::vector<Spec> specs = Specs();
  // five modalities: the loop that is not specialised by the number of modalities
  specs.push_back(
      {{2, 3, 2, 2, 3}, {2, 3, 2, 2, 3}, std::vector<Likelihood>(5, Likelihood::kDense)});
  for (const Spec& spec : specs) {
    GenerativeModel model = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, false, rng);
    model.layout = MakeComponentLayout(model, spec.sizes);
    const ComponentLayout& layout = *model.layout;
    const std::size_t num_modalities = spec.sizes.size();
    for (int trial = 0; trial < 9; ++trial) {
      JointSupport q = RandomJoint(NumJointStates(spec.sizes), trial % 3, rng);
      if (trial % 2 == 1) std::shuffle(q.begin(), q.end(), rng);  // any order of the states
      std::vector<Eigen::VectorXd> marginals;
      for (int size : spec.sizes) marginals.push_back(Eigen::VectorXd::Zero(size));
      for (const auto& [s, x] : q) {
        const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
        for (std::size_t m = 0; m < num_modalities; ++m) marginals[m][values[m]] += x;
      }
      const std::vector<Eigen::VectorXd> qo = LayoutPredictObservations(layout, q);
      for (std::size_t m = 0; m < num_modalities; ++m) {
        const Eigen::VectorXd expected = layout.likelihood[m] * marginals[m];
        EXPECT_EQ((qo[m].array() != expected.array()).count(), 0) << "modality " << m;
      }
      ++checks;
    }
  }
  EXPECT_EQ(checks, 54);
}

TEST(ComponentLayoutTest, ThresholdIsPymdps) {
  // one state holds the mass, the others sit just above or below exp(-16): only those above
  // may enter, on both paths, so the gain differs from that of the one state alone
  std::mt19937_64 rng(3);
  const Spec& spec = Specs()[1];
  GenerativeModel general = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, false, rng);
  GenerativeModel fast = general;
  fast.layout = MakeComponentLayout(fast, spec.sizes);
  const double threshold = InfoGainThreshold();
  const JointSupport above = {
      {0, 1.0 - 2 * threshold}, {7, threshold * (1 + 1e-6)}, {13, threshold * (1 + 1e-6)}};
  const JointSupport below = {{0, 1.0 - 2 * threshold}, {7, threshold}, {13, threshold}};
  EXPECT_NEAR(StatesInfoGain(fast, above), StatesInfoGain(general, above), 1e-15);
  EXPECT_NEAR(StatesInfoGain(fast, below), StatesInfoGain(general, below), 1e-15);
  EXPECT_NE(StatesInfoGain(fast, above), StatesInfoGain(fast, below));
  // a state at exactly the threshold is left out, so `below` is the one-state gain
  EXPECT_EQ(StatesInfoGain(fast, below),
            StatesInfoGain(fast, JointSupport{{0, 1.0 - 2 * threshold}}));
}

TEST(ComponentLayoutTest, OutcomeClassesEqualGeneralPath) {
  // noisy identities with the rest spread evenly (and an exact identity): a sparse belief names
  // few values per component, so the fast path scores it by outcome classes; supports from one
  // state to 40, some entries under exp(-16), must give the general path's gain
  std::mt19937_64 rng(12);
  const std::vector<int> sizes = {7, 6, 5};
  GenerativeModel general = StructuredModel(
      sizes, sizes, {Likelihood::kDense, Likelihood::kDense, Likelihood::kDense}, false, rng);
  // a_m: 1 - noise[m] on the true value, noise[m] spread evenly over the others (the builders'
  // noisy identity, every off-diagonal entry the same number); the last an exact identity
  const std::vector<double> noise = {0.05, 0.2, 0.0};
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    const int n = sizes[m];
    Eigen::MatrixXd a(n, 210);
    for (int s = 0; s < 210; ++s) {
      const int k = StateTuple(sizes, static_cast<std::size_t>(s))[m];
      for (int o = 0; o < n; ++o) a(o, s) = o == k ? 1.0 - noise[m] : noise[m] / (n - 1);
    }
    general.A[m] = ToSparse(a);
  }
  ValidateModel(general);
  GenerativeModel fast = general;
  fast.layout = MakeComponentLayout(fast, sizes);
  std::uniform_int_distribution<Eigen::Index> state(0, 209);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double largest = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const int count = 1 + trial % 40;
    std::map<Eigen::Index, double> q;
    for (int i = 0; i < count; ++i) q[state(rng)] = uniform(rng) + (i == 0 ? 5.0 : 0.0);
    double total = 0.0;
    for (const auto& [s, x] : q) total += x;
    JointSupport joint;
    for (const auto& [s, x] : q) joint.emplace_back(s, x / total);
    if (trial % 5 == 0 && joint.size() > 1) joint.back().second = InfoGainThreshold() * 0.5;
    const double expected = StatesInfoGain(general, joint);
    const double actual = StatesInfoGain(fast, joint);
    EXPECT_NEAR(actual, expected, 1e-12 * std::max(1.0, std::abs(expected))) << "trial " << trial;
    largest = std::max(largest, std::abs(actual - expected));
  }
  RecordProperty("largest_difference", Scientific(largest));
}

TEST(ComponentLayoutTest, PoliciesEqualWithBothPlanners) {
  std::mt19937_64 rng(11);
  double largest_g = 0.0;
  double largest_q = 0.0;
  for (const Spec& spec : Specs()) {
    for (const bool factors : {false, true}) {
      GenerativeModel general = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, factors, rng);
      GenerativeModel fast = general;
      fast.layout = MakeComponentLayout(fast, spec.sizes);
      Observation obs;
      for (int o : spec.num_obs) obs.push_back(std::uniform_int_distribution<int>(0, o - 1)(rng));
      const Belief qs = InferStates(general, obs, general.D);
      for (int horizon = 1; horizon <= 3; ++horizon) {
        PlannerOptions options;
        options.policy_len = horizon;
        options.kind = PlannerKind::kEnumerate;
        const PolicyPosterior reference = InferPolicies(general, qs, options);
        for (const PlannerKind kind : {PlannerKind::kEnumerate, PlannerKind::kTree}) {
          options.kind = kind;
          const PolicyPosterior posterior = InferPolicies(fast, qs, options);
          ASSERT_EQ(posterior.G.size(), reference.G.size());
          const double dg = (posterior.G - reference.G).cwiseAbs().maxCoeff();
          const double dq = (posterior.q_pi - reference.q_pi).cwiseAbs().maxCoeff();
          EXPECT_LT(dg, 1e-9);
          EXPECT_LT(dq, 1e-9);
          largest_g = std::max(largest_g, dg);
          largest_q = std::max(largest_q, dq);
        }
        // the tree by log-sum-exp alone, exact and with the hash grid of deep horizons
        options.kind = PlannerKind::kTree;
        options.max_materialized_policies = 0;
        for (const std::size_t exact_limit : {std::size_t{10'000}, std::size_t{0}}) {
          options.exact_tree_policies = exact_limit;
          const PolicyPosterior deep = InferPolicies(fast, qs, options);
          EXPECT_LT(
              (deep.first_action_best_G - reference.first_action_best_G).cwiseAbs().maxCoeff(),
              1e-9);
          for (std::size_t f = 0; f < reference.action_marginals.size(); ++f) {
            EXPECT_LT(
                (deep.action_marginals[f] - reference.action_marginals[f]).cwiseAbs().maxCoeff(),
                1e-9);
          }
        }
      }
    }
  }
  RecordProperty("largest_G_difference", Scientific(largest_g));
  RecordProperty("largest_q_pi_difference", Scientific(largest_q));
}

TEST(ComponentLayoutTest, DenseScoringEqualsGeneralPath) {
  // the tree's dense walk scores a belief by LayoutDenseStatesInfoGain and q . LayoutStateUtility
  std::mt19937_64 rng(91);
  double largest = 0.0;
  for (const Spec& spec : Specs()) {
    GenerativeModel general = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, false, rng);
    GenerativeModel fast = general;
    fast.layout = MakeComponentLayout(fast, spec.sizes);
    const Eigen::VectorXd utility = LayoutStateUtility(*fast.layout, LogPreferences(fast));
    const std::size_t joint = NumJointStates(spec.sizes);
    LayoutScratch scratch;
    for (int trial = 0; trial < 12; ++trial) {
      const JointSupport q = RandomJoint(joint, trial % 3, rng);
      Eigen::VectorXd dense = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joint));
      for (const auto& [state, p] : q) dense[state] = p;
      const double expected = StatesInfoGain(general, q);
      const double actual = LayoutDenseStatesInfoGain(*fast.layout, dense, scratch);
      EXPECT_NEAR(actual, expected, 1e-12 * std::max(1.0, std::abs(expected)));
      largest = std::max(largest, std::abs(actual - expected));
      const double expected_utility =
          ExpectedUtility(PredictObservations(general, q), LogPreferences(general));
      EXPECT_NEAR(dense.dot(utility), expected_utility,
                  1e-12 * std::max(1.0, std::abs(expected_utility)));
    }
    EXPECT_EQ(LayoutDenseStatesInfoGain(
                  *fast.layout, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joint)), scratch),
              0.0);
  }
  RecordProperty("largest_difference", Scientific(largest));
}

// Returns a one-factor model over the product of `sizes` (noisy identity A per component) whose
// controls are deterministic maps of the builders' kind: the identity (Stop), and moves that
// change the state only where a condition on another component holds.
GenerativeModel ConditionalMoves(const std::vector<int>& sizes, int num_moves,
                                 std::mt19937_64& rng) {
  std::vector<Likelihood> kinds(sizes.size(), Likelihood::kNoisyIdentity);
  GenerativeModel model = StructuredModel(sizes, sizes, kinds, false, rng);
  const int joint = static_cast<int>(NumJointStates(sizes));
  std::vector<SparseMatrix> b = {ToSparse(Eigen::MatrixXd::Identity(joint, joint))};
  for (int u = 0; u < num_moves; ++u) {
    const std::size_t moved = static_cast<std::size_t>(u) % sizes.size();
    const std::size_t watched = (moved + 1) % sizes.size();
    const int when = std::uniform_int_distribution<int>(0, sizes[watched] - 1)(rng);
    const int to = std::uniform_int_distribution<int>(0, sizes[moved] - 1)(rng);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(joint, joint);
    for (int s = 0; s < joint; ++s) {
      std::vector<int> tuple = StateTuple(sizes, static_cast<std::size_t>(s));
      if (tuple[watched] == when) tuple[moved] = to;
      m(static_cast<Eigen::Index>(FlatIndex(sizes, tuple)), s) = 1.0;
    }
    b.push_back(ToSparse(m));
  }
  model.B = {b};
  std::uniform_real_distribution<double> uniform(0.05, 1.0);
  Eigen::VectorXd d(joint);
  for (int s = 0; s < joint; ++s) d[s] = uniform(rng);
  model.D = {d / d.sum()};
  ValidateModel(model);
  model.layout = MakeComponentLayout(model, sizes);
  return model;
}

TEST(ComponentLayoutTest, DenseWalkEqualsEnumeration) {
  // the tree's dense walk (a dense root on the memo grid) against pymdp's enumeration, with each
  // of the expected free energy's terms alone as well
  std::mt19937_64 rng(404);
  double largest = 0.0;
  for (const std::vector<int>& sizes : {std::vector<int>{4, 3, 3}, std::vector<int>{5, 4}}) {
    const GenerativeModel model = ConditionalMoves(sizes, 5, rng);
    Observation obs;
    for (int n : sizes) obs.push_back(std::uniform_int_distribution<int>(0, n - 1)(rng));
    const Belief qs = InferStates(model, obs, model.D);
    for (int horizon = 1; horizon <= 3; ++horizon) {
      for (const int terms : {0, 1, 2}) {
        SCOPED_TRACE("horizon " + std::to_string(horizon) + ", terms " + std::to_string(terms));
        PlannerOptions options;
        options.policy_len = horizon;
        options.use_utility = terms != 2;
        options.use_states_info_gain = terms != 1;
        options.kind = PlannerKind::kEnumerate;
        const PolicyPosterior reference = InferPolicies(model, qs, options);
        options.kind = PlannerKind::kTree;
        options.exact_tree_policies = 0;
        const PolicyPosterior tree = InferPolicies(model, qs, options);
        EXPECT_TRUE(tree.dense_walk);
        ASSERT_EQ(tree.G.size(), reference.G.size());
        const double dg = (tree.G - reference.G).cwiseAbs().maxCoeff();
        EXPECT_LT(dg, 1e-9);
        EXPECT_LT((tree.utility - reference.utility).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((tree.info_gain - reference.info_gain).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((tree.q_pi - reference.q_pi).cwiseAbs().maxCoeff(), 1e-9);
        largest = std::max(largest, dg);
        options.max_materialized_policies = 0;
        const PolicyPosterior deep = InferPolicies(model, qs, options);
        EXPECT_TRUE(deep.dense_walk);
        EXPECT_LT((deep.first_action_best_G - reference.first_action_best_G).cwiseAbs().maxCoeff(),
                  1e-9);
        EXPECT_LT((deep.action_marginals[0] - reference.action_marginals[0]).cwiseAbs().maxCoeff(),
                  1e-9);
        // the exact tree (bitwise merging) does not take the dense walk
        options.exact_tree_policies = 10'000;
        EXPECT_FALSE(InferPolicies(model, qs, options).dense_walk);
      }
    }
  }
  RecordProperty("largest_G_difference", Scientific(largest));
}

TEST(ComponentLayoutTest, RejectsLayoutsThatADoesNotHave) {
  std::mt19937_64 rng(5);
  const Spec& spec = Specs()[0];
  GenerativeModel model = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, false, rng);
  EXPECT_NO_THROW(MakeComponentLayout(model, spec.sizes));
  // wrong count and wrong product
  EXPECT_THROW(MakeComponentLayout(model, {3, 8}), std::invalid_argument);
  EXPECT_THROW(MakeComponentLayout(model, {3, 4, 3}), std::invalid_argument);
  // modality 0 made to depend on another component in one column: state 5 = (0, 2, 1)
  Eigen::MatrixXd a0 = Eigen::MatrixXd(model.A[0]);
  a0.col(5) = Eigen::VectorXd::Constant(3, 1.0 / 3);
  model.A[0] = ToSparse(a0);
  try {
    MakeComponentLayout(model, spec.sizes);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("A[0] column 5 "), std::string::npos) << e.what();
  }
  // a layout left from before A changed shape is caught by ValidateModel
  GenerativeModel other = StructuredModel(spec.sizes, spec.num_obs, spec.kinds, false, rng);
  other.layout = MakeComponentLayout(other, spec.sizes);
  other.num_obs[1] += 1;
  other.A[1] = ToSparse(Eigen::MatrixXd::Constant(other.num_obs[1], 24, 1.0 / other.num_obs[1]));
  other.C[1] = Eigen::VectorXd::Zero(other.num_obs[1]);
  EXPECT_THROW(ValidateModel(other), std::invalid_argument);
}

}  // namespace
}  // namespace ecaif::core
