// The exchangeable-class path of the component layout (core/layout/exchangeable_classes.cc)
// against the outcome-class path, the dense contraction and the general StatesInfoGain (no
// layout) on seeded random models with noisy-identity A: beliefs symmetric in random groups of
// values (where the new path has fewer classes) and asymmetric ones, some entries under
// exp(-16); and the groups it finds, split by a one-ulp difference.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/component_layout.h"
#include "core/expected_free_energy.h"
#include "core/layout/info_gain_paths.h"
#include "core/maths.h"

namespace ecaif::core::layout_internal {
namespace {

// A one-factor model over the product of `sizes` whose modality m reads component m through a
// noisy identity: 1 - noise[m] on the true value, the rest spread evenly (the builders' A).
GenerativeModel NoisyModel(const std::vector<int>& sizes, const std::vector<double>& noise) {
  GenerativeModel model;
  const std::size_t joint = NumJointStates(sizes);
  model.num_states = {static_cast<int>(joint)};
  model.num_obs = sizes;
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    const int n = sizes[m];
    Eigen::MatrixXd a(n, static_cast<Eigen::Index>(joint));
    for (std::size_t s = 0; s < joint; ++s) {
      const int k = StateTuple(sizes, s)[m];
      for (int o = 0; o < n; ++o) {
        a(o, static_cast<Eigen::Index>(s)) = o == k ? 1.0 - noise[m] : noise[m] / (n - 1);
      }
    }
    model.A.push_back(ToSparse(a));
    model.C.push_back(Eigen::VectorXd::Zero(n));
  }
  model.B = {{ToSparse(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(joint),
                                                 static_cast<Eigen::Index>(joint)))}};
  model.D = {Eigen::VectorXd::Constant(static_cast<Eigen::Index>(joint), 1.0 / joint)};
  ValidateModel(model);
  return model;
}

// Returns a random belief over the product of `sizes` that is symmetric within random groups of
// values of each component (every state's probability depends on its values' groups only), with
// each product of groups left out with probability `holes` and some products put under exp(-16).
JointSupport SymmetricBelief(const std::vector<int>& sizes, double holes, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<int>> group(sizes.size());
  std::vector<int> num_groups;
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    const int count = std::uniform_int_distribution<int>(1, sizes[m])(rng);
    for (int k = 0; k < sizes[m]; ++k) {
      group[m].push_back(std::uniform_int_distribution<int>(0, count - 1)(rng));
    }
    num_groups.push_back(count);
  }
  std::vector<double> weight(NumJointStates(num_groups));
  for (double& w : weight) {
    const double draw = uniform(rng);
    w = draw < holes ? 0.0 : (draw < holes + 0.1 ? InfoGainThreshold() * 0.5 : uniform(rng));
  }
  const std::size_t joint = NumJointStates(sizes);
  std::vector<double> q(joint);
  double total = 0.0;
  for (std::size_t s = 0; s < joint; ++s) {
    const std::vector<int> tuple = StateTuple(sizes, s);
    std::size_t index = 0;
    for (std::size_t m = 0; m < sizes.size(); ++m) {
      index = index * static_cast<std::size_t>(num_groups[m]) +
              static_cast<std::size_t>(group[m][static_cast<std::size_t>(tuple[m])]);
    }
    q[s] = weight[index];
    if (q[s] > InfoGainThreshold()) total += q[s];
  }
  JointSupport support;
  for (std::size_t s = 0; s < joint; ++s) {
    // the tail stays under the threshold; the rest is normalised
    const double value = q[s] > InfoGainThreshold() ? q[s] / total : q[s];
    if (value != 0.0) support.emplace_back(static_cast<Eigen::Index>(s), value);
  }
  return support;
}

// Returns a random belief with independent entries (almost surely no two values exchangeable).
JointSupport RandomBelief(std::size_t joint, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  JointSupport support;
  for (std::size_t s = 0; s < joint; ++s) {
    if (uniform(rng) < 0.5) support.emplace_back(static_cast<Eigen::Index>(s), uniform(rng));
  }
  if (support.empty()) support.emplace_back(0, 1.0);
  double total = 0.0;
  for (const auto& entry : support) total += entry.second;
  for (auto& entry : support) entry.second /= total;
  return support;
}

// Returns sum_s q(s) * expected_log_likelihood[s] over the states above the threshold.
double ExpectedLogLikelihood(const ComponentLayout& layout, const JointSupport& joint) {
  double total = 0.0;
  for (const auto& [s, q] : joint) {
    if (q > InfoGainThreshold()) total += q * layout.expected_log_likelihood[s];
  }
  return total;
}

