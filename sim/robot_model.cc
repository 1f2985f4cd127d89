#include "sim/robot_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ecaif::sim {
namespace {

[[noreturn]] void Fail(const std::string& prefix, const std::string& fact,
                       const std::string& what) {
  throw std::invalid_argument("robot '" + prefix + "': custom fact '" + prefix + fact + "' " +
                              what);
}

// The names listed by <custom><text name="<prefix><fact>">, each prefixed.
std::vector<std::string> TextFact(const mjModel& model, const std::string& prefix,
                                  const std::string& fact, std::size_t min_count) {
  const int id = mj_name2id(&model, mjOBJ_TEXT, (prefix + fact).c_str());
  if (id < 0) Fail(prefix, fact, "is missing (expected a <custom><text> of names)");
  std::istringstream in(std::string(model.text_data + model.text_adr[id],
                                    static_cast<std::size_t>(model.text_size[id] - 1)));
  std::vector<std::string> names;
  std::string name;
  while (in >> name) names.push_back(prefix + name);
  if (names.size() < min_count) {
    Fail(prefix, fact,
         "names " + std::to_string(names.size()) + " element(s), expected at least " +
             std::to_string(min_count));
  }
  return names;
}

double NumericFact(const mjModel& model, const std::string& prefix, const std::string& fact) {
  const int id = mj_name2id(&model, mjOBJ_NUMERIC, (prefix + fact).c_str());
  if (id < 0) Fail(prefix, fact, "is missing (expected a <custom><numeric> of one number)");
  if (model.numeric_size[id] != 1) {
    Fail(prefix, fact, "has " + std::to_string(model.numeric_size[id]) + " numbers, expected one");
  }
  return model.numeric_data[model.numeric_adr[id]];
}

int IdOf(const mjModel& model, mjtObj type, const std::string& name, const std::string& prefix,
         const std::string& fact, const char* kind) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0) Fail(prefix, fact, std::string("names '") + name + "', which is no " + kind);
  return id;
}

// The gripper's kinematics: a four-bar when the file states `finger_linkage` (L w0 d0, or
// L w0 d0 a0 with the links' opening angle), else slides.
GripperKinematics KinematicsFact(const mjModel& model, const std::string& prefix) {
  GripperKinematics kinematics;
  const int id = mj_name2id(&model, mjOBJ_NUMERIC, (prefix + "finger_linkage").c_str());
  if (id < 0) return kinematics;
  const int count = model.numeric_size[id];
  if (count != 3 && count != 4) {
    Fail(prefix, "finger_linkage",
         "has " + std::to_string(count) +
             " numbers, expected three or four (L w0 d0, m, and the opening angle a0, rad)");
  }
  const mjtNum* v = model.numeric_data + model.numeric_adr[id];
  const double angle = count == 4 ? v[3] : 0.0;
  const bool valid = v[0] > 0 && angle >= 0 && angle < 0.5 * M_PI && v[1] > 0 &&
                     v[1] <= v[0] * (1.0 + std::sin(angle)) && std::isfinite(v[2]);
  if (!valid) {
    Fail(prefix, "finger_linkage",
         "is " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) +
             " " + std::to_string(angle) +
             ", expected L > 0, 0 <= a0 < pi/2, 0 < w0 <= L (1 + sin a0) and a finite d0 (m, rad)");
  }
  kinematics.link_length = v[0];
  kinematics.open_half_gap = v[1];
  kinematics.open_depth = v[2];
  kinematics.open_angle = angle;
  return kinematics;
}

}  // namespace

double GripperKinematics::CommandForGap(double gap) const {
  if (link_length <= 0) return std::max(gap, 0.0) / 2.0;
  const double half = std::clamp(gap / 2.0, 0.0, open_half_gap);
  if (half >= open_half_gap) return 0.0;  // fully open, exactly
  // sin(a0 - phi) = sin a0 - (w0 - half) / L, within [-1, 1] by the binding's checks
  const double s =
      std::clamp(std::sin(open_angle) - (open_half_gap - half) / link_length, -1.0, 1.0);
  return open_angle - std::asin(s);
}

double GripperKinematics::GapForCommand(double ctrl) const {
  if (link_length <= 0) return 2.0 * std::max(ctrl, 0.0);
  const double phi = std::clamp(ctrl, 0.0, CommandForGap(0.0));
  return 2.0 * (open_half_gap - link_length * (std::sin(open_angle) - std::sin(open_angle - phi)));
}

double GripperKinematics::PadDepth(double ctrl) const {
  if (link_length <= 0) return 0.0;
  return open_depth + link_length * (std::cos(open_angle - ctrl) - std::cos(open_angle));
}

double GripperKinematics::ClosingRate(double ctrl) const {
  if (link_length <= 0) return 2.0;
  return 2.0 * link_length * std::cos(open_angle - ctrl);
}

