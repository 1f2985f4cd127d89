// The reach facts of scenarios/data/paper.yaml hold in models/scene.xml: for every robot, every
// posture of the other robot and every grid point, IK finds a collision-free top-down grasp pose
// exactly when the point is in the robot's reach set, not in the keep-out that the other robot's
// posture casts on it, and inside the robot's configured safety zone (if the scenario has one).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "sim/arm.h"
#include "sim/ik.h"
#include "tests/sim/planning_test_util.h"

namespace ecaif::sim {
namespace {

constexpr char kScenario[] = "scenarios/data/paper.yaml";
constexpr char kScene[] = "models/scene.xml";

struct GridPoint {
  std::string name;
  double x = 0;
  double y = 0;
};

// the parts of a robot's scenario entry and model that this test needs
struct Robot {
  std::string name;
  std::string prefix;  // model name prefix: "ur5e", "cobotta"
  std::set<std::string> reach;
  std::vector<std::string> postures;
  // keep_out[posture][other robot] = points that posture forbids to the other robot
  std::map<std::string, std::map<std::string, std::set<std::string>>> keep_out;
  // rest joint configuration of each posture, rad (empty when the scenario gives none)
  std::map<std::string, std::vector<double>> posture_q;
  // configured safety zone: the tool may only go to x in [x_min, x_max], y in [y_min, y_max]
  double zone_x[2] = {-HUGE_VAL, HUGE_VAL};
  double zone_y[2] = {-HUGE_VAL, HUGE_VAL};
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class ReachTest : public testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = Load(kScene);
    ASSERT_NE(model_, nullptr);
    const YAML::Node root = YAML::LoadFile(std::string(ECAIF_SOURCE_DIR) + "/" + kScenario);
    table_z_ = root["grid"]["table_z"].as<double>();
    std::map<std::string, std::string> alias;
    for (const YAML::Node& p : root["grid"]["points"]) {
      GridPoint point{p["name"].as<std::string>(), p["xy"][0].as<double>(),
                      p["xy"][1].as<double>()};
      if (p["alias"]) alias[p["alias"].as<std::string>()] = point.name;
      points_.push_back(point);
    }
    auto canonical = [&](const std::string& n) { return alias.count(n) ? alias.at(n) : n; };
    for (const YAML::Node& r : root["robots"]) {
      Robot robot;
      robot.name = r["name"].as<std::string>();
      robot.prefix = Lower(robot.name);
      for (const YAML::Node& n : r["reach"]) robot.reach.insert(canonical(n.as<std::string>()));
      for (const YAML::Node& p : r["postures"]) {
        const std::string posture = p["name"].as<std::string>();
        robot.postures.push_back(posture);
        if (p["q"]) robot.posture_q[posture] = p["q"].as<std::vector<double>>();
        if (!p["keep_out"]) continue;
        for (const auto& entry : p["keep_out"]) {
          for (const YAML::Node& n : entry.second) {
            robot.keep_out[posture][entry.first.as<std::string>()].insert(
                canonical(n.as<std::string>()));
          }
        }
      }
      if (const YAML::Node zone = r["safety_zone"]) {
        if (zone["x_min"]) robot.zone_x[0] = zone["x_min"].as<double>();
        if (zone["x_max"]) robot.zone_x[1] = zone["x_max"].as<double>();
        if (zone["y_min"]) robot.zone_y[0] = zone["y_min"].as<double>();
        if (zone["y_max"]) robot.zone_y[1] = zone["y_max"].as<double>();
      }
      robots_.push_back(robot);
    }
    const int grasp = mj_name2id(model_.get(), mjOBJ_NUMERIC, "ecaif_grasp_height");
    ASSERT_GE(grasp, 0) << "scene has no <numeric name=\"ecaif_grasp_height\">";
    grasp_height_ = model_->numeric_data[model_->numeric_adr[grasp]];
  }

  // puts `robot` in `posture`: its scenario joints q, or else the keyframe "<robot>_<posture>"
  // (or "home" if the scene has none); everything else starts at the keyframe "home"
  void SetPosture(const Robot& robot, const std::string& posture, mjData& data) const {
    const int home = mj_name2id(model_.get(), mjOBJ_KEY, "home");
    const int key = mj_name2id(model_.get(), mjOBJ_KEY, (robot.prefix + "_" + posture).c_str());
    mj_resetDataKeyframe(model_.get(), &data, home);
    mj_forward(model_.get(), &data);
    const auto q = robot.posture_q.find(posture);
    if (q != robot.posture_q.end()) {
      const ArmSpec arm = MakeArmSpec(*model_, Joints(robot), robot.prefix + "_tcp");
      SetArmConfiguration(arm, Eigen::Map<const Eigen::VectorXd>(q->second.data(), 6), data);
    } else if (key >= 0) {
      mj_resetDataKeyframe(model_.get(), &data, key);
    }
  }

