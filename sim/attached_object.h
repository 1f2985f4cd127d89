#pragma once

#include <string>

#include <mujoco/mujoco.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/arm.h"

namespace ecaif::sim {

// An object carried by an arm, kinematically attached to its tool site T for collision checks:
// in a check the object's free-joint pose is set from the hand pose, X_WO = X_WT * X_TO.
struct AttachedObject {
  // MuJoCo body id of the object; the body must be a child of the world with a free joint.
  int body_id = -1;
  // Address of the free joint in qpos (7 entries: position m, quaternion w x y z).
  int qpos_adr = -1;
  // Position of the object's body origin in the tool frame T, m.
  Eigen::Vector3d p_TO = Eigen::Vector3d::Zero();
  // Orientation of the object's body in the tool frame T.
  Eigen::Quaterniond R_TO = Eigen::Quaterniond::Identity();
};

// Records how the body `object_body` sits in the arm's tool frame in `data` (whose kinematics
// must be current, e.g. after mj_kinematics or mj_forward), so that it can be carried. Throws
// std::invalid_argument when the body does not exist or has no free joint as its first joint.
AttachedObject AttachObject(const mjModel& model, const mjData& data, const ArmSpec& arm,
                            const std::string& object_body);

// Sets the object's free-joint qpos in `data` from the current tool-site pose in `data` (its
// kinematics must be current) and the recorded X_TO. Kinematics is not rerun.
void PlaceAttachedObject(const mjModel& model, mjData& data, const ArmSpec& arm,
                         const AttachedObject& object);

}  // namespace ecaif::sim