RobotModel BindRobot(const mjModel& model, const std::string& prefix) {
  RobotModel robot;
  robot.prefix = prefix;
  const std::vector<std::string> joints = TextFact(model, prefix, "arm_joints", 1);
  const std::vector<std::string> site = TextFact(model, prefix, "tool_site", 1);
  robot.arm = MakeArmSpec(model, joints, site.front());
  const std::vector<std::string> servos = TextFact(model, prefix, "arm_servos", joints.size());
  if (servos.size() != joints.size()) {
    Fail(prefix, "arm_servos",
         "names " + std::to_string(servos.size()) + " actuators, expected one per arm joint (" +
             std::to_string(joints.size()) + ")");
  }
  for (const std::string& servo : servos) {
    robot.servos.push_back(IdOf(model, mjOBJ_ACTUATOR, servo, prefix, "arm_servos", "actuator"));
  }
  robot.gripper = IdOf(model, mjOBJ_ACTUATOR, TextFact(model, prefix, "gripper", 1).front(), prefix,
                       "gripper", "actuator");
  for (const std::string& finger : TextFact(model, prefix, "fingers", 1)) {
    robot.fingers.push_back(IdOf(model, mjOBJ_JOINT, finger, prefix, "fingers", "joint"));
  }
  robot.kinematics = KinematicsFact(model, prefix);
  const std::vector<std::string> pads = TextFact(model, prefix, "pads", 2);
  if (pads.size() != 2) Fail(prefix, "pads", "expected exactly two pad geoms");
  robot.left_pad = IdOf(model, mjOBJ_GEOM, pads[0], prefix, "pads", "geom");
  robot.right_pad = IdOf(model, mjOBJ_GEOM, pads[1], prefix, "pads", "geom");
  robot.gripper_rest = NumericFact(model, prefix, "gripper_rest");
  RobotConfig& config = robot.config;
  config.gripper_open = NumericFact(model, prefix, "gripper_open");
  config.free_speed = NumericFact(model, prefix, "free_speed");
  config.carry_speed = NumericFact(model, prefix, "carry_speed");
  config.approach_speed = NumericFact(model, prefix, "approach_speed");
  config.lift_speed = NumericFact(model, prefix, "lift_speed");
  config.grasp_yaw = NumericFact(model, prefix, "grasp_yaw");
  config.grasp_height = NumericFact(model, prefix, "grasp_height");
  return robot;
}

HandLayout HandOf(const RobotModel& robot) {
  HandLayout hand;
  hand.robot = robot.prefix;
  hand.tool_site = robot.arm.site_id;
  hand.finger_joint = robot.fingers.front();
  hand.left_pad = robot.left_pad;
  hand.right_pad = robot.right_pad;
  return hand;
}

void SetRestConfiguration(const mjModel& model, const RobotModel& robot, const Eigen::VectorXd& q,
                          SimState* state) {
  if (q.size() != robot.arm.size()) {
    throw std::invalid_argument("SetRestConfiguration: expected " +
                                std::to_string(robot.arm.size()) + " joint values for robot '" +
                                robot.prefix + "', got " + std::to_string(q.size()));
  }
  for (int j = 0; j < robot.arm.size(); ++j) {
    state->qpos[robot.arm.qpos_adr[j]] = q[j];
    state->qvel[robot.arm.dof_adr[j]] = 0.0;
    state->ctrl[robot.servos[j]] = q[j];
  }
  // the tool body's subtree: every joint there but the arm's (slides, a linkage's hinges)
  const int tool_body = model.site_bodyid[robot.arm.site_id];
  for (int j = 0; j < model.njnt; ++j) {
    int b = model.jnt_bodyid[j];
    while (b > 0 && b != tool_body) b = model.body_parentid[b];
    const bool arm_joint = std::find(robot.arm.joint_ids.begin(), robot.arm.joint_ids.end(), j) !=
                           robot.arm.joint_ids.end();
    if (b != tool_body || arm_joint) continue;
    const mjtNum* qpos0 = model.qpos0 + model.jnt_qposadr[j];
    const int nq = model.jnt_type[j] == mjJNT_BALL ? 4 : model.jnt_type[j] == mjJNT_FREE ? 7 : 1;
    const int nv = model.jnt_type[j] == mjJNT_BALL ? 3 : model.jnt_type[j] == mjJNT_FREE ? 6 : 1;
    std::copy_n(qpos0, nq, state->qpos.data() + model.jnt_qposadr[j]);
    std::fill_n(state->qvel.data() + model.jnt_dofadr[j], nv, 0.0);
  }
  for (int finger : robot.fingers) {
    state->qpos[model.jnt_qposadr[finger]] = robot.gripper_rest;
    state->qvel[model.jnt_dofadr[finger]] = 0.0;
  }
  state->ctrl[robot.gripper] = robot.gripper_rest;
}

}  // namespace ecaif::sim
