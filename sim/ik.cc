#include "sim/ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace ecaif::sim {

namespace {

using Matrix3Row = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// errors of the tool site against a target, from scratch's current kinematics
struct PoseError {
  Eigen::Vector3d e_p;  // p_target - p, world frame, m
  Eigen::Vector3d e_r;  // log(R_target R^T), world frame, rad
};

PoseError ComputeError(const mjData& data, int site_id, const Eigen::Vector3d& p_target,
                       const Eigen::Matrix3d& R_target) {
  const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * site_id);
  const Eigen::Matrix3d R = Eigen::Map<const Matrix3Row>(data.site_xmat + 9 * site_id);
  const Eigen::AngleAxisd aa(R_target * R.transpose());
  return {p_target - p, aa.angle() * aa.axis()};
}

void CheckOptions(const IkOptions& o) {
  auto fail = [](const std::string& what, double got) {
    throw std::invalid_argument("IkOptions: expected " + what + ", got " + std::to_string(got));
  };
  if (o.max_iterations < 1) fail("max_iterations >= 1", o.max_iterations);
  if (o.max_restarts < 0) fail("max_restarts >= 0", o.max_restarts);
  if (!(o.damping >= 0)) fail("damping >= 0", o.damping);
  if (!(o.step > 0 && o.step <= 1)) fail("step in (0, 1]", o.step);
  if (!(o.max_step > 0)) fail("max_step > 0", o.max_step);
  if (!(o.position_tolerance > 0)) fail("position_tolerance > 0", o.position_tolerance);
  if (!(o.rotation_tolerance > 0)) fail("rotation_tolerance > 0", o.rotation_tolerance);
  if (!(o.rotation_weight > 0)) fail("rotation_weight > 0", o.rotation_weight);
  if (!(o.collision_tolerance >= 0)) fail("collision_tolerance >= 0", o.collision_tolerance);
}

// one damped-least-squares descent from q (in place); returns true when converged
struct Descent {
  bool converged = false;
  double position_error = 0;
  double rotation_error = 0;
  int iterations = 0;
};

Descent Descend(const mjModel& model, mjData& scratch, const ArmSpec& arm,
                const Eigen::Vector3d& p_target, const Eigen::Matrix3d& R_target,
                const IkOptions& options, bool project, Eigen::VectorXd& q) {
  const int n = arm.size();
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, model.nv);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacr(3, model.nv);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::Matrix<double, 6, 1> e;
  const double w = options.rotation_weight;
  const double lambda2 = options.damping * options.damping;
  Descent out;
  double best = std::numeric_limits<double>::infinity();
  int since_best = 0;
  for (int it = 0; it <= options.max_iterations; ++it) {
    // forward kinematics of the current guess
    SetArmConfiguration(arm, q, scratch);
    mj_kinematics(&model, &scratch);
    const PoseError err = ComputeError(scratch, arm.site_id, p_target, R_target);
    out.position_error = err.e_p.norm();
    out.rotation_error = err.e_r.norm();
    out.iterations = it;
    if (out.position_error < options.position_tolerance &&
        out.rotation_error < options.rotation_tolerance) {
      out.converged = true;
      return out;
    }
    if (it == options.max_iterations) break;

    // give up on a stalled descent (a local minimum or an unreachable pose)
    const double total = out.position_error + w * out.rotation_error;
    if (total < 0.99 * best) {
      best = total;
      since_best = 0;
    } else if (++since_best > 40) {
      break;
    }

    // dq = J^T (J J^T + lambda^2 I)^-1 e on the weighted 6-vector error
    mj_comPos(&model, &scratch);
    mj_jacSite(&model, &scratch, jacp.data(), jacr.data(), arm.site_id);
    for (int i = 0; i < n; ++i) {
      J.block<3, 1>(0, i) = jacp.col(arm.dof_adr[i]);
      J.block<3, 1>(3, i) = w * jacr.col(arm.dof_adr[i]);
    }
    e.head<3>() = err.e_p;
    e.tail<3>() = w * err.e_r;
    Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    JJt.diagonal().array() += lambda2;
    Eigen::VectorXd dq = J.transpose() * JJt.ldlt().solve(e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step) dq *= options.max_step / largest;
    q += options.step * dq;
    if (project) q = q.cwiseMax(arm.q_min).cwiseMin(arm.q_max);
  }
  return out;
}

