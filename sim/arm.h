#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

namespace ecaif::sim {

// An arm of a MuJoCo model, as the addresses IK and planning need: which joints move, where
// their values live in qpos and qvel, their limits, and the tool site. A plain value: it holds
// no pointer into the model and stays valid as long as the model it was made from.
struct ArmSpec {
  // Joint names, in the order of every joint vector q of this arm (base to tool).
  std::vector<std::string> joint_names;
  // MuJoCo joint ids, one per joint, same order.
  std::vector<int> joint_ids;
  // Address of each joint in mjData::qpos (model.jnt_qposadr).
  std::vector<int> qpos_adr;
  // Address of each joint in mjData::qvel and in Jacobian columns (model.jnt_dofadr).
  std::vector<int> dof_adr;
  // Lower and upper joint limits, rad (hinge) or m (slide), size = number of joints. A joint
  // without limits in the model gets [-pi, pi] (hinge) or [-1, 1] m (slide).
  Eigen::VectorXd q_min;
  Eigen::VectorXd q_max;
  // Id of the tool site whose frame T is the hand pose (site z = approach direction).
  int site_id = -1;
  // Ids of every body that moves with the arm: the subtree of the first joint's body, sorted.
  // Collision checks count only contacts that involve one of these bodies (or a carried object).
  std::vector<int> body_ids;

  // Number of arm joints (the size of every q of this arm).
  int size() const { return static_cast<int>(joint_ids.size()); }
};

// Builds the ArmSpec of the named joints and tool site of `model`. Every joint must be a hinge
// or a slide (one qpos entry each). Throws std::invalid_argument naming what was expected and
// found when a joint or the site does not exist, a joint is of another type, or no joint is given.
ArmSpec MakeArmSpec(const mjModel& model, const std::vector<std::string>& joint_names,
                    const std::string& site_name);

// Writes the arm configuration q (size arm.size(), rad or m) into data.qpos; nothing else is
// touched and no kinematics is run. Throws std::invalid_argument if q has the wrong size.
void SetArmConfiguration(const ArmSpec& arm, const Eigen::VectorXd& q, mjData& data);

// Reads the arm configuration (size arm.size()) from data.qpos.
Eigen::VectorXd GetArmConfiguration(const ArmSpec& arm, const mjData& data);

// True when every entry of q lies in [q_min - tolerance, q_max + tolerance]. Returns false when q
// has the wrong size.
bool WithinLimits(const ArmSpec& arm, const Eigen::VectorXd& q, double tolerance = 0.0);

}  // namespace ecaif::sim
