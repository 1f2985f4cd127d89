// SkillRunner's motions (sim/skills.h): the IK of the top-down poses above and at a point, the
// planned and straight joint-space paths tracked with a trapezoidal profile by the arm servos,
// and the gripper's close or open held for its grip time. The skills themselves (Pick, Place,
// CheckPlace, rest) are in sim/skills.cc.

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "common/seed.h"
#include "sim/attached_object.h"
#include "sim/ik.h"
#include "sim/skill_robot.h"
#include "sim/skills.h"

namespace ecaif::sim {

namespace {

// Joint-space straight line from a to b with at most `step` rad per joint between points.
std::vector<Eigen::VectorXd> Interpolate(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                         double step) {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / step)));
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i <= n; ++i) {
    path.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  return path;
}

// Arc length (max-norm) reached at time t of a trapezoidal profile over length S.
double TrapezoidArc(double t, double S, double v, double a) {
  const double t_acc = v / a;
  if (S <= v * t_acc) {
    // triangular profile
    const double t_half = std::sqrt(S / a);
    if (t <= t_half) return 0.5 * a * t * t;
    const double td = std::min(t, 2 * t_half) - t_half;
    return 0.5 * S + a * t_half * td - 0.5 * a * td * td;
  }
  const double t_total = S / v + t_acc;
  if (t <= t_acc) return 0.5 * a * t * t;
  if (t <= t_total - t_acc) return 0.5 * v * t_acc + v * (t - t_acc);
  const double td = std::min(t, t_total) - (t_total - t_acc);
  return S - 0.5 * v * t_acc + v * td - 0.5 * a * td * td;
}

double TrapezoidDuration(double S, double v, double a) {
  const double t_acc = v / a;
  if (S <= v * t_acc) return 2 * std::sqrt(S / a);
  return S / v + t_acc;
}

}  // namespace

SkillOutcome SkillRunner::SolvePose(Robot& robot, const Eigen::Vector3d& p_WT,
                                    const Eigen::VectorXd& seed_q, std::uint64_t seed,
                                    std::optional<double> yaw, double free_yaw, Eigen::VectorXd* q,
                                    double* reached_yaw, std::string* detail) {
  const mjModel& model = simulation_.model();
  // the scratch world is the live world, with this arm to be solved
  std::copy_n(simulation_.data().qpos, model.nq, scratch_->qpos);
  TopDownPose pose;
  pose.p_WT = p_WT;
  pose.yaw = free_yaw;
  IkOptions ik;
  ik.max_restarts = options_.ik_restarts;
  const int held = HeldBy(robot);
  ik.allowed_contacts = ExpectedObjectContacts(robot, held);
  if (held >= 0) {
    // the held object moves with the hand: where it is now says nothing about the target pose
    // (the planner checks it, attached, along the path and at the goal)
    const int held_body = simulation_.layout().objects[held].body;
    for (int body : robot.arm.body_ids) ik.allowed_contacts.emplace_back(body, held_body);
  }
  std::mt19937_64 rng(seed);
  IkResult result;
  if (yaw && options_.keep_grasp_yaw) {
    // the given yaw alone first
    pose.yaw = *yaw;
    ik.yaw_symmetric = false;
    result = SolveTopDownIk(model, *scratch_, robot.arm, pose, seed_q, rng, ik);
    pose.yaw = free_yaw;
    ik.yaw_symmetric = true;
  }
  if (result.status != IkStatus::kOk) {
    std::copy_n(simulation_.data().qpos, model.nq, scratch_->qpos);
    result = SolveTopDownIk(model, *scratch_, robot.arm, pose, seed_q, rng, ik);
  }
  *q = result.q;
  if (reached_yaw != nullptr) *reached_yaw = result.yaw;
  switch (result.status) {
    case IkStatus::kOk:
      return SkillOutcome::kOk;
    case IkStatus::kInCollision:
      *detail = "target pose blocked: " + result.collision;
      return SkillOutcome::kNoPath;
    case IkStatus::kNotConverged:
    case IkStatus::kOutOfLimits:
      *detail = std::string("ik ") + IkStatusName(result.status);
      return SkillOutcome::kIkFailed;
  }
  return SkillOutcome::kIkFailed;
}

void SkillRunner::RunGripper(Robot& robot, double ctrl) {
  simulation_.SetControl(robot.gripper, ctrl);
  const int steps = static_cast<int>(options_.grip_time / simulation_.model().opt.timestep);
  simulation_.Step(steps);
}