// shifts revolute joints by multiples of 2 pi into their limits where possible
void WrapIntoLimits(const mjModel& model, const ArmSpec& arm, Eigen::VectorXd& q) {
  for (int i = 0; i < arm.size(); ++i) {
    if (model.jnt_type[arm.joint_ids[i]] != mjJNT_HINGE) continue;
    while (q[i] > arm.q_max[i] && q[i] - 2 * M_PI >= arm.q_min[i]) q[i] -= 2 * M_PI;
    while (q[i] < arm.q_min[i] && q[i] + 2 * M_PI <= arm.q_max[i]) q[i] += 2 * M_PI;
  }
}

// shifts revolute joints by multiples of 2 pi toward q_ref, staying within limits: the same pose,
// and the shortest joint motion from the seed
void WrapTowards(const mjModel& model, const ArmSpec& arm, const Eigen::VectorXd& q_ref,
                 Eigen::VectorXd& q) {
  for (int i = 0; i < arm.size(); ++i) {
    if (model.jnt_type[arm.joint_ids[i]] != mjJNT_HINGE) continue;
    while (q[i] - q_ref[i] > M_PI && q[i] - 2 * M_PI >= arm.q_min[i]) q[i] -= 2 * M_PI;
    while (q_ref[i] - q[i] > M_PI && q[i] + 2 * M_PI <= arm.q_max[i]) q[i] += 2 * M_PI;
  }
}

int Rank(IkStatus status) {
  switch (status) {
    case IkStatus::kOk:
      return 3;
    case IkStatus::kInCollision:
      return 2;
    case IkStatus::kOutOfLimits:
      return 1;
    case IkStatus::kNotConverged:
      return 0;
  }
  return 0;
}

}  // namespace

Eigen::Matrix3d TopDownRotation(double yaw) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, s, 0,  //
      s, -c, 0,  //
      0, 0, -1;
  return R;
}

const char* IkStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kNotConverged:
      return "not_converged";
    case IkStatus::kInCollision:
      return "in_collision";
    case IkStatus::kOutOfLimits:
      return "out_of_limits";
  }
  return "unknown";
}

namespace {

// One SolveTopDownIk call: its inputs, the collision filter of its checks and the best result
// so far (ranked by status, then by the sum of its position and rotation errors).
class TopDownSearch {
 public:
  TopDownSearch(const mjModel& model, mjData& scratch, const ArmSpec& arm, const IkOptions& options,
                const Eigen::VectorXd& q_seed)
      : model_(model), scratch_(scratch), arm_(arm), options_(options) {
    filter_.checked_bodies = arm.body_ids;
    filter_.checked_bodies.insert(filter_.checked_bodies.end(),
                                  options.extra_checked_bodies.begin(),
                                  options.extra_checked_bodies.end());
    filter_.allowed_body_pairs = options.allowed_contacts;
    filter_.tolerance = options.collision_tolerance;
    best_.q = q_seed;
    best_.position_error = std::numeric_limits<double>::infinity();
  }

  // Descents within the limits: the seed (clamped into them) for the first attempt of each
  // yaw, uniform samples from `rng` after that, until one is ok or the restarts run out.
  void Restarts(const TopDownPose& X_WT, const Eigen::VectorXd& q_start0, int yaw_count,
                std::mt19937_64& rng) {
    for (int attempt = 0; attempt <= options_.max_restarts && best_.status != IkStatus::kOk;
         ++attempt) {
      Eigen::VectorXd q = q_start0;
      if (attempt >= yaw_count) {
        for (int i = 0; i < arm_.size(); ++i) {
          q[i] = std::uniform_real_distribution<double>(arm_.q_min[i], arm_.q_max[i])(rng);
        }
      }
      const double yaw = X_WT.yaw + (attempt % yaw_count) * M_PI;
      const Descent d =
          Descend(model_, scratch_, arm_, X_WT.p_WT, TopDownRotation(yaw), options_, true, q);
      if (d.converged) WrapTowards(model_, arm_, q_start0, q);
      ++best_.attempts;
      best_.iterations += d.iterations;
      std::string collision;
      const IkStatus status = d.converged ? Classify(q, collision) : IkStatus::kNotConverged;
      Consider(status, q, d, yaw, collision);
    }
  }

