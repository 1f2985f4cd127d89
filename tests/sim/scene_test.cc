// Checks models/scene.xml against scenarios/data/paper.yaml: the grid sites, base poses and
// posture keyframes are the scenario's.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "sim/simulation.h"
#include "tests/sim/mujoco_fixture.h"
#include "tests/sim/paper_data.h"

namespace ecaif::sim {
namespace {

using SceneTest = MujocoTest;

TEST_F(SceneTest, GridSitesMatchTheScenario) {
  const PaperData paper = LoadPaperData();
  const YAML::Node root = YAML::LoadFile(RepoPath("scenarios/data/paper.yaml"));
  const double table_z = root["grid"]["table_z"].as<double>();
  Simulation simulation = Simulation::Load(RepoPath("models/scene.xml"));
  const mjModel& model = simulation.model();
  ASSERT_EQ(paper.grid.size(), 15u);
  for (const GridPoint& point : paper.grid) {
    const int site = mj_name2id(&model, mjOBJ_SITE, point.name.c_str());
    ASSERT_GE(site, 0) << point.name;
    EXPECT_NEAR(simulation.data().site_xpos[3 * site + 0], point.x, 1e-9) << point.name;
    EXPECT_NEAR(simulation.data().site_xpos[3 * site + 1], point.y, 1e-9) << point.name;
    EXPECT_NEAR(simulation.data().site_xpos[3 * site + 2], table_z, 1e-9) << point.name;
  }
  // the object starts at P7
  Simulation home = Simulation::Load(RepoPath("models/scene.xml"), "home");
  const Eigen::Vector2d p7 = paper.Xy("P7");
  EXPECT_NEAR(home.Observe().p_WO.x(), p7.x(), 1e-9);
  EXPECT_NEAR(home.Observe().p_WO.y(), p7.y(), 1e-9);
}

TEST_F(SceneTest, BasePosesAndPosturesMatchTheScenario) {
  const YAML::Node root = YAML::LoadFile(RepoPath("scenarios/data/paper.yaml"));
  Simulation simulation = Simulation::Load(RepoPath("models/scene.xml"));
  const mjModel& model = simulation.model();
  for (const YAML::Node& robot : root["robots"]) {
    const std::string prefix = robot["name"].as<std::string>() == "UR5e" ? "ur5e" : "cobotta";
    const int base = mj_name2id(&model, mjOBJ_BODY, (prefix + "_base").c_str());
    ASSERT_GE(base, 0);
    const auto xyz = robot["base"]["xyz"].as<std::vector<double>>();
    const auto rpy = robot["base"]["rpy"].as<std::vector<double>>();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(model.body_pos[3 * base + i], xyz[i], 1e-9);
    const double yaw = 2.0 * std::atan2(model.body_quat[4 * base + 3], model.body_quat[4 * base]);
    EXPECT_NEAR(yaw, rpy[2], 1e-4) << prefix;
    // the first posture is the rest posture of keyframe home; toward_P14 has its own keyframe
    for (const YAML::Node& posture : robot["postures"]) {
      const std::string name = posture["name"].as<std::string>();
      const std::string key = name == "toward_P14" ? "cobotta_toward_P14" : "home";
      const int k = mj_name2id(&model, mjOBJ_KEY, key.c_str());
      ASSERT_GE(k, 0) << key;
      const auto q = posture["q"].as<std::vector<double>>();
      const int adr = model.jnt_qposadr[mj_name2id(
          &model, mjOBJ_JOINT, (prefix == "ur5e" ? "ur5e_shoulder_pan" : "cobotta_j1"))];
      for (size_t j = 0; j < q.size(); ++j) {
        EXPECT_NEAR(model.key_qpos[k * model.nq + adr + j], q[j], 1e-9) << key << " joint " << j;
      }
    }
  }
}

}  // namespace
}  // namespace ecaif::sim
