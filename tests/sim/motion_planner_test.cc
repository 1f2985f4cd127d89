#include "sim/motion_planner.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/arm.h"
#include "sim/attached_object.h"
#include "sim/collision.h"
#include "sim/ik.h"
#include "tests/sim/planning_test_util.h"

namespace ecaif::sim {
namespace {

constexpr char kArmModel[] = "tests/testdata/planning_arm.xml";

class MotionPlannerTest : public testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = Load(kArmModel);
    ASSERT_NE(model_, nullptr);
    data_ = MakeData(*model_);
    arm_ = MakeArmSpec(*model_, {"j1", "j2", "j3", "j4", "j5", "j6"}, "tcp");
    EnableGeom("splitter", false);
    object_ = mj_name2id(model_.get(), mjOBJ_BODY, "object");
    hand_ = mj_name2id(model_.get(), mjOBJ_BODY, "hand");
  }

  void EnableGeom(const char* name, bool enabled) {
    const int id = mj_name2id(model_.get(), mjOBJ_GEOM, name);
    model_->geom_contype[id] = enabled ? 1 : 0;
    model_->geom_conaffinity[id] = enabled ? 1 : 0;
  }

  // a collision-free top-down configuration at p_WT (fails the test otherwise)
  Eigen::VectorXd Ik(const Eigen::Vector3d& p_WT, const IkOptions& options = {}) {
    std::mt19937_64 rng(17);
    const IkResult r =
        SolveTopDownIk(*model_, *data_, arm_, {p_WT, 0.0}, Eigen::VectorXd::Zero(6), rng, options);
    EXPECT_EQ(r.status, IkStatus::kOk)
        << p_WT.transpose() << ": " << IkStatusName(r.status) << " " << r.collision;
    return r.q;
  }

  // the mirror image of q in the arm's x-z plane (the arm is symmetric in it)
  static Eigen::VectorXd Mirror(Eigen::VectorXd q) {
    q[0] = -q[0];
    q[3] = -q[3];
    q[5] = -q[5];
    return q;
  }

  // checks q in a fresh data like the planner does, with an optional carried object
  bool Valid(const Eigen::VectorXd& q, const MotionPlanRequest& request) {
    testing::DataPtr data = MakeData(*model_);
    for (int i = 0; i < model_->nq; ++i) data->qpos[i] = request.qpos_world[i];
    SetArmConfiguration(arm_, q, *data);
    mj_kinematics(model_.get(), data.get());
    CollisionFilter filter;
    filter.checked_bodies = arm_.body_ids;
    if (request.carried) {
      PlaceAttachedObject(*model_, *data, arm_, *request.carried);
      mj_kinematics(model_.get(), data.get());
      filter.checked_bodies.push_back(request.carried->body_id);
    }
    filter.allowed_body_pairs = request.allowed_contacts;
    return WithinLimits(arm_, q) && !FindCollisionAfterKinematics(*model_, *data, filter);
  }

  MotionPlanRequest Request(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal) {
    MotionPlanRequest request;
    request.q_start = q_start;
    request.q_goal = q_goal;
    request.qpos_world = Eigen::Map<const Eigen::VectorXd>(data_->qpos, model_->nq);
    request.time_limit = 2.0;
    request.seed = 5;
    return request;
  }

  testing::ModelPtr model_{nullptr, mj_deleteModel};
  testing::DataPtr data_{nullptr, mj_deleteData};
  ArmSpec arm_;
  int object_ = -1;
  int hand_ = -1;
};

TEST_F(MotionPlannerTest, RegistryKnowsRrtConnectAndRejectsUnknownNames) {
  const std::vector<std::string> names = MotionPlannerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "rrt_connect"), names.end());
  EXPECT_EQ(MakeMotionPlanner("rrt_connect", *model_, arm_)->name(), "rrt_connect");
  EXPECT_THROW(MakeMotionPlanner("prm_star", *model_, arm_), std::invalid_argument);
  MotionPlannerOptions bad;
  bad.max_joint_step = 0;
  EXPECT_THROW(MakeMotionPlanner("rrt_connect", *model_, arm_, bad), std::invalid_argument);
}

