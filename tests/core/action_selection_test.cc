#include "core/action_selection.h"

#include <gtest/gtest.h>

namespace ecaif::core {
namespace {

TEST(ActionSelectionTest, DeterministicTakesTheFirstOfTiedMaxima) {
  Rng rng(0);
  const std::vector<Eigen::VectorXd> marginals = {Eigen::Vector4d(0.1, 0.4, 0.4, 0.1)};
  EXPECT_EQ(SelectAction(marginals, SelectionMode::kDeterministic, 16.0, rng), Action{1});
  // a rounding-level difference still counts as a tie within the tolerance
  const Eigen::Vector3d noisy(0.3, 0.35, 0.35 + 1e-15);
  EXPECT_EQ(ArgMaxFirst(noisy, 1e-12), 1);
  EXPECT_EQ(ArgMaxFirst(noisy, 0.0), 2);
}

TEST(ActionSelectionTest, ProbabilitiesSharpenWithAlpha) {
  const std::vector<Eigen::VectorXd> marginals = {Eigen::Vector2d(0.6, 0.4)};
  const Eigen::VectorXd p1 = ActionProbabilities(marginals, 1.0)[0];
  const Eigen::VectorXd p16 = ActionProbabilities(marginals, 16.0)[0];
  EXPECT_NEAR(p1[0], 0.6, 1e-12);
  EXPECT_GT(p16[0], 0.99);
  EXPECT_NEAR(p16.sum(), 1.0, 1e-12);
}

TEST(ActionSelectionTest, StochasticFrequenciesFollowTheProbabilities) {
  Rng rng(42);
  const std::vector<Eigen::VectorXd> marginals = {Eigen::Vector3d(0.5, 0.3, 0.2)};
  std::vector<int> counts(3, 0);
  const int draws = 20000;
  for (int i = 0; i < draws; ++i)
    ++counts[static_cast<std::size_t>(
        SelectAction(marginals, SelectionMode::kStochastic, 1.0, rng)[0])];
  EXPECT_NEAR(counts[0] / static_cast<double>(draws), 0.5, 0.02);
  EXPECT_NEAR(counts[1] / static_cast<double>(draws), 0.3, 0.02);
  EXPECT_NEAR(counts[2] / static_cast<double>(draws), 0.2, 0.02);
}

TEST(ActionSelectionTest, SameSeedSameDraws) {
  Rng a(7);
  Rng b(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(UniformUnit(a), UniformUnit(b));
}

}  // namespace
}  // namespace ecaif::core
