#include "sim/ik.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/arm.h"
#include "tests/sim/planning_test_util.h"

namespace ecaif::sim {
namespace {

constexpr char kArmModel[] = "tests/testdata/planning_arm.xml";

using Matrix3Row = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

class IkTest : public testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = Load(kArmModel);
    ASSERT_NE(model_, nullptr);
    data_ = MakeData(*model_);
    arm_ = MakeArmSpec(*model_, {"j1", "j2", "j3", "j4", "j5", "j6"}, "tcp");
    // the splitter wall is for the planner's no-path test
    const int splitter = mj_name2id(model_.get(), mjOBJ_GEOM, "splitter");
    model_->geom_contype[splitter] = 0;
    model_->geom_conaffinity[splitter] = 0;
  }

  // pose of the tcp in the current kinematics of data_
  Eigen::Vector3d SitePosition() const {
    return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * arm_.site_id);
  }
  Eigen::Matrix3d SiteRotation() const {
    return Eigen::Map<const Matrix3Row>(data_->site_xmat + 9 * arm_.site_id);
  }

  testing::ModelPtr model_{nullptr, mj_deleteModel};
  testing::DataPtr data_{nullptr, mj_deleteData};
  ArmSpec arm_;
};

TEST_F(IkTest, ArmSpecReadsAddressesLimitsAndBodies) {
  EXPECT_EQ(arm_.size(), 6);
  EXPECT_EQ(arm_.qpos_adr.front(), 0);
  EXPECT_DOUBLE_EQ(arm_.q_min[0], -3.0);
  EXPECT_DOUBLE_EQ(arm_.q_max[2], 2.6);
  // link1 .. hand move with the arm; the base and the object do not
  EXPECT_EQ(arm_.body_ids.size(), 6u);
  const int base = mj_name2id(model_.get(), mjOBJ_BODY, "base");
  const int object = mj_name2id(model_.get(), mjOBJ_BODY, "object");
  for (int b : arm_.body_ids) {
    EXPECT_NE(b, base);
    EXPECT_NE(b, object);
  }
  EXPECT_THROW(MakeArmSpec(*model_, {"j1", "nope"}, "tcp"), std::invalid_argument);
  EXPECT_THROW(MakeArmSpec(*model_, {"j1"}, "no_site"), std::invalid_argument);
  EXPECT_THROW(MakeArmSpec(*model_, {"object_free"}, "tcp"), std::invalid_argument);
  EXPECT_THROW(MakeArmSpec(*model_, {}, "tcp"), std::invalid_argument);
}

TEST_F(IkTest, TopDownRotationPointsToolZDown) {
  for (double yaw : {0.0, 0.7, -2.0}) {
    const Eigen::Matrix3d R = TopDownRotation(yaw);
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((R.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-12);
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), yaw, 1e-12);
  }
}

// the Jacobian columns the IK uses (mj_jacSite at the arm's dof addresses) against central
// finite differences of the site pose
TEST_F(IkTest, SiteJacobianMatchesFiniteDifferences) {
  Eigen::VectorXd q(6);
  q << 0.3, -0.8, 1.1, 0.5, -0.7, 0.9;
  SetArmConfiguration(arm_, q, *data_);
  mj_kinematics(model_.get(), data_.get());
  mj_comPos(model_.get(), data_.get());
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, model_->nv);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacr(3, model_->nv);
  mj_jacSite(model_.get(), data_.get(), jacp.data(), jacr.data(), arm_.site_id);
  const double h = 1e-6;
  for (int i = 0; i < arm_.size(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    SetArmConfiguration(arm_, qp, *data_);
    mj_kinematics(model_.get(), data_.get());
    const Eigen::Vector3d pp = SitePosition();
    const Eigen::Matrix3d Rp = SiteRotation();
    SetArmConfiguration(arm_, qm, *data_);
    mj_kinematics(model_.get(), data_.get());
    const Eigen::Vector3d pm = SitePosition();
    const Eigen::Matrix3d Rm = SiteRotation();
    const Eigen::Vector3d dp = (pp - pm) / (2 * h);
    const Eigen::AngleAxisd aa(Rp * Rm.transpose());
    const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * h);
    EXPECT_NEAR((dp - jacp.col(arm_.dof_adr[i])).norm(), 0, 1e-6) << "joint " << i;
    EXPECT_NEAR((w - jacr.col(arm_.dof_adr[i])).norm(), 0, 1e-6) << "joint " << i;
  }
}

TEST_F(IkTest, ConvergesToReachableTopDownPosesWithinLimits) {
  std::mt19937_64 rng(42);
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  int solved = 0;
  const std::vector<Eigen::Vector3d> targets = {
      {0.4, -0.3, 0.1}, {0.3, 0.3, 0.15}, {-0.3, 0.2, 0.1}, {0.0, -0.5, 0.2}, {0.45, 0.2, 0.25}};
  for (const Eigen::Vector3d& p_WT : targets) {
    for (double yaw : {0.0, 1.0}) {
      const IkResult r = SolveTopDownIk(*model_, *data_, arm_, {p_WT, yaw}, seed, rng);
      ASSERT_EQ(r.status, IkStatus::kOk) << p_WT.transpose() << " yaw " << yaw << ": "
                                         << IkStatusName(r.status) << " " << r.collision;
      ++solved;
      EXPECT_TRUE(WithinLimits(arm_, r.q));
      // the scratch data holds the solution: check the pose itself
      SetArmConfiguration(arm_, r.q, *data_);
      mj_kinematics(model_.get(), data_.get());
      EXPECT_LT((SitePosition() - p_WT).norm(), 1e-3);
      const Eigen::AngleAxisd aa(TopDownRotation(r.yaw) * SiteRotation().transpose());
      EXPECT_LT(aa.angle(), M_PI / 180);
      // the reached yaw is the asked one or the symmetric one
      EXPECT_NEAR(std::abs(std::cos(r.yaw - yaw)), 1.0, 1e-9);
    }
  }
  EXPECT_EQ(solved, 10);
}

