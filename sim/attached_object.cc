#include "sim/attached_object.h"

#include <stdexcept>
#include <string>

namespace ecaif::sim {

namespace {

// pose of the arm's tool site in the world frame, from data's kinematics
Eigen::Isometry3d SitePose(const mjData& data, int site_id) {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() = Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * site_id);
  X_WT.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data.site_xmat + 9 * site_id);
  return X_WT;
}

}  // namespace

AttachedObject AttachObject(const mjModel& model, const mjData& data, const ArmSpec& arm,
                            const std::string& object_body) {
  const int body = mj_name2id(&model, mjOBJ_BODY, object_body.c_str());
  if (body < 0) {
    throw std::invalid_argument("AttachObject: expected a body named '" + object_body +
                                "', found none");
  }
  const int joint = model.body_jntadr[body];
  if (joint < 0 || model.jnt_type[joint] != mjJNT_FREE) {
    throw std::invalid_argument("AttachObject: expected body '" + object_body +
                                "' to have a free joint, found none");
  }
  if (arm.site_id < 0 || arm.site_id >= model.nsite) {
    throw std::invalid_argument("AttachObject: expected an arm with a valid site id, got " +
                                std::to_string(arm.site_id));
  }
  AttachedObject object;
  object.body_id = body;
  object.qpos_adr = model.jnt_qposadr[joint];

  // X_TO = X_WT^-1 X_WO
  const Eigen::Isometry3d X_WT = SitePose(data, arm.site_id);
  const Eigen::Vector3d p_WO = Eigen::Map<const Eigen::Vector3d>(data.xpos + 3 * body);
  const Eigen::Quaterniond R_WO(data.xquat[4 * body], data.xquat[4 * body + 1],
                                data.xquat[4 * body + 2], data.xquat[4 * body + 3]);
  const Eigen::Quaterniond R_WT(X_WT.linear());
  object.p_TO = X_WT.inverse() * p_WO;
  object.R_TO = (R_WT.conjugate() * R_WO).normalized();
  return object;
}

void PlaceAttachedObject(const mjModel& model, mjData& data, const ArmSpec& arm,
                         const AttachedObject& object) {
  if (object.qpos_adr < 0 || object.qpos_adr + 7 > model.nq) {
    throw std::invalid_argument("PlaceAttachedObject: expected a free-joint qpos address in [0, " +
                                std::to_string(model.nq - 7) + "], got " +
                                std::to_string(object.qpos_adr));
  }
  // X_WO = X_WT X_TO
  const Eigen::Isometry3d X_WT = SitePose(data, arm.site_id);
  const Eigen::Vector3d p_WO = X_WT * object.p_TO;
  const Eigen::Quaterniond R_WO = (Eigen::Quaterniond(X_WT.linear()) * object.R_TO).normalized();
  double* qpos = data.qpos + object.qpos_adr;
  qpos[0] = p_WO.x();
  qpos[1] = p_WO.y();
  qpos[2] = p_WO.z();
  qpos[3] = R_WO.w();
  qpos[4] = R_WO.x();
  qpos[5] = R_WO.y();
  qpos[6] = R_WO.z();
}

}  // namespace ecaif::sim
