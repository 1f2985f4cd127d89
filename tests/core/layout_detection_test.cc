// Finding the component layout from A: structured random models (the sizes found, or finer ones
// that fit as exactly), models without the structure, the size bound, and every pymdp fixture
// run through the layout the model-file reader detects.

#include <random>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "core/agent.h"
#include "core/component_layout.h"
#include "core/layout_detection.h"
#include "io/model_file.h"

namespace ecaif::core {
namespace {

// A one-factor model over the product of `sizes` whose modality m reads component m through a
// random column-stochastic num_obs[m] x sizes[m] matrix with distinct columns (strictly
// positive entries), or a noisy identity when `noisy_identity`. B is one identity control.
GenerativeModel ProductModel(const std::vector<int>& sizes, const std::vector<int>& num_obs,
                             bool noisy_identity, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.05, 1.0);
  GenerativeModel model;
  const auto joint = static_cast<int>(NumJointStates(sizes));
  model.num_states = {joint};
  model.num_obs = num_obs;
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    Eigen::MatrixXd a(num_obs[m], sizes[m]);
    for (int k = 0; k < sizes[m]; ++k) {
      for (int o = 0; o < num_obs[m]; ++o) {
        a(o, k) = noisy_identity ? (o == k ? 0.9 : 0.1 / (num_obs[m] - 1)) : uniform(rng);
      }
      a.col(k) /= a.col(k).sum();
    }
    Eigen::MatrixXd full(num_obs[m], joint);
    for (int s = 0; s < joint; ++s) full.col(s) = a.col(StateTuple(sizes, s)[m]);
    model.A.push_back(ToSparse(full));
    model.C.push_back(Eigen::VectorXd::Zero(num_obs[m]));
  }
  model.B = {{ToSparse(Eigen::MatrixXd::Identity(joint, joint))}};
  model.D = {Eigen::VectorXd::Constant(joint, 1.0 / joint)};
  ValidateModel(model);
  return model;
}

TEST(LayoutDetectionTest, FindsTheSizesOfAProductModel) {
  std::mt19937_64 rng(3);
  for (const std::vector<int>& sizes :
       std::vector<std::vector<int>>{{15, 15, 15}, {4, 6}, {2, 3, 5, 2}, {7}, {6, 4}}) {
    const GenerativeModel model = ProductModel(sizes, sizes, sizes.size() % 2 == 1, rng);
    const std::optional<std::vector<int>> found = DetectComponentSizes(model);
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(*found, sizes);
    const auto layout = DetectComponentLayout(model);
    ASSERT_NE(layout, nullptr);
    EXPECT_EQ(layout->sizes, sizes);
  }
}

TEST(LayoutDetectionTest, SeparateFactorsAreDigitsOfTheJointIndex) {
  // the same A over two factors 4 x 6: the flat joint index is the same mixed-radix number
  std::mt19937_64 rng(5);
  GenerativeModel model = ProductModel({4, 6}, {3, 5}, false, rng);
  model.num_states = {4, 6};
  model.B = {{ToSparse(Eigen::MatrixXd::Identity(4, 4))},
             {ToSparse(Eigen::MatrixXd::Identity(6, 6))}};
  model.D = {Eigen::VectorXd::Constant(4, 0.25), Eigen::VectorXd::Constant(6, 1.0 / 6)};
  ValidateModel(model);
  EXPECT_EQ(DetectComponentSizes(model), (std::vector<int>{4, 6}));
}

TEST(LayoutDetectionTest, AModalitySeeingTwoValuesAlikeGetsAFinerDigitThatFitsAsExactly) {
  // modality 1 reads component 1 (size 6) but cannot tell value k from k + 3: its digit is 3,
  // and modality 0 takes the rest (8 = 4 x 2), a layout MakeComponentLayout accepts
  std::mt19937_64 rng(11);
  GenerativeModel model = ProductModel({4, 6}, {4, 6}, false, rng);
  Eigen::MatrixXd a1 = Eigen::MatrixXd(model.A[1]);
  for (int s = 0; s < 24; ++s) a1.col(s) = a1.col(s - (s % 6) + (s % 3));
  model.A[1] = ToSparse(a1);
  model.num_obs[1] = 6;
  EXPECT_EQ(DetectComponentSizes(model), (std::vector<int>{8, 3}));
  EXPECT_NE(DetectComponentLayout(model), nullptr);
}

