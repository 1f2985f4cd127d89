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
  // Gripper ctrl used to approach and release (m or rad: GripperKinematics); the closing
  // command is GripperKinematics::CommandForGap(0).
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
  // Height of the pads' centre above the table top in a top-down grasp, m (the tool site's
  // height for slide fingers, whose pads are level with it).
  double grasp_height = 0.0;
};

// How a gripper's command moves its pads, from the robot file: the pad gap and how far beyond the
// tool site (along its z, the approach direction) the pads' centre lies, as functions of the
// gripper's ctrl. Two kinds:
//  - slide fingers (no `finger_linkage` fact, link_length == 0): ctrl is one finger's travel from
//    closed, m; gap = 2 ctrl; the pads' centre is level with the tool site (depth 0);
//  - a parallelogram four-bar per finger (`finger_linkage` = L w0 d0 [a0], link_length = L > 0):
//    ctrl is the driver angle phi, rad, 0 = fully open, turning each link inward; a0 is the
//    links' angle outward from the approach axis when fully open (0 when the fact gives three
//    numbers), so the link's angle from that axis is a0 - phi (inward past 0). Then
//      gap(phi)   = 2 (w0 - L (sin a0 - sin(a0 - phi))),
//      depth(phi) = d0 + L (cos(a0 - phi) - cos a0),
//    closed (gap 0) at phi_c = a0 - asin(sin a0 - w0 / L); the pads are lowest (deepest) at
//    phi = a0, mid-stroke when a0 > 0, where the links lie along the approach axis.
struct GripperKinematics {
  // Link length L of the four-bar, m; 0 for slide fingers.
  double link_length = 0.0;
  // Half the pad gap when fully open (phi = 0), w0, m (four-bar only).
  double open_half_gap = 0.0;
  // Depth of the pads' centre beyond the tool site when fully open, d0, m (four-bar only;
  // negative: before the tool site).
  double open_depth = 0.0;
  // The links' angle outward from the approach axis when fully open, a0, rad, in [0, pi/2)
  // (four-bar only; 0: links along the axis fully open).
  double open_angle = 0.0;

  // The ctrl that brings the pads to `gap` (m; clamped to [0, 2 w0] for a four-bar, to >= 0 for
  // slides, whose widest gap the kinematics does not know); 0 gives the closing command.
  double CommandForGap(double gap) const;
  // The pad gap, m, that `ctrl` brings the pads to (clamped to the closed and fully open ctrl).
  double GapForCommand(double ctrl) const;
  // Depth of the pads' centre beyond the tool site along the approach direction at `ctrl`, m
  // (negative: before it); 0 for slide fingers.
  double PadDepth(double ctrl) const;
  // How fast the gap closes per unit of ctrl at `ctrl`: -d gap / d ctrl, m/rad for a four-bar
  // (2 L cos(a0 - phi)), 2 for slides. A servo torque tau on the drivers squeezes an object
  // with tau / ClosingRate(ctrl) N per pad (virtual work over both fingers).
  double ClosingRate(double ctrl) const;
};

// A robot of a compiled model.
struct RobotModel {
  // Prefix of every name of the robot in the model, e.g. "ur5e_".
  std::string prefix;
  // The arm joints (custom text `arm_joints`, base to tool) and the tool site (`tool_site`).
  ArmSpec arm;
  // Actuator ids of the arm's position servos, one per arm joint, same order (`arm_servos`).
  std::vector<int> servos;
  // Actuator id of the gripper's position servo (`gripper`); its ctrl is in the units of
  // `kinematics` (one finger's target travel, m, or the driver angle, rad).
  int gripper = -1;
  // Joint ids of the fingers (`fingers`, at least one): the joints the servo and its coupling
  // drive (slides: each one's qpos is its travel from closed, m; a linkage: its drivers, whose
  // qpos is the driver angle, rad). Set to gripper_rest at rest.
  std::vector<int> fingers;
  // The gripper's kinematics (`finger_linkage`, optional: slide fingers without it).
  GripperKinematics kinematics;
  // Geom ids of the two pads (`pads`): the hand holds what both touch.
  int left_pad = -1;
  int right_pad = -1;
  // Gripper ctrl, and every finger's qpos, at rest (`gripper_rest`; m or rad, as the ctrl).
  double gripper_rest = 0.0;
  // The skills' settings (`gripper_open`, `free_speed`, `carry_speed`, `approach_speed`,
  // `lift_speed`, `grasp_yaw`, `grasp_height`).
  RobotConfig config;
};

// Binds the robot whose names start with `prefix` in `model`. Every fact listed in RobotModel
// but `finger_linkage` is required, as <custom><text> (names, space separated, without the prefix)
// or <custom><numeric> (one number) named "<prefix><fact>". Throws std::invalid_argument naming the
// prefix, the fact and what was found when a fact is missing or malformed or names something
// the model lacks, or `finger_linkage` is not three numbers with L > 0, 0 < w0 <= L, d0 >= 0.
RobotModel BindRobot(const mjModel& model, const std::string& prefix);

// The layout entry of the robot's hand for Simulation (the tool site, first finger and pads).
HandLayout HandOf(const RobotModel& robot);

// Writes the robot at rest into `state` (of a simulation of `model`): the arm at q (rad, size
// arm.size()) with zero velocity and its servos commanding q; every other joint of the tool
// site's body subtree (a linkage's passive hinges) at its qpos0 (a linkage file draws its loop
// closed at the rest opening), then every finger at gripper_rest, all with zero velocity, the
// gripper commanding gripper_rest. Throws std::invalid_argument when q has the wrong size.
void SetRestConfiguration(const mjModel& model, const RobotModel& robot, const Eigen::VectorXd& q,
                          SimState* state);

}  // namespace ecaif::sim
