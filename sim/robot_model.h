#pragma once

// One robot of a compiled cell, bound to the model by its name prefix: the ids of its arm
// joints, servos, gripper and pads, and the settings its skills use, all read from the facts its
// MJCF file states in <custom> (docs/models.md, "What a robot file states"). The skills, the
// simulation's observation and the MuJoCo world share this one binding.

#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "sim/arm.h"
#include "sim/simulation.h"

namespace ecaif::sim {

// How the skills drive one robot. Speeds are the largest joint speed of a motion (max-norm over
// the joints, rad/s), reached after SkillOptions::acceleration. Every value but the safety zone
// comes from the robot file (BindRobot); the zeros of a default-constructed one move nothing.
struct RobotConfig {
  // Safety zone of the tool: targets with x > x_max (W, m) are refused; nullopt = no zone.
  std::optional<double> safety_x_max;
  // Gripper ctrl (one finger's target, m) used to approach and release; 0 closes.
  double gripper_open = 0.0;
  // Joint speed, rad/s, of a free move (nothing held).
  double free_speed = 0.0;
  // Joint speed, rad/s, of a move carrying an object (gentle: a held object creeps along the
  // pads with speed).
  double carry_speed = 0.0;
  // Joint speed, rad/s, of the vertical descents and lifts near the table with nothing held.
  double approach_speed = 0.0;
  // Joint speed, rad/s, of the vertical lift after a grasp and the descent to a place.
  double lift_speed = 0.0;
  // Yaw of the top-down grasp, rad (TopDownPose::yaw; the gripper is symmetric under +pi).
  double grasp_yaw = 0.0;
  // Height of the tool site above the table top in a top-down grasp, m.
  double grasp_height = 0.0;
};

// A robot of a compiled model.
struct RobotModel {
  // Prefix of every name of the robot in the model, e.g. "ur5e_".
  std::string prefix;
  // The arm joints (custom text `arm_joints`, base to tool) and the tool site (`tool_site`).
  ArmSpec arm;
  // Actuator ids of the arm's position servos, one per arm joint, same order (`arm_servos`).
  std::vector<int> servos;
  // Actuator id of the gripper's position servo (`gripper`); its ctrl is one finger's target
  // opening, m.
  int gripper = -1;
  // Joint ids of the fingers (`fingers`, at least one): each one's qpos is its travel from
  // closed, m; the first one's, doubled, is the pad gap.
  std::vector<int> fingers;
  // Geom ids of the two pads (`pads`): the hand holds what both touch.
  int left_pad = -1;
  int right_pad = -1;
  // Gripper ctrl and finger travel at rest, m (`gripper_rest`).
  double gripper_rest = 0.0;
  // The skills' settings (`gripper_open`, `free_speed`, `carry_speed`, `approach_speed`,
  // `lift_speed`, `grasp_yaw`, `grasp_height`).
  RobotConfig config;
};

// Binds the robot whose names start with `prefix` in `model`. Every fact listed in RobotModel
// is required, as <custom><text> (names, space separated, without the prefix) or
// <custom><numeric> (one number) named "<prefix><fact>". Throws std::invalid_argument naming the
// prefix, the fact and what was found when a fact is missing or malformed or names something
// the model lacks.
RobotModel BindRobot(const mjModel& model, const std::string& prefix);

// The layout entry of the robot's hand for Simulation (the tool site, first finger and pads).
HandLayout HandOf(const RobotModel& robot);

// Writes the robot at rest into `state` (of a simulation of `model`): the arm at q (rad, size
// arm.size()) with zero velocity and its servos commanding q, every finger at gripper_rest with
// the gripper commanding it. Throws std::invalid_argument when q has the wrong size.
void SetRestConfiguration(const mjModel& model, const RobotModel& robot, const Eigen::VectorXd& q,
                          SimState* state);

}  // namespace ecaif::sim
