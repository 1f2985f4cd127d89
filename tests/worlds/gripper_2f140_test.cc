// The Robotiq 2F-140 linkage gripper of models/ur5e_2f140.xml, on the UR5e in the paper's cell
// (scenarios/grippers/paper_2f140.yaml): the opening against the command, the pads' parallelism
// and closing speed, the grip force and the slip of a held cube during a carry, measured on
// the physics and compared with the linkage's kinematics (the file's `finger_linkage`) and
// Robotiq's datasheet (stroke 140 mm, grip force 10..125 N, closing speed 30..250 mm/s).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sim/render.h"
#include "sim/robot_model.h"
#include "sim/simulation.h"
#include "sim/skills.h"
#include "tests/sim/mujoco_fixture.h"
#include "tests/worlds/paper_cell.h"

namespace ecaif::sim {
namespace {

class Gripper2f140Test : public MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    paper_ = LoadPaperCell("S1a", "scenarios/grippers/paper_2f140.yaml");
    robot_ = paper_.Robot("UR5e");
  }

  Simulation& simulation() { return paper_.simulation(); }
  const mjModel& model() { return simulation().model(); }
  const mjData& data() { return simulation().data(); }
  const GripperKinematics& kinematics() const { return robot_.kinematics; }
  int Steps(double seconds) {
    return static_cast<int>(std::lround(seconds / model().opt.timestep));
  }

  // Pad gap, m, as the simulation observes it.
  double Gap() { return simulation().Observe().hands[0].gripper_opening; }
  // How far beyond the tool site (along its z) the pads' centres' midpoint lies, m.
  double Depth() {
    const mjtNum* pl = data().geom_xpos + 3 * robot_.left_pad;
    const mjtNum* pr = data().geom_xpos + 3 * robot_.right_pad;
    const mjtNum* pt = data().site_xpos + 3 * robot_.arm.site_id;
    const mjtNum* R = data().site_xmat + 9 * robot_.arm.site_id;
    double depth = 0.0;
    for (int i = 0; i < 3; ++i) depth += (0.5 * (pl[i] + pr[i]) - pt[i]) * R[3 * i + 2];
    return depth;
  }
  // Angle, rad, between a pad's z axis and the tool site's (the pad parallel to the palm: 0).
  double Tilt(int pad) {
    const mjtNum* G = data().geom_xmat + 9 * pad;
    const mjtNum* R = data().site_xmat + 9 * robot_.arm.site_id;
    double dot = 0.0;
    for (int i = 0; i < 3; ++i) dot += G[3 * i + 2] * R[3 * i + 2];
    return std::acos(std::clamp(dot, -1.0, 1.0));
  }
  // Commands the gripper and lets it settle for `seconds` of simulated time.
  void Command(double ctrl, double seconds) {
    simulation().SetControl(robot_.gripper, ctrl);
    ASSERT_EQ(simulation().Step(Steps(seconds)), SimStatus::kOk);
  }
  // No MuJoCo warning counted in mjData (contact or constraint buffers full, bad qacc, ...).
  void ExpectNoDataWarnings() {
    for (int w = 0; w < mjNWARNING; ++w) {
      EXPECT_EQ(data().warning[w].number, 0) << "mjData warning " << w;
    }
  }
  // Total normal force, N, of the contacts between a geom and the cube.
  double NormalForce(int geom) {
    const int cube = simulation().layout().objects[0].geom;
    double force = 0.0;
    for (int i = 0; i < data().ncon; ++i) {
      const mjContact& c = data().contact[i];
      if (!((c.geom1 == geom && c.geom2 == cube) || (c.geom2 == geom && c.geom1 == cube))) continue;
      mjtNum f[6];
      mj_contactForce(&model(), &data(), i, f);
      force += f[0];
    }
    return force;
  }

  PaperCell paper_;
  RobotModel robot_;
};

