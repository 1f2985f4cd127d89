#include "sim/ompl/rrt_connect_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "common/seed.h"
#include "sim/collision.h"

namespace ecaif::sim {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;

// well-spread 32-bit local seeds from one 64-bit seed and a stream index: the low 32 bits of
// the project's seed mixer (common/seed.h), 1 in place of 0
std::uint_fast32_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  // OMPL seeds must be non-zero
  const auto local = static_cast<std::uint_fast32_t>(common::MixSeed(seed, stream) & 0xffffffffULL);
  return local == 0 ? 1 : local;
}

// a uniform sampler whose generator is seeded locally, not from OMPL's global seed sequence
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

using MjDataPtr = std::unique_ptr<mjData, void (*)(mjData*)>;

// the shared, read-only facts of one plan's validity checks
struct CheckContext {
  const mjModel* model = nullptr;
  const ArmSpec* arm = nullptr;
  Eigen::VectorXd qpos_world;  // model.nq
  std::optional<AttachedObject> carried;
  CollisionFilter filter;
  Eigen::Vector3d tool_zone_min;  // m, world frame
  Eigen::Vector3d tool_zone_max;
};

// checks one arm configuration in `data`; fills `why` on a collision when asked
bool CheckConfiguration(const CheckContext& ctx, mjData& data, const Eigen::VectorXd& q,
                        std::string* why) {
  SetArmConfiguration(*ctx.arm, q, data);
  mj_kinematics(ctx.model, &data);
  // the configured safety zone of the tool
  const Eigen::Vector3d p_WT =
      Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * ctx.arm->site_id);
  if ((p_WT.array() < ctx.tool_zone_min.array()).any() ||
      (p_WT.array() > ctx.tool_zone_max.array()).any()) {
    if (why != nullptr) {
      *why = "tool at (" + std::to_string(p_WT.x()) + ", " + std::to_string(p_WT.y()) + ", " +
             std::to_string(p_WT.z()) + ") outside the safety zone";
    }
    return false;
  }
  if (ctx.carried) {
    // the carried object rides on the hand: set its pose, then its kinematics
    PlaceAttachedObject(*ctx.model, data, *ctx.arm, *ctx.carried);
    mj_kinematics(ctx.model, &data);
  }
  const std::optional<Collision> hit = FindCollisionAfterKinematics(*ctx.model, data, ctx.filter);
  if (hit && why != nullptr) *why = DescribeCollision(*ctx.model, *hit);
  return !hit;
}

MjDataPtr MakeScratch(const CheckContext& ctx) {
  MjDataPtr data(mj_makeData(ctx.model), mj_deleteData);
  if (!data) throw std::runtime_error("RrtConnectPlanner: mj_makeData failed");
  for (int i = 0; i < ctx.model->nq; ++i) data->qpos[i] = ctx.qpos_world[i];
  return data;
}

// OMPL's validity checker: const and thread-safe, one scratch mjData per calling thread
class MujocoValidityChecker : public ob::StateValidityChecker {
 public:
  MujocoValidityChecker(const ob::SpaceInformationPtr& si, const CheckContext& ctx)
      : ob::StateValidityChecker(si), ctx_(ctx) {}

  bool isValid(const ob::State* state) const override {
    if (!si_->satisfiesBounds(state)) return false;
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values, ctx_.arm->size());
    return CheckConfiguration(ctx_, Scratch(), q, nullptr);
  }

 private:
  mjData& Scratch() const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = scratch_.find(std::this_thread::get_id());
    if (it == scratch_.end()) {
      it = scratch_.emplace(std::this_thread::get_id(), MakeScratch(ctx_)).first;
    }
    return *it->second;
  }

  const CheckContext& ctx_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::thread::id, MjDataPtr> scratch_;
};

void CheckSize(const char* what, const Eigen::VectorXd& v, int expected) {
  if (v.size() != expected) {
    throw std::invalid_argument(std::string("MotionPlanRequest: expected ") + what + " of size " +
                                std::to_string(expected) + ", got " + std::to_string(v.size()));
  }
}

std::string LimitViolation(const ArmSpec& arm, const Eigen::VectorXd& q) {
  for (int i = 0; i < arm.size(); ++i) {
    if (!(q[i] >= arm.q_min[i] && q[i] <= arm.q_max[i])) {
      return "joint '" + arm.joint_names[i] + "' at " + std::to_string(q[i]) + " outside [" +
             std::to_string(arm.q_min[i]) + ", " + std::to_string(arm.q_max[i]) + "]";
    }
  }
  return {};
}

