// The component layout's paths on the paper's EC-AIF model (scenarios/data/paper.yaml, S1b,
// agent.a_noise 0.05, 15^3 joint states): along an episode in which every observation is the
// most likely state of the chosen move's prediction, the outcome-class negative entropy of
// every posterior and of its 20 predictions equals its former code's bit for bit, with the
// classes' representatives saving logarithms on the wide beliefs, and the state information
// gain equals the dense contraction's (and, for the first decision's beliefs, the model's
// without a layout) within rounding; and the joint likelihood equals the general path's bit for
// bit.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/agent.h"
#include "core/component_layout.h"
#include "core/expected_free_energy.h"
#include "core/inference.h"
#include "core/layout/info_gain_paths.h"
#include "core/maths.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "tests/core/layout/reference_outcome_classes.h"
#include "worlds/symbolic_world.h"

namespace ecaif::scenarios {
namespace {

namespace li = core::layout_internal;

// Returns the nonzero entries of a one-factor belief.
core::JointSupport Support(const Eigen::VectorXd& q) {
  core::JointSupport joint;
  for (Eigen::Index s = 0; s < q.size(); ++s) {
    if (q[s] != 0.0) joint.emplace_back(s, q[s]);
  }
  return joint;
}

// Returns the observation of the most likely state of `q` (each modality reads its component).
core::Observation MostLikelyObservation(const core::ComponentLayout& layout,
                                        const Eigen::VectorXd& q) {
  Eigen::Index best = 0;
  q.maxCoeff(&best);
  const std::size_t num_modalities = layout.sizes.size();
  const int* values = layout.values.data() + static_cast<std::size_t>(best) * num_modalities;
  return core::Observation(values, values + num_modalities);
}

// Returns sum_s q(s) * expected_log_likelihood[s] over the states above the threshold.
double ExpectedLogLikelihood(const core::ComponentLayout& layout, const core::JointSupport& joint) {
  double total = 0.0;
  for (const auto& [s, q] : joint) {
    if (q > core::InfoGainThreshold()) total += q * layout.expected_log_likelihood[s];
  }
  return total;
}

class PaperLayoutPathsTest : public ::testing::Test {
 protected:
  Scenario scenario_ =
      LoadScenario("scenarios/data/paper.yaml", {"agent.a_noise=0.05", "agent.policy_len=1"});
  const Case& case_ = FindCase(scenario_, "S1b");
  ControllerModel model_ = BuildEcaifModel(scenario_, case_, 0);

  // Returns the world's first observation of the case.
  core::Observation FirstObservation() {
    worlds::SymbolicWorld world(scenario_);
    world.Reset(case_, scenario_.seed);
    return ToModelObservation(model_, world.Observe());
  }
};

TEST_F(PaperLayoutPathsTest, JointLikelihoodIsBitwiseTheGeneralPaths) {
  core::GenerativeModel general = model_.model;
  general.layout = nullptr;
  core::Observation obs = FirstObservation();
  for (int missing = -1; missing < static_cast<int>(obs.size()); ++missing) {
    core::Observation seen = obs;
    if (missing >= 0) seen[static_cast<std::size_t>(missing)] = core::kMissingObservation;
    const Eigen::VectorXd expected = core::JointLikelihood(general, seen);
    const Eigen::VectorXd actual = core::JointLikelihood(model_.model, seen);
    ASSERT_EQ(actual.size(), 3375);
    EXPECT_EQ((actual.array() != expected.array()).count(), 0) << "missing " << missing;
  }
}

TEST_F(PaperLayoutPathsTest, InfoGainEqualsTheOtherPathsAlongAnEpisode) {
  const core::ComponentLayout& layout = *model_.model.layout;
  core::GenerativeModel general = model_.model;
  general.layout = nullptr;
  const core::AgentOptions options = MakeAgentOptions(scenario_.agent);
  const double threshold = core::InfoGainThreshold();
  core::Rng rng(0);
  core::AgentBeliefs beliefs;
  core::Observation obs = FirstObservation();
  int fewer = 0;
  int checks = 0;
  std::size_t first_logs = 0;  // the first decision's logarithms, with and without representatives
  std::size_t first_all_logs = 0;
  for (int t = 0; t < 6; ++t) {
    const core::Decision decision = core::Decide(model_.model, options, beliefs, obs, rng);
    std::vector<Eigen::VectorXd> predicted = {decision.qs[0]};
    for (const core::SparseMatrix& b : model_.model.B[0])
      predicted.emplace_back(b * decision.qs[0]);
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      SCOPED_TRACE("decision " + std::to_string(t) + " belief " + std::to_string(i));
      const core::JointSupport joint = Support(predicted[i]);
      const double gain = core::StatesInfoGain(model_.model, joint);
      const double tolerance = 1e-12 * std::max(1.0, std::abs(gain));
      const double expected_log_likelihood = ExpectedLogLikelihood(layout, joint);
      EXPECT_NEAR(
          gain,
          expected_log_likelihood - li::ContractedOutcomeNegativeEntropy(layout, joint, threshold),
          tolerance);
      li::OutcomeClasses classes;
      li::CountOutcomeClasses(layout, joint, threshold, classes);
      li::ClassRepresentatives representatives;
      li::FindClassRepresentatives(layout, joint, threshold, classes, representatives);
      std::size_t logs = 0;
      std::size_t all_logs = 0;
      const double former =
          li::test::ReferenceClassNegativeEntropy(layout, joint, threshold, classes);
      EXPECT_EQ(li::ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, &representatives,
                                                &logs),
                former);
      EXPECT_EQ(
          li::ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, nullptr, &all_logs),
          former);
      EXPECT_NEAR(gain, expected_log_likelihood - former, tolerance);
      if (logs * 2 < all_logs) ++fewer;
      if (t == 0) {
        first_logs += logs;
        first_all_logs += all_logs;
      }
      if (t == 0) {
        EXPECT_NEAR(gain, core::StatesInfoGain(general, joint), tolerance);
      }
      ++checks;
    }
    beliefs = core::Remember(decision, decision.action);
    obs = MostLikelyObservation(layout, predicted[decision.joint_action + 1]);
  }
  EXPECT_EQ(checks, 6 * 21);
  // the wide beliefs of the first two decisions need less than half the logarithms
  EXPECT_GE(fewer, 2 * 21);
  RecordProperty("first_decision_logarithms", std::to_string(first_logs));
  RecordProperty("first_decision_logarithms_without_representatives",
                 std::to_string(first_all_logs));
}

}  // namespace
}  // namespace ecaif::scenarios