TEST_F(Gripper2f140Test, BindsAsALinkageAndRestsStillWithoutWarnings) {
  ASSERT_GT(kinematics().link_length, 0.0);
  // the datasheet's stroke: 140 mm fully open, 0 closed
  EXPECT_NEAR(kinematics().GapForCommand(0.0), 0.140, 1e-9);
  EXPECT_NEAR(kinematics().GapForCommand(kinematics().CommandForGap(0.0)), 0.0, 1e-9);
  // the rest state is a closed loop: 2 s at rest move nothing
  EXPECT_NEAR(Gap(), kinematics().GapForCommand(robot_.gripper_rest), 2e-4);
  ASSERT_EQ(simulation().Step(Steps(2.0)), SimStatus::kOk);
  EXPECT_NEAR(Gap(), kinematics().GapForCommand(robot_.gripper_rest), 2e-4);
  // every hinge of the gripper (the tool body's subtree) is still
  const int tool_body = model().site_bodyid[robot_.arm.site_id];
  int hinges = 0;
  double speed = 0.0;
  for (int j = 0; j < model().njnt; ++j) {
    int b = model().jnt_bodyid[j];
    while (b > 0 && b != tool_body) b = model().body_parentid[b];
    if (b != tool_body) continue;
    ++hinges;
    speed = std::max(speed, std::abs(data().qvel[model().jnt_dofadr[j]]));
  }
  EXPECT_EQ(hinges, 4);  // driver and coupler per finger
  EXPECT_LT(speed, 1e-3) << "a gripper joint still moves (rad/s)";
  ExpectNoDataWarnings();
}

