#include "core/generative_model.h"

#include <gtest/gtest.h>

#include "core/inference.h"

namespace ecaif::core {
namespace {

// A valid two-factor model: factor sizes 2 and 3, one modality of 2 observations.
GenerativeModel TinyModel() {
  GenerativeModel model;
  model.num_states = {2, 3};
  model.num_obs = {2};
  Eigen::MatrixXd a(2, 6);
  a << 0.9, 0.8, 0.5, 0.1, 0.2, 0.5, 0.1, 0.2, 0.5, 0.9, 0.8, 0.5;
  model.A = {ToSparse(a)};
  model.B = {{ToSparse(Eigen::MatrixXd::Identity(2, 2))},
             {ToSparse(Eigen::MatrixXd::Identity(3, 3)),
              ToSparse(Eigen::MatrixXd::Constant(3, 3, 1.0 / 3))}};
  model.C = {Eigen::Vector2d(0.0, 1.0)};
  model.D = {Eigen::Vector2d(0.5, 0.5), Eigen::Vector3d(0.2, 0.3, 0.5)};
  return model;
}

TEST(GenerativeModelTest, AcceptsAValidModel) { EXPECT_NO_THROW(ValidateModel(TinyModel())); }

TEST(GenerativeModelTest, FlatIndexRoundTripsInCOrder) {
  const std::vector<int> sizes = {3, 4, 2};
  EXPECT_EQ(FlatIndex(sizes, {1, 2, 1}), 1u * 8 + 2u * 2 + 1u);
  for (std::size_t flat = 0; flat < NumJointStates(sizes); ++flat) {
    EXPECT_EQ(FlatIndex(sizes, StateTuple(sizes, flat)), flat);
  }
}

TEST(GenerativeModelTest, RejectsAColumnThatDoesNotSumToOne) {
  GenerativeModel model = TinyModel();
  model.B[1][1].coeffRef(0, 2) = 0.5;
  try {
    ValidateModel(model);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("B[1][1]: column 2 sums to"), std::string::npos)
        << e.what();
  }
}

TEST(GenerativeModelTest, RejectsWrongShapesAndNegativeEntries) {
  GenerativeModel wrong_shape = TinyModel();
  wrong_shape.A[0] = ToSparse(Eigen::MatrixXd::Constant(2, 5, 0.5));
  EXPECT_THROW(ValidateModel(wrong_shape), std::invalid_argument);

  GenerativeModel negative = TinyModel();
  negative.D[0] = Eigen::Vector2d(1.5, -0.5);
  EXPECT_THROW(ValidateModel(negative), std::invalid_argument);

  GenerativeModel wrong_c = TinyModel();
  wrong_c.C[0] = Eigen::Vector3d::Zero();
  EXPECT_THROW(ValidateModel(wrong_c), std::invalid_argument);
}

TEST(GenerativeModelTest, RejectsObservationsOutOfRange) {
  const GenerativeModel model = TinyModel();
  EXPECT_NO_THROW(ValidateObservation(model, {1}));
  EXPECT_NO_THROW(ValidateObservation(model, {kMissingObservation}));
  EXPECT_THROW(ValidateObservation(model, {2}), std::invalid_argument);
  EXPECT_THROW(ValidateObservation(model, {0, 0}), std::invalid_argument);
}

TEST(InferenceTest, MissingObservationLeavesThePrior) {
  const GenerativeModel model = TinyModel();
  const Belief qs = InferStates(model, {kMissingObservation}, model.D);
  // a flat likelihood: every factor's posterior equals its prior (up to the 1e-16 of the log)
  for (std::size_t f = 0; f < qs.size(); ++f) {
    for (Eigen::Index s = 0; s < qs[f].size(); ++s) EXPECT_NEAR(qs[f][s], model.D[f][s], 1e-12);
  }
}

TEST(InferenceTest, PosteriorsAreNormalised) {
  const GenerativeModel model = TinyModel();
  for (int o = 0; o < 2; ++o) {
    const Belief qs = InferStates(model, {o}, model.D);
    for (const auto& q : qs) {
      EXPECT_NEAR(q.sum(), 1.0, 1e-12);
      EXPECT_GE(q.minCoeff(), 0.0);
    }
  }
}

TEST(GenerativeModelTest, SameNonzeroColumnsComparesRowsAndValuesNotStoredZeros) {
  Eigen::MatrixXd a(3, 2);
  a << 0.5, 0.5, 0.0, 0.0, 0.5, 0.5;
  Eigen::MatrixXd b(3, 3);
  b << 0.0, 0.5, 0.5, 1.0, 0.0, 0.0, 0.0, 0.5, 0.5 + 1e-16;
  const SparseMatrix sa = ToSparse(a);
  SparseMatrix sb = ToSparse(b);
  EXPECT_TRUE(SameNonzeroColumns(sa, 0, sa, 1));
  EXPECT_TRUE(SameNonzeroColumns(sa, 0, sb, 1));
  EXPECT_FALSE(SameNonzeroColumns(sa, 0, sb, 0));  // other rows
  EXPECT_FALSE(SameNonzeroColumns(sa, 1, sb, 2));  // one value differs in its last bits
  sb.coeffRef(1, 1) = 0.0;                         // a stored zero counts as absent
  EXPECT_TRUE(SameNonzeroColumns(sb, 1, sa, 0));
}

}  // namespace
}  // namespace ecaif::core