  // Unprojected descents from the seed, one per yaw: whether the pose is reachable at all,
  // outside the limits (kOutOfLimits) or inside them after wrapping.
  void BeyondLimits(const TopDownPose& X_WT, const Eigen::VectorXd& q_start0, int yaw_count) {
    for (int k = 0; k < yaw_count; ++k) {
      Eigen::VectorXd q = q_start0;
      const double yaw = X_WT.yaw + k * M_PI;
      const Descent d =
          Descend(model_, scratch_, arm_, X_WT.p_WT, TopDownRotation(yaw), options_, false, q);
      best_.iterations += d.iterations;
      if (!d.converged) continue;
      WrapIntoLimits(model_, arm_, q);
      std::string collision;
      const IkStatus status =
          WithinLimits(arm_, q) ? Classify(q, collision) : IkStatus::kOutOfLimits;
      Consider(status, q, d, yaw, collision);
    }
  }

  // The best result so far.
  const IkResult& best() const { return best_; }

 private:
  // keeps the candidate when it ranks above the best so far
  void Consider(IkStatus status, const Eigen::VectorXd& q, const Descent& d, double yaw,
                const std::string& collision) {
    const bool better =
        Rank(status) > Rank(best_.status) ||
        (Rank(status) == Rank(best_.status) &&
         d.position_error + d.rotation_error < best_.position_error + best_.rotation_error);
    if (!better) return;
    best_.status = status;
    best_.q = q;
    best_.position_error = d.position_error;
    best_.rotation_error = d.rotation_error;
    best_.yaw = yaw;
    best_.collision = collision;
  }

  // classifies a converged, in-limits solution by its contacts
  IkStatus Classify(const Eigen::VectorXd& q, std::string& collision) {
    if (!options_.check_collision) return IkStatus::kOk;
    SetArmConfiguration(arm_, q, scratch_);
    const std::optional<Collision> hit = FindCollision(model_, scratch_, filter_);
    if (!hit) return IkStatus::kOk;
    collision = DescribeCollision(model_, *hit);
    return IkStatus::kInCollision;
  }

  const mjModel& model_;
  mjData& scratch_;
  const ArmSpec& arm_;
  const IkOptions& options_;
  CollisionFilter filter_;
  IkResult best_;
};

}  // namespace

IkResult SolveTopDownIk(const mjModel& model, mjData& scratch, const ArmSpec& arm,
                        const TopDownPose& X_WT, const Eigen::VectorXd& q_seed,
                        std::mt19937_64& rng, const IkOptions& options) {
  CheckOptions(options);
  if (q_seed.size() != arm.size()) {
    throw std::invalid_argument("SolveTopDownIk: expected q_seed of size " +
                                std::to_string(arm.size()) + ", got " +
                                std::to_string(q_seed.size()));
  }
  TopDownSearch search(model, scratch, arm, options, q_seed);
  const int yaw_count = options.yaw_symmetric ? 2 : 1;
  const Eigen::VectorXd q_start0 = q_seed.cwiseMax(arm.q_min).cwiseMin(arm.q_max);
  search.Restarts(X_WT, q_start0, yaw_count, rng);
  // nothing converged within limits: is the pose reachable at all, outside the limits?
  if (search.best().status == IkStatus::kNotConverged) {
    search.BeyondLimits(X_WT, q_start0, yaw_count);
  }
  // leave the scratch data at the reported configuration
  const IkResult& best = search.best();
  SetArmConfiguration(arm, best.q, scratch);
  mj_kinematics(&model, &scratch);
  mj_collision(&model, &scratch);
  return best;
}

}  // namespace ecaif::sim
