// The outcome-class path (core/layout/outcome_classes.cc) against its former code bit for bit,
// with and without the classes' representatives (also wrong ones), on seeded random models with
// noisy-identity A: beliefs symmetric in random groups of values (where the representatives
// save logarithms) and asymmetric ones, some entries under exp(-16); and against the dense
// contraction and the general StatesInfoGain (no layout) within rounding.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/component_layout.h"
#include "core/expected_free_energy.h"
#include "core/layout/info_gain_paths.h"
#include "core/maths.h"
#include "tests/core/layout/class_test_models.h"
#include "tests/core/layout/reference_outcome_classes.h"

namespace ecaif::core::layout_internal {
namespace {

// Returns representatives that name a random earlier class (or the class itself) per class.
ClassRepresentatives RandomRepresentatives(const OutcomeClasses& classes, std::mt19937_64& rng) {
  ClassRepresentatives representatives;
  for (const std::vector<int>& values : classes.values) {
    std::vector<int> of;
    for (std::size_t c = 0; c <= values.size(); ++c) {
      of.push_back(std::uniform_int_distribution<int>(0, static_cast<int>(c))(rng));
    }
    representatives.of.push_back(of);
  }
  return representatives;
}

TEST(OutcomeClassesTest, EqualsTheFormerCodeBitForBitOnRandomModels) {
  std::mt19937_64 rng(2024);
  const std::vector<std::vector<int>> shapes = {{5, 4, 3}, {6, 6}, {3, 2, 4, 2}, {9}};
  const double threshold = InfoGainThreshold();
  int fewer_logs = 0;
  int checks = 0;
  for (const std::vector<int>& sizes : shapes) {
    std::vector<double> noise;
    for (std::size_t m = 0; m < sizes.size(); ++m) {
      noise.push_back(m % 3 == 2 ? 0.0 : 0.05 * static_cast<double>(m + 1));
    }
    GenerativeModel general = test::NoisyModel(sizes, noise);
    GenerativeModel fast = general;
    fast.layout = MakeComponentLayout(fast, sizes);
    const ComponentLayout& layout = *fast.layout;
    for (std::size_t m = 0; m < sizes.size(); ++m) ASSERT_TRUE(HasUniformOffDiagonal(layout, m));
    for (int trial = 0; trial < 40; ++trial) {
      SCOPED_TRACE("trial " + std::to_string(trial));
      const JointSupport joint = trial % 4 == 3
                                     ? test::RandomBelief(NumJointStates(sizes), rng)
                                     : test::SymmetricBelief(sizes, 0.3 * (trial % 4), rng);
      OutcomeClasses classes;
      CountOutcomeClasses(layout, joint, threshold, classes);
      const double expected =
          test::ReferenceClassNegativeEntropy(layout, joint, threshold, classes);
      std::size_t all_logs = 0;
      EXPECT_EQ(ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, nullptr, &all_logs),
                expected);
      ClassRepresentatives representatives;
      FindClassRepresentatives(layout, joint, threshold, classes, representatives);
      std::size_t logs = 0;
      EXPECT_EQ(
          ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, &representatives, &logs),
          expected);
      EXPECT_LE(logs, all_logs);
      if (logs < all_logs) ++fewer_logs;
      const ClassRepresentatives wrong = RandomRepresentatives(classes, rng);
      EXPECT_EQ(ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, &wrong), expected);
      // within rounding of the dense contraction and of the model without a layout
      const double scale = std::max(1.0, std::abs(expected));
      EXPECT_NEAR(expected, ContractedOutcomeNegativeEntropy(layout, joint, threshold),
                  1e-12 * scale);
      const double gain = StatesInfoGain(general, joint);
      EXPECT_NEAR(test::ExpectedLogLikelihood(layout, joint) - expected, gain,
                  1e-12 * std::max(1.0, std::abs(gain)));
      EXPECT_NEAR(StatesInfoGain(fast, joint), gain, 1e-12 * std::max(1.0, std::abs(gain)));
      ++checks;
    }
  }
  EXPECT_EQ(checks, 160);
  // the symmetric beliefs must save logarithms
  EXPECT_GE(fewer_logs, 80);
}

}  // namespace
}  // namespace ecaif::core::layout_internal