// Compiles models/ur5e_2f140.xml with its finger_linkage fact's data replaced by `data`.
MjModelPtr LinkageFileWith(const std::string& data) {
  std::ifstream in(RepoPath("models/ur5e_2f140.xml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string fact = "<numeric name=\"finger_linkage\" data=\"";
  const std::size_t at = xml.find(fact);
  if (at == std::string::npos) throw std::runtime_error("no finger_linkage fact");
  const std::size_t end = xml.find('"', at + fact.size());
  xml.replace(at + fact.size(), end - at - fact.size(), data);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "ecaif_gripper_2f140_test.xml";
  std::ofstream(path) << xml;
  char error[512] = "";
  MjModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  std::filesystem::remove(path);
  if (!model) throw std::runtime_error(error);
  return model;
}

TEST_F(Gripper2f140Test, KinematicsInvertAndMalformedLinkageFactsAreRefused) {
  for (double gap : {0.0, 0.02, 0.04, 0.1, 0.14}) {
    EXPECT_NEAR(kinematics().GapForCommand(kinematics().CommandForGap(gap)), gap, 1e-12);
  }
  // out of the stroke: clamped to fully open and to closed
  EXPECT_DOUBLE_EQ(kinematics().CommandForGap(0.2), 0.0);
  EXPECT_DOUBLE_EQ(kinematics().GapForCommand(2.0), kinematics().GapForCommand(10.0));
  // slide fingers (models/ur5e.xml states no finger_linkage): ctrl = half the gap, pads level
  const PaperCell slides = LoadPaperCell("S1a", "scenarios/grippers/paper_slide.yaml");
  const GripperKinematics& slide = slides.Robot("UR5e").kinematics;
  EXPECT_EQ(slide.link_length, 0.0);
  EXPECT_DOUBLE_EQ(slide.CommandForGap(0.05), 0.025);
  EXPECT_DOUBLE_EQ(slide.CommandForGap(0.0), 0.0);
  EXPECT_DOUBLE_EQ(slide.PadDepth(0.025), 0.0);
  // the old three-value form (links along the approach axis fully open) still binds, with
  // a0 = 0: closed at asin(w0 / L), the pads rising all the way
  const GripperKinematics along =
      BindRobot(*LinkageFileWith("0.100 0.070 0.0285857"), "").kinematics;
  EXPECT_EQ(along.open_angle, 0.0);
  EXPECT_NEAR(along.CommandForGap(0.0), std::asin(0.7), 1e-12);
  EXPECT_NEAR(along.PadDepth(along.CommandForGap(0.0)), 0.0285857 - 0.1 * (1 - std::sqrt(0.51)),
              1e-9);
  // pads that cannot meet (w0 > L (1 + sin a0)), an angle outside [0, pi/2), two or five
  // numbers are refused
  for (const char* bad : {"0.100 0.120 0.02", "0.100 0.070", "0.100 0.150 0.0 0.4115",
                          "0.100 0.070 0.0 -0.1", "0.100 0.070 0.0 1.6", "0.1 0.07 0 0.4 1"}) {
    EXPECT_THROW(BindRobot(*LinkageFileWith(bad), ""), std::invalid_argument) << bad;
  }
}

// The model's design, from its kinematics alone: the links splay outward fully open, the
// fingertips are lowest mid-stroke where the links lie along the approach axis (gap 60 mm),
// and the tool site is the pads' centre when closed.
TEST_F(Gripper2f140Test, FingertipsAreLowestMidStroke) {
  const double a0 = kinematics().open_angle;
  const double closed = kinematics().CommandForGap(0.0);
  ASSERT_GT(a0, 0.0);
  ASSERT_LT(a0, closed);
  EXPECT_NEAR(kinematics().GapForCommand(a0), 0.140 - 2 * 0.100 * std::sin(a0), 1e-12);
  EXPECT_NEAR(kinematics().PadDepth(closed), 0.0, 1e-6);
  double deepest = -1.0, at = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const double ctrl = closed * k / 100.0;
    if (kinematics().PadDepth(ctrl) > deepest) {
      deepest = kinematics().PadDepth(ctrl);
      at = ctrl;
    }
  }
  EXPECT_NEAR(at, a0, closed / 100.0);
  EXPECT_GT(deepest - kinematics().PadDepth(0.0), 0.005);
  EXPECT_GT(deepest - kinematics().PadDepth(closed), 0.003);
  // the squeeze the servo's torque gives: tau / (2 L cos(a0 - phi)), least at phi = a0
  EXPECT_NEAR(kinematics().ClosingRate(a0), 2 * 0.100, 1e-12);
  EXPECT_LT(kinematics().ClosingRate(0.0), kinematics().ClosingRate(a0));
  EXPECT_LT(kinematics().ClosingRate(closed), kinematics().ClosingRate(a0));
}

TEST_F(Gripper2f140Test, OpeningAndPadDepthFollowTheLinkageKinematics) {
  const double closed = kinematics().CommandForGap(0.0);
  std::vector<double> depths;
  for (double ctrl :
       {0.0, 0.15, 0.30, kinematics().open_angle, robot_.gripper_rest, 0.65, closed}) {
    Command(ctrl, 0.6);
    depths.push_back(Depth());
    std::printf("ctrl %.4f rad: gap %.2f mm (kinematics %.2f), pad depth %.2f mm (%.2f)\n", ctrl,
                1e3 * Gap(), 1e3 * kinematics().GapForCommand(ctrl), 1e3 * Depth(),
                1e3 * kinematics().PadDepth(ctrl));
    EXPECT_NEAR(Gap(), kinematics().GapForCommand(ctrl), 1e-3) << "ctrl " << ctrl;
    EXPECT_NEAR(Depth(), kinematics().PadDepth(ctrl), 1e-3) << "ctrl " << ctrl;
  }
  // on the physics too the pads are lowest mid-stroke (links along the approach axis)
  EXPECT_EQ(std::max_element(depths.begin(), depths.end()) - depths.begin(), 3);
  ExpectNoDataWarnings();
}

TEST_F(Gripper2f140Test, PadsStayParallelAndCloseAtTheDatasheetSpeed) {
  Command(0.0, 0.6);
  EXPECT_NEAR(Gap(), 0.140, 1e-3);
  simulation().SetControl(robot_.gripper, kinematics().CommandForGap(0.0));
  double tilt = 0.0, speed = 0.0, gap = Gap();
  const double dt = model().opt.timestep;
  for (int k = 0; k < Steps(1.0); ++k) {
    ASSERT_EQ(simulation().Step(1), SimStatus::kOk);
    tilt = std::max({tilt, Tilt(robot_.left_pad), Tilt(robot_.right_pad)});
    // each pad moves half the gap's change
    speed = std::max(speed, 0.5 * (gap - Gap()) / dt);
    gap = Gap();
  }
  std::printf("closing freely: largest pad tilt %.4f deg, fastest pad %.0f mm/s\n",
              tilt * 180.0 / M_PI, 1e3 * speed);
  EXPECT_LT(tilt, 0.5 * M_PI / 180.0);
  EXPECT_GE(speed, 0.030);
  EXPECT_LE(speed, 0.250);
  EXPECT_NEAR(Gap(), 0.0, 1e-3);
  ExpectNoDataWarnings();
}

TEST_F(Gripper2f140Test, GripsTheCubeWithinTheDatasheetForceAndCarriesItWithoutSlip) {
  SkillRunner skills(simulation(), paper_.SkillRobots());
  const int ur5e = skills.RobotIndex("ur5e_");
  const SkillResult pick = skills.Move(ur5e, paper_.Xy("P7"), 1);
  ASSERT_EQ(pick.outcome, SkillOutcome::kOk) << pick.detail;
  ASSERT_TRUE(skills.Holding(ur5e));
  // the squeeze at full command: the servo's force limit through the linkage at this opening,
  // F 2 L cos(a0 - phi) = tau (virtual work over both fingers)
  const double grip = NormalForce(robot_.left_pad);
  const double phi = kinematics().CommandForGap(Gap());
  const double tau = model().actuator_forcerange[2 * robot_.gripper + 1];
  const double predicted = tau / kinematics().ClosingRate(phi);
  // and within the datasheet's 10..125 N over the whole stroke
  for (double gap : {0.0, 0.02, 0.06, 0.1, 0.14}) {
    const double squeeze = tau / kinematics().ClosingRate(kinematics().CommandForGap(gap));
    EXPECT_GE(squeeze, 10.0) << gap;
    EXPECT_LE(squeeze, 125.0) << gap;
  }
  std::printf("holding: gap %.2f mm, grip force left %.1f N, right %.1f N (predicted %.1f N)\n",
              1e3 * Gap(), grip, NormalForce(robot_.right_pad), predicted);
  EXPECT_GE(grip, 10.0);
  EXPECT_LE(grip, 125.0);
  EXPECT_NEAR(grip, predicted, 0.2 * predicted);
  // holding still: the squeezed linkage settles without chatter
  const int tool_body = model().site_bodyid[robot_.arm.site_id];
  double speed = 0.0;
  for (int k = 0; k < Steps(0.5); ++k) {
    ASSERT_EQ(simulation().Step(1), SimStatus::kOk);
    if (k < Steps(0.25)) continue;
    for (int j = 0; j < model().njnt; ++j) {
      int b = model().jnt_bodyid[j];
      while (b > 0 && b != tool_body) b = model().body_parentid[b];
      if (b == tool_body) speed = std::max(speed, std::abs(data().qvel[model().jnt_dofadr[j]]));
    }
  }
  std::printf("holding still: fastest gripper hinge %.2e rad/s\n", speed);
  EXPECT_LT(speed, 1e-2);
  const int cube_body = simulation().layout().objects[0].body;

  // the carry to P12: the cube's place in the tool frame while the gripper stays closed
  const double closed = kinematics().CommandForGap(0.0);
  auto cube_in_tool = [&](const mjData& d) {
    const Eigen::Map<const Eigen::Vector3d> p_WT(d.site_xpos + 3 * robot_.arm.site_id);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_WT(
        d.site_xmat + 9 * robot_.arm.site_id);
    const Eigen::Map<const Eigen::Vector3d> p_WO(d.xpos + 3 * cube_body);
    return Eigen::Vector3d(R_WT.transpose() * (p_WO - p_WT));
  };
  const Eigen::Vector3d held_at = cube_in_tool(data());
  double slip = 0.0, peak_acceleration = 0.0;
  std::vector<Eigen::Vector3d> tool;
  const double dt = model().opt.timestep;
  simulation().set_step_observer([&](const mjData& d) {
    if (d.ctrl[robot_.gripper] != closed) return;  // released: the carry and set-down are over
    slip = std::max(slip, (cube_in_tool(d) - held_at).norm());
    tool.emplace_back(d.site_xpos + 3 * robot_.arm.site_id);
    if (tool.size() >= 3) {
      const std::size_t n = tool.size();
      const double a = (tool[n - 1] - 2.0 * tool[n - 2] + tool[n - 3]).norm() / (dt * dt);
      peak_acceleration = std::max(peak_acceleration, a);
    }
  });
  const SkillResult place = skills.Move(ur5e, paper_.Xy("P12"), 2);
  simulation().set_step_observer(nullptr);
  ASSERT_EQ(place.outcome, SkillOutcome::kOk) << place.detail;
  std::printf("carry P7 -> P12: peak tool acceleration %.2f m/s^2, largest slip %.3f mm\n",
              peak_acceleration, 1e3 * slip);
  EXPECT_GT(peak_acceleration, 1.0);  // the carry did accelerate the cube
  EXPECT_LT(slip, 0.002);
  const WorldSnapshot snapshot = simulation().Observe();
  const Eigen::Vector2d p12 = paper_.Xy("P12");
  EXPECT_LT(
      std::hypot(snapshot.objects[0].p_WO.x() - p12.x(), snapshot.objects[0].p_WO.y() - p12.y()),
      0.02);
  EXPECT_FALSE(snapshot.hands[0].holding);

  // held again, at rest above P12: twice the carry's peak acceleration as an inertial force on
  // the cube (m a, along each axis of the tool frame in turn, 0.3 s each) moves it less than
  // 2 mm in the tool frame
  ASSERT_EQ(skills.Move(ur5e, p12, 3).outcome, SkillOutcome::kOk);
  ASSERT_TRUE(skills.Holding(ur5e));
  const double mass = model().body_mass[cube_body];
  const Eigen::Vector3d rest_at = cube_in_tool(data());
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_WT(data().site_xmat +
                                                                            9 * robot_.arm.site_id);
  const Eigen::Matrix3d axes = R_WT;
  double pushed = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d force = sign * mass * 2.0 * peak_acceleration * axes.col(axis);
      simulation().SetBodyWrench(cube_body, force, Eigen::Vector3d::Zero());
      for (int k = 0; k < Steps(0.3); ++k) {
        ASSERT_EQ(simulation().Step(1), SimStatus::kOk);
        pushed = std::max(pushed, (cube_in_tool(data()) - rest_at).norm());
      }
    }
  }
  simulation().SetBodyWrench(cube_body, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  std::printf("held under 2 x %.2f m/s^2 along each tool axis: largest slip %.3f mm\n",
              peak_acceleration, 1e3 * pushed);
  EXPECT_LT(pushed, 0.002);
  EXPECT_TRUE(skills.Holding(ur5e));
  ExpectNoDataWarnings();
}