TEST(LayoutDetectionTest, AModalityReadingNothingGetsSizeOne) {
  std::mt19937_64 rng(13);
  GenerativeModel model = ProductModel({5, 3}, {5, 3}, false, rng);
  // a third modality with the same column everywhere
  model.num_obs.push_back(2);
  Eigen::MatrixXd flat(2, 15);
  flat.row(0).setConstant(0.25);
  flat.row(1).setConstant(0.75);
  model.A.push_back(ToSparse(flat));
  model.C.push_back(Eigen::VectorXd::Zero(2));
  EXPECT_EQ(DetectComponentSizes(model), (std::vector<int>{5, 3, 1}));
}

TEST(LayoutDetectionTest, NoLayoutWhenModalitiesReadOverlappingDigits) {
  std::mt19937_64 rng(17);
  GenerativeModel model = ProductModel({4, 6}, {4, 6}, false, rng);
  // modality 0 now reads the whole joint state, so modality 1 has nothing of its own to read
  std::uniform_real_distribution<double> uniform(0.05, 1.0);
  Eigen::MatrixXd a0(4, 24);
  for (int s = 0; s < 24; ++s) {
    for (int o = 0; o < 4; ++o) a0(o, s) = uniform(rng);
    a0.col(s) /= a0.col(s).sum();
  }
  model.A[0] = ToSparse(a0);
  EXPECT_FALSE(DetectComponentSizes(model).has_value());
  EXPECT_EQ(DetectComponentLayout(model), nullptr);
  // and in the reverse order: the last modality reads the whole joint state
  std::swap(model.A[0], model.A[1]);
  std::swap(model.num_obs[0], model.num_obs[1]);
  EXPECT_FALSE(DetectComponentSizes(model).has_value());
}

TEST(LayoutDetectionTest, RefusesALayoutAboveTheEntryBound) {
  std::mt19937_64 rng(19);
  const GenerativeModel model = ProductModel({6, 5}, {6, 5}, true, rng);
  // 6 x 6 + 5 x 5 = 61 entries
  EXPECT_NE(DetectComponentLayout(model, 61), nullptr);
  EXPECT_EQ(DetectComponentLayout(model, 60), nullptr);
}

constexpr double kTolerance = 1e-9;

void ExpectNear(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected,
                const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], kTolerance) << what << "[" << i << "]";
  }
}

// (fixture name, planner, the layout the reader should detect; empty: none)
using DetectedCase = std::tuple<std::string, PlannerKind, std::vector<int>>;
class DetectedFixtureTest : public testing::TestWithParam<DetectedCase> {};

TEST_P(DetectedFixtureTest, ReproducesPymdpThroughTheDetectedLayout) {
  const auto& [name, planner, sizes] = GetParam();
  const io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/" + name + ".json");
  if (sizes.empty()) {
    ASSERT_EQ(file.model.layout, nullptr);
  } else {
    ASSERT_NE(file.model.layout, nullptr);
    EXPECT_EQ(file.model.layout->sizes, sizes);
  }
  AgentOptions options = file.options;
  options.planner.kind = planner;
  Rng rng(0);
  AgentBeliefs beliefs;
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const io::ModelFileStep& step = file.steps[k];
    const Decision decision = Decide(file.model, options, beliefs, step.obs, rng);
    ASSERT_EQ(decision.qs.size(), step.qs->size());
    for (std::size_t f = 0; f < decision.qs.size(); ++f) {
      ExpectNear(decision.qs[f], (*step.qs)[f], "qs");
    }
    ExpectNear(decision.policies.G, *step.G, "G");
    ExpectNear(decision.policies.q_pi, *step.q_pi, "q_pi");
    EXPECT_EQ(decision.action, *step.action);
    beliefs = Remember(decision, *step.action);
  }
}

// Every fixture with the layout its A has: the world models' components, the one component of
// a one-modality model, none for the random and T-maze models (a modality reads several digits).
std::vector<DetectedCase> DetectedCases() {
  const std::vector<std::pair<std::string, std::vector<int>>> fixtures = {
      {"random_1f_L1", {4}},
      {"random_1f_L2", {5}},
      {"random_2f_L2_noinfogain", {}},
      {"random_3f_L2", {}},
      {"tmaze_L2", {}},
      {"world_baseline_ur5e_P12_L2", {11, 12}},
      {"world_ecaif_P5_L1", {15, 15, 15}},
      {"random_3f_L1_manyiter", {}},
      {"world_ecaif_P5_L1_noisyA", {15, 15, 15}}};
  std::vector<DetectedCase> cases;
  for (const auto& [name, sizes] : fixtures) {
    for (PlannerKind planner : {PlannerKind::kEnumerate, PlannerKind::kTree}) {
      cases.emplace_back(name, planner, sizes);
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Pymdp, DetectedFixtureTest, testing::ValuesIn(DetectedCases()),
                         [](const testing::TestParamInfo<DetectedCase>& info) {
                           return std::get<0>(info.param) + "_" +
                                  PlannerName(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace ecaif::core