  // whether IK finds a collision-free top-down grasp of the object at `point` for `robot`,
  // with the other robot resting in `posture`
  // (the robot itself starts from its own posture `own`, if given)
  IkResult Grasp(const Robot& robot, const Robot& other, const std::string& posture,
                 const GridPoint& point, const std::string& own = "") const {
    testing::DataPtr data(mj_makeData(model_.get()), mj_deleteData);
    SetPosture(other, posture, *data);
    if (!own.empty()) {
      const auto q = robot.posture_q.find(own);
      if (q != robot.posture_q.end()) {
        const ArmSpec self = MakeArmSpec(*model_, Joints(robot), robot.prefix + "_tcp");
        SetArmConfiguration(self, Eigen::Map<const Eigen::VectorXd>(q->second.data(), 6), *data);
      }
    }
    const ArmSpec arm = MakeArmSpec(*model_, Joints(robot), robot.prefix + "_tcp");
    // the object rests at the point
    const int object = mj_name2id(model_.get(), mjOBJ_BODY, "object");
    const int qadr = model_->jnt_qposadr[model_->body_jntadr[object]];
    const int geom = model_->body_geomadr[object];
    data->qpos[qadr] = point.x;
    data->qpos[qadr + 1] = point.y;
    data->qpos[qadr + 2] = table_z_ + model_->geom_size[3 * geom + 2];
    IkOptions options;
    for (const char* side : {"_finger_left_link", "_finger_right_link"}) {
      options.allowed_contacts.emplace_back(
          mj_name2id(model_.get(), mjOBJ_BODY, (robot.prefix + side).c_str()), object);
    }
    const Eigen::VectorXd q_seed = GetArmConfiguration(arm, *data);
    std::mt19937_64 rng(1);
    IkResult best;
    // a two-finger grasp of the cube: pads on the x faces or on the y faces
    for (double yaw : {0.0, M_PI / 2}) {
      const IkResult r =
          SolveTopDownIk(*model_, *data, arm, {{point.x, point.y, table_z_ + grasp_height_}, yaw},
                         q_seed, rng, options);
      if (r.status == IkStatus::kOk) return r;
      if (yaw == 0.0 || r.status == IkStatus::kInCollision) best = r;
    }
    return best;
  }

  std::vector<std::string> Joints(const Robot& robot) const {
    if (robot.prefix == "ur5e") {
      return {"ur5e_shoulder_pan", "ur5e_shoulder_lift", "ur5e_elbow",
              "ur5e_wrist_1",      "ur5e_wrist_2",       "ur5e_wrist_3"};
    }
    std::vector<std::string> joints;
    for (int i = 1; i <= 6; ++i) joints.push_back(robot.prefix + "_j" + std::to_string(i));
    return joints;
  }

  const Robot& RobotNamed(const std::string& name) const {
    for (const Robot& r : robots_) {
      if (r.name == name) return r;
    }
    ADD_FAILURE() << "no robot " << name << " in " << kScenario;
    return robots_.front();
  }
  const GridPoint& Point(const std::string& name) const {
    for (const GridPoint& p : points_) {
      if (p.name == name) return p;
    }
    ADD_FAILURE() << "no point " << name << " in " << kScenario;
    return points_.front();
  }

  testing::ModelPtr model_{nullptr, mj_deleteModel};
  std::vector<GridPoint> points_;
  std::vector<Robot> robots_;
  double table_z_ = 0;
  double grasp_height_ = 0;
};

TEST_F(ReachTest, IkReachMatchesTheScenarioReachSetsAndKeepOuts) {
  ASSERT_EQ(robots_.size(), 2u);
  ASSERT_EQ(points_.size(), 15u);
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const Robot& robot = robots_[r];
    const Robot& other = robots_[1 - r];
    for (const std::string& posture : other.postures) {
      std::string row = robot.name + " (" + other.name + " " + posture + "):";
      for (const GridPoint& point : points_) {
        const auto keep = other.keep_out.find(posture);
        const bool kept_out = keep != other.keep_out.end() && keep->second.count(robot.name) &&
                              keep->second.at(robot.name).count(point.name);
        const bool in_zone = (point.x >= robot.zone_x[0] && point.x <= robot.zone_x[1] &&
                              point.y >= robot.zone_y[0] && point.y <= robot.zone_y[1]);
        const bool expected = robot.reach.count(point.name) && !kept_out;
        const IkResult ik = Grasp(robot, other, posture, point);
        const bool reached = ik.status == IkStatus::kOk && in_zone;
        row += " " + point.name + (reached ? "+" : "-");
        if (!reached) {
          std::printf("  %s %s %s: %s %.1f mm %s%s\n", robot.name.c_str(), posture.c_str(),
                      point.name.c_str(), IkStatusName(ik.status), ik.position_error * 1000,
                      in_zone ? "" : "(outside zone) ", ik.collision.c_str());
        }
        EXPECT_EQ(reached, expected)
            << robot.name << " at " << point.name << " with " << other.name << " " << posture
            << ": IK " << IkStatusName(ik.status) << " (position error " << ik.position_error * 1000
            << " mm" << (in_zone ? "" : ", outside safety zone") << ") " << ik.collision;
      }
      std::printf("%s\n", row.c_str());
    }
  }
}

// S2b: COBOTTA resting toward P14 makes P14 unreachable for UR5e without contact (the reason is
// the contact with COBOTTA, not kinematics), while COBOTTA, in that posture, still reaches P14 and
// Int (P3).
TEST_F(ReachTest, CobottaTowardP14BlocksUr5eAtP14ButStillReachesP14AndInt) {
  const Robot& ur5e = RobotNamed("UR5e");
  const Robot& cobotta = RobotNamed("COBOTTA");
  const IkResult away = Grasp(ur5e, cobotta, "away", Point("P14"));
  EXPECT_EQ(away.status, IkStatus::kOk) << away.collision;
  const IkResult toward = Grasp(ur5e, cobotta, "toward_P14", Point("P14"));
  EXPECT_EQ(toward.status, IkStatus::kInCollision);
  EXPECT_NE(toward.collision.find("cobotta"), std::string::npos) << toward.collision;
  EXPECT_LT(toward.position_error, 1e-3);
  for (const char* point : {"P14", "P3"}) {
    const IkResult r = Grasp(cobotta, ur5e, "rest", Point(point), "toward_P14");
    EXPECT_EQ(r.status, IkStatus::kOk) << point << ": " << r.collision;
  }
}

}  // namespace
}  // namespace ecaif::sim