TEST(ExchangeableClassesTest, EqualsTheOtherPathsOnRandomModels) {
  std::mt19937_64 rng(2024);
  const std::vector<std::vector<int>> shapes = {{5, 4, 3}, {6, 6}, {3, 2, 4, 2}, {9}};
  const double threshold = InfoGainThreshold();
  int fewer = 0;
  int checks = 0;
  for (const std::vector<int>& sizes : shapes) {
    std::vector<double> noise;
    for (std::size_t m = 0; m < sizes.size(); ++m)
      noise.push_back(m % 3 == 2 ? 0.0 : 0.05 * static_cast<double>(m + 1));
    GenerativeModel general = NoisyModel(sizes, noise);
    GenerativeModel fast = general;
    fast.layout = MakeComponentLayout(fast, sizes);
    const ComponentLayout& layout = *fast.layout;
    for (std::size_t m = 0; m < sizes.size(); ++m) ASSERT_TRUE(HasUniformOffDiagonal(layout, m));
    for (int trial = 0; trial < 40; ++trial) {
      SCOPED_TRACE("trial " + std::to_string(trial));
      const JointSupport joint = trial % 4 == 3 ? RandomBelief(NumJointStates(sizes), rng)
                                                : SymmetricBelief(sizes, 0.3 * (trial % 4), rng);
      OutcomeClasses classes;
      const double class_count = CountOutcomeClasses(layout, joint, threshold, classes);
      ExchangeableClasses exchangeable;
      const double count = FindExchangeableClasses(layout, joint, threshold, exchangeable);
      EXPECT_LE(count, class_count);
      if (count < class_count) ++fewer;
      const double expected = ClassOutcomeNegativeEntropy(layout, joint, threshold, classes);
      const double actual =
          ExchangeableOutcomeNegativeEntropy(layout, joint, threshold, exchangeable);
      const double scale = std::max(1.0, std::abs(expected));
      EXPECT_NEAR(actual, expected, 1e-12 * scale);
      EXPECT_NEAR(actual, ContractedOutcomeNegativeEntropy(layout, joint, threshold),
                  1e-12 * scale);
      // the public entry point, which picks a path, against the model without a layout
      const double gain = StatesInfoGain(general, joint);
      EXPECT_NEAR(StatesInfoGain(fast, joint), gain, 1e-12 * std::max(1.0, std::abs(gain)));
      EXPECT_NEAR(ExpectedLogLikelihood(layout, joint) - actual, gain,
                  1e-12 * std::max(1.0, std::abs(gain)));
      ++checks;
    }
  }
  EXPECT_EQ(checks, 160);
  // the symmetric beliefs must exercise the new path: fewer classes than outcome classes
  EXPECT_GE(fewer, 100);
}

TEST(ExchangeableClassesTest, GroupsEqualSlicesOnly) {
  // a product belief over 4 x 3 values: component 0 gives values 1, 2 and 3 one probability,
  // component 1 values 0 and 2; value 0 of component 0 has no mass
  const std::vector<int> sizes = {4, 3};
  GenerativeModel model = NoisyModel(sizes, {0.05, 0.1});
  model.layout = MakeComponentLayout(model, sizes);
  const std::vector<double> first = {0.0, 0.2, 0.2, 0.2};
  const std::vector<double> second = {0.3, 0.4, 0.3};
  JointSupport joint;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double q = first[static_cast<std::size_t>(i)] * second[static_cast<std::size_t>(j)];
      if (q != 0.0) joint.emplace_back(i * 3 + j, q);
    }
  }
  const double threshold = InfoGainThreshold();
  ExchangeableClasses classes;
  EXPECT_EQ(FindExchangeableClasses(*model.layout, joint, threshold, classes), 4.0);
  EXPECT_EQ(classes.group[0], (std::vector<int>{0, 1, 1, 1}));
  EXPECT_EQ(classes.size[0], (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(classes.group[1], (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(classes.size[1], (std::vector<double>{2.0, 1.0}));
  const double grouped =
      ExchangeableOutcomeNegativeEntropy(*model.layout, joint, threshold, classes);
  EXPECT_NEAR(grouped, ContractedOutcomeNegativeEntropy(*model.layout, joint, threshold), 1e-14);
  // one entry one ulp up: value 3 of component 0 and value 2 of component 1 (state 11) lose
  // their groups, and the sum moves by rounding only
  for (auto& entry : joint) {
    if (entry.first == 11) {
      entry.second = std::nextafter(entry.second, std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_EQ(FindExchangeableClasses(*model.layout, joint, threshold, classes), 9.0);
  EXPECT_EQ(classes.group[0], (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(classes.group[1], (std::vector<int>{0, 1, 2}));
  EXPECT_NEAR(ExchangeableOutcomeNegativeEntropy(*model.layout, joint, threshold, classes), grouped,
              1e-14);
}

}  // namespace
}  // namespace ecaif::core::layout_internal