Eigen::VectorXd ToVector(const ob::State* state, int n) {
  return Eigen::Map<const Eigen::VectorXd>(state->as<ob::RealVectorStateSpace::StateType>()->values,
                                           n);
}

// The validity checks' shared facts for one request: the world's qpos (qpos0 when the request
// gives none), the carried object, the checked bodies and allowed pairs, the tool's zone.
CheckContext MakeCheckContext(const mjModel& model, const ArmSpec& arm,
                              const MotionPlannerOptions& options,
                              const MotionPlanRequest& request) {
  CheckContext ctx;
  ctx.model = &model;
  ctx.arm = &arm;
  ctx.qpos_world = request.qpos_world.size() != 0
                       ? request.qpos_world
                       : Eigen::Map<const Eigen::VectorXd>(model.qpos0, model.nq).eval();
  ctx.carried = request.carried;
  ctx.filter.checked_bodies = arm.body_ids;
  if (request.carried) ctx.filter.checked_bodies.push_back(request.carried->body_id);
  ctx.filter.allowed_body_pairs = request.allowed_contacts;
  ctx.filter.tolerance = options.collision_tolerance;
  ctx.tool_zone_min = request.tool_zone_min;
  ctx.tool_zone_max = request.tool_zone_max;
  if (!(request.tool_zone_min.array() <= request.tool_zone_max.array()).all()) {
    throw std::invalid_argument("MotionPlanRequest: expected tool_zone_min <= tool_zone_max");
  }
  return ctx;
}

// Appends to `dense` the points of the segment a -> b after a (b included), no joint moving
// more than `max_step` rad between points.
void AppendDenseSegment(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double max_step,
                        std::vector<Eigen::VectorXd>* dense) {
  const int steps =
      std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / max_step)));
  for (int k = 1; k < steps; ++k) dense->push_back(a + (b - a) * (static_cast<double>(k) / steps));
  dense->push_back(b);
}

// Checks the start and the goal (limits, then validity) and, when asked, the straight
// joint-space line between them. Returns true when `result` is final: an invalid end (its
// status and reason) or a free straight line (solved, its path); false when a search is needed
// (result.planning_time then holds the line's check).
bool CheckEndsAndStraightLine(const CheckContext& ctx, const ArmSpec& arm,
                              const MotionPlannerOptions& options, const MotionPlanRequest& request,
                              MotionPlanResult& result) {
  MjDataPtr data = MakeScratch(ctx);
  // records `status` and the reason when `q` (the `end`: "start" or "goal") is out of limits
  // or invalid; returns true then
  const auto rejected = [&](const Eigen::VectorXd& q, const char* end, PlanStatus status) {
    std::string why = LimitViolation(arm, q);
    if (why.empty() && !CheckConfiguration(ctx, *data, q, &why)) {
      why = std::string(end) + " invalid: " + why;
    }
    if (why.empty()) return false;
    result.status = status;
    result.message = why;
    return true;
  };
  if (rejected(request.q_start, "start", PlanStatus::kStartInvalid) ||
      rejected(request.q_goal, "goal", PlanStatus::kGoalInvalid)) {
    return true;
  }
  if (!options.try_straight_line) return false;
  const auto t0 = Clock::now();
  const Eigen::VectorXd delta = request.q_goal - request.q_start;
  const int steps = std::max(
      1, static_cast<int>(std::ceil(delta.cwiseAbs().maxCoeff() / options.max_joint_step)));
  bool free = true;
  for (int k = 1; k < steps && free; ++k) {
    const Eigen::VectorXd q = request.q_start + delta * (static_cast<double>(k) / steps);
    free = CheckConfiguration(ctx, *data, q, nullptr);
  }
  result.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!free) return false;
  result.waypoints = {request.q_start, request.q_goal};
  for (int k = 0; k < steps; ++k) {
    result.dense_path.push_back(request.q_start + delta * (static_cast<double>(k) / steps));
  }
  result.dense_path.push_back(request.q_goal);
  result.status = PlanStatus::kSolved;
  return true;
}

// The arm's joint space bounded by its limits, with samplers seeded from `seed` (streams 16,
// 17, ... in the order OMPL asks for them), checked by `ctx` every max_joint_step rad.
ob::SpaceInformationPtr MakeSpaceInformation(const ArmSpec& arm, const CheckContext& ctx,
                                             double max_joint_step, std::uint64_t seed) {
  const int n = arm.size();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, arm.q_min[i]);
    bounds.setHigh(i, arm.q_max[i]);
  }
  space->setBounds(bounds);
  auto sampler_count = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, sampler_count](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, DeriveSeed(seed, 16 + (*sampler_count)++));
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<MujocoValidityChecker>(si, ctx));
  si->setStateValidityCheckingResolution(max_joint_step / space->getMaximumExtent());
  si->setup();
  return si;
}

}  // namespace