TEST_F(MotionPlannerTest, FindsACollisionFreePathOverTheWall) {
  const Eigen::VectorXd q_start = Ik({0.4, -0.2, 0.1});
  const Eigen::VectorXd q_goal = Mirror(q_start);
  MotionPlannerOptions options;
  auto planner = MakeMotionPlanner("rrt_connect", *model_, arm_, options);
  const MotionPlanRequest request = Request(q_start, q_goal);
  // the straight line turns the arm through the wall
  ASSERT_TRUE(Valid(q_goal, request));
  ASSERT_FALSE(Valid(0.5 * (q_start + q_goal), request));
  const MotionPlanResult result = planner->Plan(request);
  ASSERT_EQ(result.status, PlanStatus::kSolved) << PlanStatusName(result.status);
  ASSERT_GE(result.waypoints.size(), 3u);
  EXPECT_EQ(result.dense_path.front(), q_start);
  EXPECT_EQ(result.dense_path.back(), q_goal);

  // every dense point valid, consecutive points close, and four points between each pair too
  for (std::size_t i = 0; i < result.dense_path.size(); ++i) {
    ASSERT_TRUE(Valid(result.dense_path[i], request)) << "dense point " << i;
    if (i == 0) continue;
    const Eigen::VectorXd& a = result.dense_path[i - 1];
    const Eigen::VectorXd& b = result.dense_path[i];
    EXPECT_LE((b - a).cwiseAbs().maxCoeff(), options.max_joint_step + 1e-12);
    for (int k = 1; k < 5; ++k) {
      ASSERT_TRUE(Valid(a + (b - a) * (k / 5.0), request)) << "segment " << i;
    }
  }
}

TEST_F(MotionPlannerTest, FreeStraightLineIsTakenWithoutASearch) {
  // two poses on the same side of the wall: the straight joint-space line between them is free
  const Eigen::VectorXd q_start = Ik({0.4, -0.2, 0.1});
  const Eigen::VectorXd q_goal = Ik({0.35, -0.25, 0.15});
  const MotionPlanRequest request = Request(q_start, q_goal);
  for (int k = 0; k <= 50; ++k) {
    ASSERT_TRUE(Valid(q_start + (q_goal - q_start) * (k / 50.0), request)) << k;
  }
  MotionPlannerOptions options;
  const MotionPlanResult line =
      MakeMotionPlanner("rrt_connect", *model_, arm_, options)->Plan(request);
  ASSERT_EQ(line.status, PlanStatus::kSolved);
  ASSERT_EQ(line.waypoints.size(), 2u);
  EXPECT_EQ(line.waypoints.front(), q_start);
  EXPECT_EQ(line.waypoints.back(), q_goal);
  EXPECT_EQ(line.dense_path.front(), q_start);
  EXPECT_EQ(line.dense_path.back(), q_goal);
  EXPECT_EQ(line.simplify_time, 0.0);
  for (std::size_t i = 1; i < line.dense_path.size(); ++i) {
    EXPECT_LE((line.dense_path[i] - line.dense_path[i - 1]).cwiseAbs().maxCoeff(),
              options.max_joint_step + 1e-12);
  }
  // without the shortcut the search runs and still ends at the goal
  options.try_straight_line = false;
  const MotionPlanResult searched =
      MakeMotionPlanner("rrt_connect", *model_, arm_, options)->Plan(request);
  ASSERT_EQ(searched.status, PlanStatus::kSolved);
  EXPECT_EQ(searched.dense_path.back(), q_goal);
}

TEST_F(MotionPlannerTest, SameSeedGivesTheSamePath) {
  const Eigen::VectorXd q_start = Ik({0.4, -0.2, 0.1});
  const MotionPlanRequest request = Request(q_start, Mirror(q_start));
  const MotionPlanResult a = MakeMotionPlanner("rrt_connect", *model_, arm_)->Plan(request);
  // another planner, and a plan with another seed in between, must not change the result
  auto planner = MakeMotionPlanner("rrt_connect", *model_, arm_);
  MotionPlanRequest other = request;
  other.seed = 6;
  ASSERT_EQ(planner->Plan(other).status, PlanStatus::kSolved);
  const MotionPlanResult b = planner->Plan(request);
  ASSERT_EQ(a.status, PlanStatus::kSolved);
  ASSERT_EQ(b.status, PlanStatus::kSolved);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]);
  EXPECT_EQ(a.dense_path.size(), b.dense_path.size());
}