// A carry from the UR5e's home is checked before the pick (SkillRunner::CheckPlace) at the tool
// height the place will use: with the pads' depth beyond the tool for the cube's width, not
// the opened pads' (which put them into the table: every carry from UO was refused).
TEST_F(Gripper2f140Test, ACarryFromHomeIsCheckedAtThePlaceHeight) {
  SkillRunner skills(simulation(), paper_.SkillRobots());
  const int ur5e = skills.RobotIndex("ur5e_");
  ASSERT_EQ(skills.Move(ur5e, paper_.Xy("P7"), 1).outcome, SkillOutcome::kOk);
  ASSERT_EQ(skills.Move(ur5e, paper_.Xy("UO"), 2).outcome, SkillOutcome::kOk);
  ASSERT_FALSE(skills.Holding(ur5e));
  for (const char* point : {"P9", "P1", "P12"}) {
    const SkillResult check = skills.CheckPlace(ur5e, paper_.Xy(point), 3);
    EXPECT_EQ(check.outcome, SkillOutcome::kOk) << point << ": " << check.detail;
  }
  // and the carry itself goes where the check said it could
  ASSERT_EQ(skills.Move(ur5e, paper_.Xy("UO"), 4).outcome, SkillOutcome::kOk);
  ASSERT_TRUE(skills.Holding(ur5e));
  EXPECT_EQ(skills.Move(ur5e, paper_.Xy("P9"), 5).outcome, SkillOutcome::kOk);
  ExpectNoDataWarnings();
}

