#pragma once

// The state SkillRunner keeps per robot (sim/skills.h), shared by the files that implement the
// runner: sim/skills.cc (the skills) and sim/skill_motion.cc (poses, tracking, the gripper).
// Internal to sim/: no header outside sim/ includes it.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/arm.h"
#include "sim/motion_planner.h"
#include "sim/robot_model.h"
#include "sim/skills.h"

namespace ecaif::sim {

// One robot the runner drives: its binding (sim/robot_model.h) as the skills use it, the ids
// of its pads and hand bodies, its rest configuration (rad, arm joint order) and its planner.
struct SkillRunner::Robot {
  RobotConfig config;
  std::string prefix;
  ArmSpec arm;
  // actuator ids of the arm servos (joint order) and of the gripper
  std::vector<int> servos;
  int gripper = -1;
  // how the gripper's ctrl moves the pads (the closing command, the pads' depth below the tool)
  GripperKinematics kinematics;
  // bodies of the two pads (allowed to touch the object)
  int left_pad_body = -1;
  int right_pad_body = -1;
  // the bodies from each pad up to the one that carries both fingers (the palm): a held object
  // may touch any of them, which the IK and planner checks must expect
  std::vector<int> hand_bodies;
  // index of this robot's hand in WorldSnapshot::hands
  int hand = -1;
  Eigen::VectorXd q_rest;
  std::unique_ptr<MotionPlanner> planner;
};

}  // namespace ecaif::sim