TEST_F(MotionPlannerTest, NoPathAcrossTheSplitterWall) {
  // the shoulder may only lean forward, the base may not turn through the back: the full-height
  // splitter wall on +x cuts the free space in two
  EnableGeom("wall", false);
  EnableGeom("splitter", true);
  ArmSpec arm = arm_;
  arm.q_min[0] = -2.5;
  arm.q_max[0] = 2.5;
  arm.q_min[1] = 0.6;
  arm.q_max[1] = 1.6;
  Eigen::VectorXd q_start(6), q_goal(6);
  q_start << -1.2, 0.8, 1.2, 0.0, 1.0, 0.0;
  q_goal << 1.2, 0.8, 1.2, 0.0, 1.0, 0.0;
  MotionPlanRequest request = Request(q_start, q_goal);
  request.time_limit = 0.3;
  const MotionPlanResult result = MakeMotionPlanner("rrt_connect", *model_, arm)->Plan(request);
  EXPECT_EQ(result.status, PlanStatus::kNoPath) << result.message;
  EXPECT_TRUE(result.waypoints.empty());
  EXPECT_GE(result.planning_time, 0.25);
}

TEST_F(MotionPlannerTest, ReportsInvalidStartAndGoal) {
  const Eigen::VectorXd q_free = Ik({0.4, -0.2, 0.1});
  Eigen::VectorXd q_wall = q_free;
  {
    // a top-down pose with the hand inside the wall (IK without the collision check)
    std::mt19937_64 rng(1);
    IkOptions options;
    options.check_collision = false;
    const IkResult r = SolveTopDownIk(*model_, *data_, arm_, {{0.4, 0.0, 0.2}, 0.0},
                                      Eigen::VectorXd::Zero(6), rng, options);
    ASSERT_EQ(r.status, IkStatus::kOk);
    q_wall = r.q;
  }
  auto planner = MakeMotionPlanner("rrt_connect", *model_, arm_);
  MotionPlanResult r = planner->Plan(Request(q_wall, q_free));
  EXPECT_EQ(r.status, PlanStatus::kStartInvalid);
  EXPECT_NE(r.message.find("wall"), std::string::npos) << r.message;
  r = planner->Plan(Request(q_free, q_wall));
  EXPECT_EQ(r.status, PlanStatus::kGoalInvalid);
  Eigen::VectorXd q_out = q_free;
  q_out[2] = 3.0;
  r = planner->Plan(Request(q_out, q_free));
  EXPECT_EQ(r.status, PlanStatus::kStartInvalid);
  EXPECT_NE(r.message.find("j3"), std::string::npos) << r.message;
  EXPECT_THROW(planner->Plan(Request(q_free, Eigen::VectorXd::Zero(5))), std::invalid_argument);
}

TEST_F(MotionPlannerTest, PathKeepsTheToolInsideTheSafetyZone) {
  const Eigen::VectorXd q_start = Ik({0.4, -0.2, 0.1});
  MotionPlanRequest request = Request(q_start, Mirror(q_start));
  // the tool may not rise above 0.35 m: over the wall (0.4 m high) is forbidden, so the arm must
  // go around the wall's end near the base
  request.tool_zone_max.z() = 0.35;
  const MotionPlanResult result = MakeMotionPlanner("rrt_connect", *model_, arm_)->Plan(request);
  ASSERT_EQ(result.status, PlanStatus::kSolved) << result.message;
  testing::DataPtr data = MakeData(*model_);
  for (const Eigen::VectorXd& q : result.dense_path) {
    SetArmConfiguration(arm_, q, *data);
    mj_kinematics(model_.get(), data.get());
    ASSERT_LE(data->site_xpos[3 * arm_.site_id + 2], 0.35);
  }
  request.tool_zone_max.z() = 0.05;
  const MotionPlanResult outside = MakeMotionPlanner("rrt_connect", *model_, arm_)->Plan(request);
  EXPECT_EQ(outside.status, PlanStatus::kStartInvalid);
  EXPECT_NE(outside.message.find("safety zone"), std::string::npos) << outside.message;
}