// The paper's handover S1b with the linkage on the UR5e: it picks at P7 and places at Int, and
// COBOTTA (slide fingers) takes the cube on to P5.
TEST_F(Gripper2f140Test, HandsTheCubeOverToCobottaAtInt) {
  SkillRunner skills(simulation(), paper_.SkillRobots());
  const int ur5e = skills.RobotIndex("ur5e_");
  const int cobotta = skills.RobotIndex("cobotta_");
  const std::vector<std::pair<int, std::string>> moves = {
      {ur5e, "P7"}, {ur5e, "Int"}, {cobotta, "Int"}, {cobotta, "P5"}};
  std::uint64_t seed = 1;
  for (const auto& [robot, point] : moves) {
    const SkillResult result = skills.Move(robot, paper_.Xy(point), seed++);
    ASSERT_EQ(result.outcome, SkillOutcome::kOk) << point << ": " << result.detail;
  }
  const WorldSnapshot snapshot = simulation().Observe();
  const Eigen::Vector2d p5 = paper_.Xy("P5");
  EXPECT_LT(
      std::hypot(snapshot.objects[0].p_WO.x() - p5.x(), snapshot.objects[0].p_WO.y() - p5.y()),
      0.02);
  EXPECT_NEAR(snapshot.objects[0].p_WO.z(), 0.01, 0.002);
  ExpectNoDataWarnings();
}

