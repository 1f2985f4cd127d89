#include "sim/arm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ecaif::sim {

namespace {

// true when `body` lies in the subtree rooted at `root`
bool InSubtree(const mjModel& model, int body, int root) {
  while (body > 0) {
    if (body == root) return true;
    body = model.body_parentid[body];
  }
  return root == 0;
}

}  // namespace

ArmSpec MakeArmSpec(const mjModel& model, const std::vector<std::string>& joint_names,
                    const std::string& site_name) {
  if (joint_names.empty()) {
    throw std::invalid_argument("MakeArmSpec: expected at least one joint name, got none");
  }
  ArmSpec arm;
  arm.joint_names = joint_names;
  const int n = static_cast<int>(joint_names.size());
  arm.q_min.resize(n);
  arm.q_max.resize(n);
  for (int i = 0; i < n; ++i) {
    const int id = mj_name2id(&model, mjOBJ_JOINT, joint_names[i].c_str());
    if (id < 0) {
      throw std::invalid_argument("MakeArmSpec: expected a joint named '" + joint_names[i] +
                                  "' in the model, found none");
    }
    const int type = model.jnt_type[id];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) {
      throw std::invalid_argument("MakeArmSpec: expected joint '" + joint_names[i] +
                                  "' to be a hinge or a slide, found type " + std::to_string(type));
    }
    arm.joint_ids.push_back(id);
    arm.qpos_adr.push_back(model.jnt_qposadr[id]);
    arm.dof_adr.push_back(model.jnt_dofadr[id]);
    if (model.jnt_limited[id]) {
      arm.q_min[i] = model.jnt_range[2 * id];
      arm.q_max[i] = model.jnt_range[2 * id + 1];
    } else {
      const double bound = type == mjJNT_HINGE ? M_PI : 1.0;
      arm.q_min[i] = -bound;
      arm.q_max[i] = bound;
    }
  }
  arm.site_id = mj_name2id(&model, mjOBJ_SITE, site_name.c_str());
  if (arm.site_id < 0) {
    throw std::invalid_argument("MakeArmSpec: expected a site named '" + site_name +
                                "' in the model, found none");
  }
  // the moving bodies: everything below the body of the first joint
  const int root = model.jnt_bodyid[arm.joint_ids.front()];
  for (int b = 1; b < model.nbody; ++b) {
    if (InSubtree(model, b, root)) arm.body_ids.push_back(b);
  }
  if (!InSubtree(model, model.site_bodyid[arm.site_id], root)) {
    throw std::invalid_argument("MakeArmSpec: expected site '" + site_name +
                                "' to move with joint '" + joint_names.front() +
                                "', found it outside that joint's subtree");
  }
  return arm;
}

void SetArmConfiguration(const ArmSpec& arm, const Eigen::VectorXd& q, mjData& data) {
  if (q.size() != arm.size()) {
    throw std::invalid_argument("SetArmConfiguration: expected q of size " +
                                std::to_string(arm.size()) + ", got " + std::to_string(q.size()));
  }
  for (int i = 0; i < arm.size(); ++i) data.qpos[arm.qpos_adr[i]] = q[i];
}

Eigen::VectorXd GetArmConfiguration(const ArmSpec& arm, const mjData& data) {
  Eigen::VectorXd q(arm.size());
  for (int i = 0; i < arm.size(); ++i) q[i] = data.qpos[arm.qpos_adr[i]];
  return q;
}

bool WithinLimits(const ArmSpec& arm, const Eigen::VectorXd& q, double tolerance) {
  if (q.size() != arm.size()) return false;
  for (int i = 0; i < arm.size(); ++i) {
    if (!(q[i] >= arm.q_min[i] - tolerance && q[i] <= arm.q_max[i] + tolerance)) return false;
  }
  return true;
}

}  // namespace ecaif::sim