TEST_F(IkTest, RespectsTightenedJointLimits) {
  // limit the elbow to positive bends: every solution must bend it that way
  ArmSpec arm = arm_;
  arm.q_min[2] = 0.3;
  std::mt19937_64 rng(3);
  const IkResult r =
      SolveTopDownIk(*model_, *data_, arm, {{0.4, -0.3, 0.1}, 0.0}, Eigen::VectorXd::Zero(6), rng);
  ASSERT_EQ(r.status, IkStatus::kOk) << IkStatusName(r.status);
  EXPECT_GE(r.q[2], 0.3);
  EXPECT_TRUE(WithinLimits(arm, r.q));
}

TEST_F(IkTest, ReportsOutOfLimitsWhenOnlyAnUnlimitedArmReaches) {
  // the base may only turn to [0.5, 0.6] rad: the point on +x needs about 0 (or pi)
  ArmSpec arm = arm_;
  arm.q_min[0] = 0.5;
  arm.q_max[0] = 0.6;
  arm.q_min[1] = 0.0;
  std::mt19937_64 rng(5);
  IkOptions options;
  options.yaw_symmetric = false;
  const IkResult r = SolveTopDownIk(*model_, *data_, arm, {{0.45, 0.0, 0.2}, 0.0},
                                    Eigen::VectorXd::Zero(6), rng, options);
  EXPECT_EQ(r.status, IkStatus::kOutOfLimits) << IkStatusName(r.status);
}

TEST_F(IkTest, UnreachablePointDoesNotConverge) {
  std::mt19937_64 rng(1);
  IkOptions options;
  options.max_restarts = 5;
  const IkResult r = SolveTopDownIk(*model_, *data_, arm_, {{1.5, 0.0, 0.1}, 0.0},
                                    Eigen::VectorXd::Zero(6), rng, options);
  EXPECT_EQ(r.status, IkStatus::kNotConverged);
  EXPECT_GT(r.position_error, 0.1);
  EXPECT_TRUE(WithinLimits(arm_, r.q));
}

TEST_F(IkTest, GraspPoseCollidesUnlessPadContactsAreAllowed) {
  // the pads (2.8 cm from the tcp) squeeze the 5 cm cube by 2 mm at a grasp pose
  const int object = mj_name2id(model_.get(), mjOBJ_BODY, "object");
  const int hand = mj_name2id(model_.get(), mjOBJ_BODY, "hand");
  const Eigen::Vector3d p_WO = Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * object);
  std::mt19937_64 rng(11);
  IkOptions options;
  options.max_restarts = 6;
  const IkResult blocked =
      SolveTopDownIk(*model_, *data_, arm_, {p_WO, 0.0}, Eigen::VectorXd::Zero(6), rng, options);
  EXPECT_EQ(blocked.status, IkStatus::kInCollision);
  EXPECT_NE(blocked.collision.find("object_geom"), std::string::npos) << blocked.collision;

  options.allowed_contacts = {{hand, object}};
  const IkResult grasp =
      SolveTopDownIk(*model_, *data_, arm_, {p_WO, 0.0}, Eigen::VectorXd::Zero(6), rng, options);
  EXPECT_EQ(grasp.status, IkStatus::kOk) << grasp.collision;
}

TEST_F(IkTest, PoseInsideTheWallIsInCollision) {
  std::mt19937_64 rng(2);
  IkOptions options;
  options.max_restarts = 4;
  const IkResult r = SolveTopDownIk(*model_, *data_, arm_, {{0.4, 0.0, 0.2}, 0.0},
                                    Eigen::VectorXd::Zero(6), rng, options);
  EXPECT_EQ(r.status, IkStatus::kInCollision);
}

TEST_F(IkTest, SameSeedGivesTheSameSolution) {
  const TopDownPose X_WT{{0.3, -0.35, 0.12}, 0.4};
  const Eigen::VectorXd seed = Eigen::VectorXd::Constant(6, 2.0);
  std::mt19937_64 rng_a(99);
  std::mt19937_64 rng_b(99);
  const IkResult a = SolveTopDownIk(*model_, *data_, arm_, X_WT, seed, rng_a);
  const IkResult b = SolveTopDownIk(*model_, *data_, arm_, X_WT, seed, rng_b);
  ASSERT_EQ(a.status, IkStatus::kOk);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.attempts, b.attempts);
}

TEST_F(IkTest, RejectsBadInput) {
  std::mt19937_64 rng(0);
  EXPECT_THROW(SolveTopDownIk(*model_, *data_, arm_, {}, Eigen::VectorXd::Zero(5), rng),
               std::invalid_argument);
  IkOptions options;
  options.step = 0.0;
  EXPECT_THROW(SolveTopDownIk(*model_, *data_, arm_, {}, Eigen::VectorXd::Zero(6), rng, options),
               std::invalid_argument);
  options = {};
  options.allowed_contacts = {{0, 1000}};
  EXPECT_THROW(SolveTopDownIk(*model_, *data_, arm_, {{0.4, -0.3, 0.1}, 0.0},
                              Eigen::VectorXd::Zero(6), rng, options),
               std::invalid_argument);
}

}  // namespace
}  // namespace ecaif::sim