// The figure of docs/models.md: the gripper fully open and closed, side by side, from the
// model's own camera (written to $ECAIF_GRIPPER_FIGURE_OUT when set).
TEST_F(Gripper2f140Test, RendersOpenAndClosed) {
  const int size = 480;
  Renderer renderer(model(), size, size);
  const std::string camera = robot_.prefix + "gripper_side";
  Command(0.0, 0.6);
  const Image open = renderer.Render(data(), camera);
  Command(kinematics().CommandForGap(0.0), 0.6);
  const Image closed = renderer.Render(data(), camera);
  // the fingers moved in the picture: many pixels differ
  int differing = 0;
  for (std::size_t i = 0; i < open.rgb.size(); i += 3) {
    if (std::abs(open.rgb[i] - closed.rgb[i]) + std::abs(open.rgb[i + 1] - closed.rgb[i + 1]) +
            std::abs(open.rgb[i + 2] - closed.rgb[i + 2]) >
        60) {
      ++differing;
    }
  }
  EXPECT_GT(differing, 2000);
  Image both;
  both.width = 2 * size;
  both.height = size;
  both.rgb.resize(static_cast<std::size_t>(3 * both.width * both.height));
  for (int row = 0; row < size; ++row) {
    const std::size_t line = static_cast<std::size_t>(3 * size);
    std::copy_n(open.rgb.begin() + row * line, line, both.rgb.begin() + 2 * row * line);
    std::copy_n(closed.rgb.begin() + row * line, line, both.rgb.begin() + (2 * row + 1) * line);
  }
  if (const char* out = std::getenv("ECAIF_GRIPPER_FIGURE_OUT")) WritePng(out, both);
  ExpectNoDataWarnings();
}

}  // namespace
}  // namespace ecaif::sim