SkillOutcome SkillRunner::Track(Robot& robot, const std::vector<Eigen::VectorXd>& path,
                                double speed, std::string* detail, const GripSlip* slip) {
  const mjModel& model = simulation_.model();
  const double dt = model.opt.timestep;
  // arc length (max-norm, rad) at every path point
  std::vector<double> arc(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) {
    arc[i] = arc[i - 1] + (path[i] - path[i - 1]).cwiseAbs().maxCoeff();
  }
  const double total = arc.back();
  const double duration = TrapezoidDuration(total, speed, options_.acceleration);
  // velocity feed-forward cancels the servo's damping lag: ctrl = q + (kv / kp) qdot
  std::vector<double> lag(robot.servos.size());
  for (size_t j = 0; j < robot.servos.size(); ++j) {
    const mjtNum* bias = model.actuator_biasprm + mjNBIAS * robot.servos[j];
    lag[j] = bias[1] != 0 ? bias[2] / bias[1] : 0.0;
  }
  size_t segment = 0;
  const int steps = total > 0 ? static_cast<int>(std::ceil(duration / dt)) : 0;
  // an injected slip starts at its fraction of the trajectory (on the first step for a path
  // too short to have steps)
  const int slip_step =
      slip != nullptr ? 1 + static_cast<int>(std::floor(slip->start_fraction * steps)) : -1;
  if (slip != nullptr && steps == 0) {
    simulation_.ScaleActuatorForce(robot.gripper, slip->force_scale,
                                   simulation_.data().time + slip->duration);
  }
  for (int k = 1; k <= steps; ++k) {
    if (k == slip_step) {
      simulation_.ScaleActuatorForce(robot.gripper, slip->force_scale,
                                     simulation_.data().time + slip->duration);
    }
    const double t = k * dt;
    const double s = TrapezoidArc(t, total, speed, options_.acceleration);
    const double s_next = TrapezoidArc(t + dt, total, speed, options_.acceleration);
    while (segment + 2 < path.size() && arc[segment + 1] < s) ++segment;
    const double length = arc[segment + 1] - arc[segment];
    const Eigen::VectorXd direction =
        length > 0 ? Eigen::VectorXd((path[segment + 1] - path[segment]) / length)
                   : Eigen::VectorXd::Zero(path[0].size());
    const double along = std::clamp(s - arc[segment], 0.0, length);
    const Eigen::VectorXd q_ref = path[segment] + direction * along;
    const Eigen::VectorXd qdot_ref = direction * ((s_next - s) / dt);
    for (size_t j = 0; j < robot.servos.size(); ++j) {
      simulation_.SetControl(robot.servos[j], q_ref[j] + lag[j] * qdot_ref[j]);
    }
    if (simulation_.Step(1) == SimStatus::kUnstable) {
      *detail = "simulation unstable while tracking";
      return SkillOutcome::kUnstable;
    }
  }
  // hold the goal until the arm settles
  const Eigen::VectorXd& goal = path.back();
  for (size_t j = 0; j < robot.servos.size(); ++j) {
    simulation_.SetControl(robot.servos[j], goal[j]);
  }
  const int settle_steps = static_cast<int>(options_.settle_timeout / dt);
  for (int k = 0; k < settle_steps; ++k) {
    const Eigen::VectorXd q = CurrentQ(robot);
    double speed_now = 0.0;
    for (int j = 0; j < robot.arm.size(); ++j) {
      speed_now = std::max(speed_now, std::abs(simulation_.data().qvel[robot.arm.dof_adr[j]]));
    }
    if ((q - goal).cwiseAbs().maxCoeff() < options_.settle_tolerance && speed_now < 0.05) {
      return SkillOutcome::kOk;
    }
    if (simulation_.Step(1) == SimStatus::kUnstable) {
      *detail = "simulation unstable while settling";
      return SkillOutcome::kUnstable;
    }
  }
  *detail = "arm did not settle on its goal";
  return SkillOutcome::kTimeout;
}

SkillResult SkillRunner::PlanAndTrack(Robot& robot, const Eigen::VectorXd& q_goal, bool carrying,
                                      double speed, std::uint64_t seed, SkillResult result,
                                      const GripSlip* slip) {
  const mjModel& model = simulation_.model();
  MotionPlanRequest request;
  request.q_start = CurrentQ(robot);
  request.q_goal = q_goal;
  request.qpos_world = Eigen::Map<const Eigen::VectorXd>(simulation_.data().qpos, model.nq);
  const int held = carrying ? HeldBy(robot) : -1;
  request.allowed_contacts = ExpectedObjectContacts(robot, held);
  if (held >= 0) {
    request.carried =
        AttachObject(model, simulation_.data(), robot.arm, simulation_.layout().objects[held].name);
  }
  request.time_limit = options_.plan_time_limit;
  request.seed = seed;
  const MotionPlanResult plan = robot.planner->Plan(request);
  result.planning_times.push_back(plan.planning_time + plan.simplify_time);
  if (plan.status != PlanStatus::kSolved) {
    result.outcome = SkillOutcome::kNoPath;
    result.detail = std::string("plan ") + PlanStatusName(plan.status) + " " + plan.message;
    return result;
  }
  result.outcome = Track(robot, plan.dense_path, speed, &result.detail, slip);
  return result;
}

SkillOutcome SkillRunner::SolveAboveAndAt(Robot& robot, const Eigen::Vector2d& p_W, double z,
                                          std::optional<double> aim_yaw, std::uint64_t seed,
                                          Eigen::VectorXd* q_above, Eigen::VectorXd* q_at,
                                          std::string* detail) {
  const double free_yaw = aim_yaw.value_or(robot.config.grasp_yaw);
  double yaw = 0.0;
  const SkillOutcome above =
      SolvePose(robot, {p_W.x(), p_W.y(), z + options_.approach_height}, CurrentQ(robot),
                common::MixSeed(seed, 0), std::nullopt, free_yaw, q_above, &yaw, detail);
  if (above != SkillOutcome::kOk) return above;
  return SolvePose(robot, {p_W.x(), p_W.y(), z}, *q_above, common::MixSeed(seed, 1), yaw, free_yaw,
                   q_at, nullptr, detail);
}

SkillOutcome SkillRunner::DescendGripLift(Robot& robot, const Eigen::VectorXd& q_above,
                                          const Eigen::VectorXd& q_at, double descend_speed,
                                          double grip_ctrl,
                                          const std::function<double()>& after_grip,
                                          std::string* detail) {
  const double step = options_.planner_options.max_joint_step;
  const SkillOutcome down = Track(robot, Interpolate(q_above, q_at, step), descend_speed, detail);
  if (down != SkillOutcome::kOk) return down;
  RunGripper(robot, grip_ctrl);
  const double lift_speed = after_grip();
  return Track(robot, Interpolate(q_at, q_above, step), lift_speed, detail);
}
}  // namespace ecaif::sim
