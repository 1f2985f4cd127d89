#pragma once

#include <random>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/arm.h"
#include "sim/collision.h"

namespace ecaif::sim {

// A top-down hand pose: the tool site T at position p_WT (m, world frame W), its z axis pointing
// straight down (-z of W, the approach direction) and its x axis turned by `yaw` (rad, about +z of
// W, from +x of W). The rotation is R_WT = TopDownRotation(yaw).
struct TopDownPose {
  // Position of the tool site in the world frame, m.
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
  // Rotation of the tool x axis about the world z axis, rad.
  double yaw = 0.0;
};

// Returns R_WT of a top-down hand with the given yaw (rad): columns x_T = (cos yaw, sin yaw, 0),
// y_T = (sin yaw, -cos yaw, 0), z_T = (0, 0, -1).
Eigen::Matrix3d TopDownRotation(double yaw);

// Outcome of an IK solve, best first: kOk beats kInCollision beats kOutOfLimits beats
// kNotConverged when several attempts end differently.
enum class IkStatus {
  // Converged within tolerance, joints within limits, collision-free (up to allowed contacts).
  kOk,
  // No attempt reached the pose within tolerance (e.g. the point is beyond the arm's reach).
  kNotConverged,
  // The pose was reached within limits, but every such solution collides.
  kInCollision,
  // The pose was reached only with a joint outside its limits.
  kOutOfLimits,
};

// Name of a status, e.g. "ok", "not_converged", "in_collision", "out_of_limits".
const char* IkStatusName(IkStatus status);

// Options of SolveTopDownIk. The defaults suit arms of up to about 1 m reach.
struct IkOptions {
  // Damped-least-squares iterations per attempt.
  int max_iterations = 300;
  // Attempts after the first (which starts at q_seed); each starts at a configuration drawn
  // uniformly within the joint limits from the caller's RNG. Must be >= 0.
  int max_restarts = 20;
  // Damping lambda of dq = J^T (J J^T + lambda^2 I)^-1 e, in units of the weighted error.
  double damping = 1e-3;
  // Step scale (the "DT" of Pinocchio's example) applied to every dq, in (0, 1].
  double step = 0.8;
  // Largest joint change per iteration, rad (or m); larger steps are scaled down.
  double max_step = 0.3;
  // Converged when the position error is below this, m.
  double position_tolerance = 1e-4;
  // Converged when the rotation error (angle of R_WT_target^T R_WT) is below this, rad.
  double rotation_tolerance = 1e-3;
  // Length, m, that weighs one radian of rotation error against position error in the step.
  double rotation_weight = 0.2;
  // When true, yaw and yaw + pi are equally good goals (a two-finger gripper is symmetric):
  // attempts alternate between them and IkResult::yaw says which one was reached.
  bool yaw_symmetric = true;
  // When true, a converged solution must be collision-free in the scratch data.
  bool check_collision = true;
  // Unordered body-id pairs whose contacts a grasp is expected to make (pads with the object);
  // these do not make a solution collide. Bodies of the arm are always checked.
  std::vector<std::pair<int, int>> allowed_contacts;
  // Extra bodies whose contacts are checked besides the arm's (e.g. a carried object).
  std::vector<int> extra_checked_bodies;
  // Penetration, m, below which a contact is ignored (CollisionFilter::tolerance).
  double collision_tolerance = 1e-4;
};

// Result of SolveTopDownIk.
struct IkResult {
  // What happened; see IkStatus.
  IkStatus status = IkStatus::kNotConverged;
  // Arm configuration, rad, size arm.size(): the solution when status is kOk, otherwise the best
  // configuration found (closest to the pose), for diagnosis only.
  Eigen::VectorXd q;
  // Position error |p_WT(q) - p_WT_target|, m.
  double position_error = 0.0;
  // Rotation error (angle between the reached and the target tool frames), rad.
  double rotation_error = 0.0;
  // The target yaw that q reaches, rad: the requested yaw, or yaw + pi if yaw_symmetric.
  double yaw = 0.0;
  // Attempts made (1 + restarts used) and iterations summed over them.
  int attempts = 0;
  int iterations = 0;
  // When status is kInCollision: description of the deepest offending contact (DescribeCollision).
  std::string collision;
};

// Solves the arm's joint configuration that puts the tool site at the top-down pose X_WT, by
// damped least squares on mj_jacSite (Pinocchio's inverse-kinematics example, with the error
// of position and rotation in the world frame), the joints kept within their limits by
// projection after every step, with seeded random restarts. A converged solution's revolute
// joints are then shifted by multiples of 2 pi (same pose) to lie as close to q_seed as the
// limits allow, so that the motion from the seed is short.
//
// `scratch` holds the state of the rest of the world (other robots, the object) in its qpos; only
// the arm's qpos entries are changed, and on return they hold IkResult::q with the kinematics
// and contacts of that configuration computed. It must be made from `model` and must not be the
// simulation's live data. `q_seed` (size arm.size()) starts the first attempt; restarts are drawn
// from `rng`, which the caller owns, so the same seed and inputs give the same result.
// Expected failures come back as IkStatus; throws std::invalid_argument when q_seed has the
// wrong size, the options are out of range, or a body id is out of range.
IkResult SolveTopDownIk(const mjModel& model, mjData& scratch, const ArmSpec& arm,
                        const TopDownPose& X_WT, const Eigen::VectorXd& q_seed,
                        std::mt19937_64& rng, const IkOptions& options = {});

}  // namespace ecaif::sim
