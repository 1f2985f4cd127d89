#pragma once

#include <string_view>

#include <mujoco/mujoco.h>

#include "sim/arm.h"
#include "sim/motion_planner.h"

namespace ecaif::sim {

// Joint-space RRT-Connect (OMPL's geometric::RRTConnect) over the arm's joints, bounded by the
// joint limits, against the MuJoCo scene: a state is valid when it is within limits and
// FindCollision finds nothing (the arm's bodies and a carried object are checked; the carried
// object's free joint is set from the hand pose in every check). Each thread that checks states
// gets its own scratch mjData, so the validity checker is const and thread-safe as OMPL requires.
//
// Determinism: every random generator of a plan (the state samplers, the planner's and the
// path simplifier's) is given a local seed derived from MotionPlanRequest::seed, so the same seed
// and inputs give the same path in any process and in any order of calls; OMPL's global
// RNG::setSeed is not used. The search itself is bounded by the time limit, and a search cut by
// it is reported as kNoPath; the simplification (OMPL's PathSimplifier, bounded by step counts
// rather than time, see MotionPlannerOptions::smooth) has no time limit. Creating a planner
// lowers OMPL's global log level to warnings.
class RrtConnectPlanner final : public MotionPlanner {
 public:
  // Plans for `arm` of `model`, which must outlive the planner. Throws std::invalid_argument when
  // options are out of range or the arm's limits are empty (q_min >= q_max for some joint).
  RrtConnectPlanner(const mjModel& model, const ArmSpec& arm, const MotionPlannerOptions& options);

  // The registry name, "rrt_connect".
  std::string_view name() const override { return "rrt_connect"; }

  // See MotionPlanner::Plan.
  MotionPlanResult Plan(const MotionPlanRequest& request) override;

 private:
  const mjModel& model_;
  ArmSpec arm_;
  MotionPlannerOptions options_;
};

}  // namespace ecaif::sim