TEST_F(MotionPlannerTest, OtherBodiesStayWhereTheWorldPutsThem) {
  // the object moved to the goal's hand position blocks the goal
  const Eigen::VectorXd q_start = Ik({0.4, -0.2, 0.1});
  const Eigen::VectorXd q_goal = Ik({0.3, 0.3, 0.12});
  MotionPlanRequest request = Request(q_start, q_goal);
  const int adr = model_->jnt_qposadr[model_->body_jntadr[object_]];
  request.qpos_world.segment<3>(adr) << 0.3, 0.3, 0.12;
  const MotionPlanResult r = MakeMotionPlanner("rrt_connect", *model_, arm_)->Plan(request);
  EXPECT_EQ(r.status, PlanStatus::kGoalInvalid);
  EXPECT_NE(r.message.find("object_geom"), std::string::npos) << r.message;
}

TEST_F(MotionPlannerTest, CarriedObjectIsCheckedAndCarriedAlongThePath) {
  // the object hangs 10 cm under the tcp: above the wall's top the hand is free, the object not
  AttachedObject carried;
  carried.body_id = object_;
  carried.qpos_adr = model_->jnt_qposadr[model_->body_jntadr[object_]];
  carried.p_TO = Eigen::Vector3d(0, 0, 0.1);
  const Eigen::VectorXd q_over = Ik({0.4, 0.0, 0.45});
  const Eigen::VectorXd q_start = Ik({0.4, -0.25, 0.25});
  const Eigen::VectorXd q_goal = Mirror(q_start);
  auto planner = MakeMotionPlanner("rrt_connect", *model_, arm_);
  MotionPlanRequest request = Request(q_over, q_goal);
  EXPECT_EQ(planner->Plan(request).status, PlanStatus::kSolved);
  request.carried = carried;
  const MotionPlanResult over = planner->Plan(request);
  EXPECT_EQ(over.status, PlanStatus::kStartInvalid);
  EXPECT_NE(over.message.find("object_geom"), std::string::npos) << over.message;

  request.q_start = q_start;
  const MotionPlanResult result = planner->Plan(request);
  ASSERT_EQ(result.status, PlanStatus::kSolved);
  for (std::size_t i = 0; i < result.dense_path.size(); ++i) {
    ASSERT_TRUE(Valid(result.dense_path[i], request)) << "dense point " << i;
  }
}

TEST_F(MotionPlannerTest, AttachObjectRecordsThePoseInTheToolFrame) {
  IkOptions grasp;
  grasp.allowed_contacts = {{hand_, object_}};
  const Eigen::VectorXd q = Ik({0.4, -0.3, 0.025}, grasp);
  SetArmConfiguration(arm_, q, *data_);
  mj_kinematics(model_.get(), data_.get());
  const AttachedObject attached = AttachObject(*model_, *data_, arm_, "object");
  EXPECT_LT(attached.p_TO.norm(), 1e-3);  // the tcp sits at the cube's centre
  EXPECT_THROW(AttachObject(*model_, *data_, arm_, "hand"), std::invalid_argument);
  EXPECT_THROW(AttachObject(*model_, *data_, arm_, "nothing"), std::invalid_argument);
  // moving the hand and re-placing the object keeps X_TO
  Eigen::VectorXd q2 = q;
  q2[0] += 0.3;
  SetArmConfiguration(arm_, q2, *data_);
  mj_kinematics(model_.get(), data_.get());
  PlaceAttachedObject(*model_, *data_, arm_, attached);
  mj_kinematics(model_.get(), data_.get());
  const Eigen::Vector3d p_WT =
      Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * arm_.site_id);
  const Eigen::Vector3d p_WO = Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * object_);
  EXPECT_LT((p_WT - p_WO).norm(), 1e-3);
}

}  // namespace
}  // namespace ecaif::sim