RrtConnectPlanner::RrtConnectPlanner(const mjModel& model, const ArmSpec& arm,
                                     const MotionPlannerOptions& options)
    : model_(model), arm_(arm), options_(options) {
  if (!(options.max_joint_step > 0)) {
    throw std::invalid_argument("MotionPlannerOptions: expected max_joint_step > 0, got " +
                                std::to_string(options.max_joint_step));
  }
  if (!(options.range >= 0)) {
    throw std::invalid_argument("MotionPlannerOptions: expected range >= 0, got " +
                                std::to_string(options.range));
  }
  if (!(options.collision_tolerance >= 0)) {
    throw std::invalid_argument("MotionPlannerOptions: expected collision_tolerance >= 0, got " +
                                std::to_string(options.collision_tolerance));
  }
  if (arm.size() == 0 || arm.q_min.size() != arm.size() || arm.q_max.size() != arm.size()) {
    throw std::invalid_argument("RrtConnectPlanner: expected an arm with joints and limits, got " +
                                std::to_string(arm.size()) + " joints");
  }
  for (int i = 0; i < arm.size(); ++i) {
    if (!(arm.q_min[i] < arm.q_max[i])) {
      throw std::invalid_argument("RrtConnectPlanner: expected q_min < q_max for joint '" +
                                  arm.joint_names[i] + "', got [" + std::to_string(arm.q_min[i]) +
                                  ", " + std::to_string(arm.q_max[i]) + "]");
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

MotionPlanResult RrtConnectPlanner::Plan(const MotionPlanRequest& request) {
  const int n = arm_.size();
  CheckSize("q_start", request.q_start, n);
  CheckSize("q_goal", request.q_goal, n);
  if (request.qpos_world.size() != 0) CheckSize("qpos_world", request.qpos_world, model_.nq);
  if (!(request.time_limit > 0)) {
    throw std::invalid_argument("MotionPlanRequest: expected time_limit > 0 s, got " +
                                std::to_string(request.time_limit));
  }
  const CheckContext ctx = MakeCheckContext(model_, arm_, options_, request);
  MotionPlanResult result;
  if (CheckEndsAndStraightLine(ctx, arm_, options_, request, result)) return result;

  // the problem: one start, one goal state in the seeded joint space
  const std::uint64_t seed = request.seed;
  const ob::SpaceInformationPtr si = MakeSpaceInformation(arm_, ctx, options_.max_joint_step, seed);
  ob::ScopedState<> start(si->getStateSpace());
  ob::ScopedState<> goal(si->getStateSpace());
  for (int i = 0; i < n; ++i) {
    start[i] = request.q_start[i];
    goal[i] = request.q_goal[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);

  // the search, bounded by the time limit
  auto planner = std::make_shared<SeededRrtConnect>(si, DeriveSeed(seed, 0));
  if (options_.range > 0) planner->setRange(options_.range);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto t0 = Clock::now();
  const ob::PlannerStatus solved =
      planner->solve(ob::timedPlannerTerminationCondition(request.time_limit));
  result.planning_time += std::chrono::duration<double>(Clock::now() - t0).count();
  if (solved != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();

  // shortcut and smooth the path
  if (options_.simplify && path.getStateCount() > 2) {
    const auto t1 = Clock::now();
    SeededSimplifier simplifier(si, DeriveSeed(seed, 1));
    if (options_.smooth) {
      simplifier.simplifyMax(path);
    } else {
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path);
      simplifier.reduceVertices(path);
    }
    result.simplify_time = std::chrono::duration<double>(Clock::now() - t1).count();
  }

  // waypoints, then the dense path: no joint moves more than max_joint_step between points
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    result.waypoints.push_back(ToVector(path.getState(i), n));
  }
  result.waypoints.front() = request.q_start;
  result.waypoints.back() = request.q_goal;
  result.dense_path.push_back(result.waypoints.front());
  for (std::size_t i = 1; i < result.waypoints.size(); ++i) {
    AppendDenseSegment(result.waypoints[i - 1], result.waypoints[i], options_.max_joint_step,
                       &result.dense_path);
  }
  result.status = PlanStatus::kSolved;
  return result;
}

}  // namespace ecaif::sim
