// Reproduces every golden fixture made with the real pymdp 0.0.7.1 (numpy), with both
// planners: qs, G, q_pi, action marginals and probabilities within 1e-9, actions equal.

#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "core/agent.h"
#include "core/component_layout.h"
#include "io/model_file.h"

namespace ecaif::core {
namespace {

constexpr double kTolerance = 1e-9;

void ExpectNear(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected,
                const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], kTolerance) << what << "[" << i << "]";
  }
}

void ExpectNear(const std::vector<Eigen::VectorXd>& actual,
                const std::vector<Eigen::VectorXd>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t f = 0; f < actual.size(); ++f) {
    ExpectNear(actual[f], expected[f], what + "[" + std::to_string(f) + "]");
  }
}

// (fixture name, planner, whether the model gets its component layout: the world_ecaif
// fixtures are 15 x 15 x 15 products with modality m reading component m)
class FixtureTest : public testing::TestWithParam<std::tuple<std::string, PlannerKind, bool>> {};

TEST_P(FixtureTest, ReproducesPymdpStepByStep) {
  const auto& [name, planner, with_layout] = GetParam();
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/" + name + ".json");
  // the reader detects a layout in A (tests/core/layout_detection_test.cc runs the fixtures
  // through it); here the general path, or the layout stated
  file.model.layout = with_layout ? MakeComponentLayout(file.model, {15, 15, 15}) : nullptr;
  AgentOptions options = file.options;
  options.planner.kind = planner;

  // the file's policies are pymdp's construct_policies order
  const std::vector<Policy> policies =
      ConstructPolicies(NumControls(file.model), options.planner.policy_len);
  ASSERT_EQ(policies.size(), file.policies.size());
  for (std::size_t p = 0; p < policies.size(); ++p) {
    for (int t = 0; t < policies[p].horizon; ++t) {
      for (int f = 0; f < policies[p].num_factors; ++f) {
        ASSERT_EQ(policies[p].at(t, f),
                  file.policies[p][static_cast<std::size_t>(t)][static_cast<std::size_t>(f)]);
      }
    }
  }

  Rng rng(0);
  AgentBeliefs beliefs;
  ASSERT_FALSE(file.steps.empty());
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
    beliefs = Remember(decision, *step.action);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Pymdp, FixtureTest,
    testing::Combine(testing::Values("random_1f_L1", "random_1f_L2", "random_2f_L2_noinfogain",
                                     "random_3f_L2", "tmaze_L2", "world_baseline_ur5e_P12_L2",
                                     "world_ecaif_P5_L1", "random_3f_L1_manyiter",
                                     "world_ecaif_P5_L1_noisyA"),
                     testing::Values(PlannerKind::kEnumerate, PlannerKind::kTree),
                     testing::Values(false)),
    [](const testing::TestParamInfo<FixtureTest::ParamType>& info) {
      return std::get<0>(info.param) + "_" + PlannerName(std::get<1>(info.param));
    });

INSTANTIATE_TEST_SUITE_P(
    PymdpLayout, FixtureTest,
    testing::Combine(testing::Values("world_ecaif_P5_L1", "world_ecaif_P5_L1_noisyA"),
                     testing::Values(PlannerKind::kEnumerate, PlannerKind::kTree),
                     testing::Values(true)),
    [](const testing::TestParamInfo<FixtureTest::ParamType>& info) {
      return std::get<0>(info.param) + "_" + PlannerName(std::get<1>(info.param)) + "_layout";
    });

// The tree's dense walk on the paper's noisy world model: at policy_len 2 (400 policies, above
// exact_tree_policies, so beliefs merge on the memo grid) the tree equals enumeration within
// 1e-9 from every posterior of the fixture's steps, and it takes the dense walk on dense ones.
TEST(FixtureDenseWalkTest, NoisyWorldModelMatchesEnumerationAtPolicyLen2) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/world_ecaif_P5_L1_noisyA.json");
  file.model.layout = MakeComponentLayout(file.model, {15, 15, 15});
  int dense_walks = 0;
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    PlannerOptions options = file.options.planner;
    options.policy_len = 2;
    options.kind = PlannerKind::kEnumerate;
    const Belief& qs = *file.steps[k].qs;
    const PolicyPosterior reference = InferPolicies(file.model, qs, options);
    options.kind = PlannerKind::kTree;
    const PolicyPosterior tree = InferPolicies(file.model, qs, options);
    dense_walks += tree.dense_walk ? 1 : 0;
    ExpectNear(tree.G, reference.G, "G");
    ExpectNear(tree.q_pi, reference.q_pi, "q_pi");
    ExpectNear(tree.action_marginals, reference.action_marginals, "action_marginals");
  }
  EXPECT_GE(dense_walks, 1);
  RecordProperty("dense_walks", std::to_string(dense_walks));
}

}  // namespace
}  // namespace ecaif::core
