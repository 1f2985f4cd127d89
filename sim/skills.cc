// The skills of SkillRunner (sim/skills.h): the runner built from the robots' bindings, what a
// hand holds, and Pick, Place, CheckPlace, Move and the rest motions. Their motions (poses,
// tracking, the gripper) are in sim/skill_motion.cc.

#include "sim/skills.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "common/seed.h"
#include "sim/skill_robot.h"

namespace ecaif::sim {

namespace {

// Returns the bodies on the paths from each pad body up to their lowest common ancestor (the
// palm), that ancestor included, without duplicates.
std::vector<int> HandBodies(const mjModel& model, int left_pad, int right_pad) {
  std::vector<int> left_chain;
  for (int b = left_pad; b > 0; b = model.body_parentid[b]) left_chain.push_back(b);
  std::vector<int> bodies;
  for (int b = right_pad; b > 0; b = model.body_parentid[b]) {
    const auto common = std::find(left_chain.begin(), left_chain.end(), b);
    if (common != left_chain.end()) {
      bodies.insert(bodies.end(), left_chain.begin(), common + 1);
      return bodies;
    }
    bodies.push_back(b);
  }
  bodies.insert(bodies.end(), left_chain.begin(), left_chain.end());
  return bodies;
}

// Returns true, filling `result` with kOutsideSafetyZone, when the target lies beyond the
// robot's safety zone; nothing moves then.
bool OutsideSafetyZone(const RobotConfig& config, const Eigen::Vector2d& p_W, SkillResult* result) {
  if (!config.safety_x_max || p_W.x() <= *config.safety_x_max) return false;
  result->outcome = SkillOutcome::kOutsideSafetyZone;
  result->detail = "target x beyond the safety zone";
  return true;
}

}  // namespace

const char* SkillOutcomeName(SkillOutcome outcome) {
  switch (outcome) {
    case SkillOutcome::kOk:
      return "ok";
    case SkillOutcome::kNothingToGrasp:
      return "nothing_to_grasp";
    case SkillOutcome::kNoPath:
      return "no_path";
    case SkillOutcome::kIkFailed:
      return "ik_failed";
    case SkillOutcome::kOutsideSafetyZone:
      return "outside_safety_zone";
    case SkillOutcome::kGraspLost:
      return "grasp_lost";
    case SkillOutcome::kTimeout:
      return "timeout";
    case SkillOutcome::kUnstable:
      return "unstable";
  }
  return "unknown";
}

SkillRunner::SkillRunner(Simulation& simulation, const std::vector<RobotModel>& robots,
                         const SkillOptions& options)
    : simulation_(simulation), options_(options) {
  const mjModel& model = simulation_.model();
  const CellLayout& layout = simulation_.layout();
  for (const RobotModel& bound : robots) {
    auto robot = std::make_unique<Robot>();
    robot->config = bound.config;
    robot->prefix = bound.prefix;
    robot->arm = bound.arm;
    robot->servos = bound.servos;
    robot->gripper = bound.gripper;
    robot->kinematics = bound.kinematics;
    robot->left_pad_body = model.geom_bodyid[bound.left_pad];
    robot->right_pad_body = model.geom_bodyid[bound.right_pad];
    robot->hand_bodies = HandBodies(model, robot->left_pad_body, robot->right_pad_body);
    for (size_t h = 0; h < layout.hands.size(); ++h) {
      if (layout.hands[h].robot == bound.prefix) robot->hand = static_cast<int>(h);
    }
    if (robot->hand < 0) {
      throw std::invalid_argument("SkillRunner: robot '" + bound.prefix +
                                  "' has no hand in the simulation's layout");
    }
    robot->q_rest = GetArmConfiguration(robot->arm, simulation_.data());
    robot->planner =
        MakeMotionPlanner(options_.planner, model, robot->arm, options_.planner_options);
    robots_.push_back(std::move(robot));
  }
  scratch_.reset(mj_makeData(&model));
}

SkillRunner::~SkillRunner() = default;

int SkillRunner::RobotIndex(const std::string& prefix) const {
  for (size_t i = 0; i < robots_.size(); ++i) {
    if (robots_[i]->prefix == prefix) return static_cast<int>(i);
  }
  throw std::invalid_argument("SkillRunner: no robot '" + prefix + "'");
}

const Eigen::VectorXd& SkillRunner::rest_configuration(int robot) const {
  return robots_.at(robot)->q_rest;
}

Eigen::VectorXd SkillRunner::CurrentQ(const Robot& robot) const {
  return GetArmConfiguration(robot.arm, simulation_.data());
}

bool SkillRunner::Holding(int robot) const { return HeldBy(*robots_.at(robot)) >= 0; }

int SkillRunner::HeldObject(int robot) const { return HeldBy(*robots_.at(robot)); }

int SkillRunner::HeldBy(const Robot& robot) const {
  return simulation_.Observe().hands[robot.hand].held_object;
}

double SkillRunner::GraspHeight(const Robot& robot) const {
  return options_.grasp_height >= 0 ? options_.grasp_height : robot.config.grasp_height;
}

double SkillRunner::PadDepthAtGap(const Robot& robot, double gap) const {
  return robot.kinematics.PadDepth(robot.kinematics.CommandForGap(gap));
}

double SkillRunner::ObjectWidthNear(const Eigen::Vector2d& p_W) const {
  const mjModel& model = simulation_.model();
  const mjData& data = simulation_.data();
  double best = -1.0;
  double width = 0.0;
  for (const ObjectLayout& object : simulation_.layout().objects) {
    const mjtNum* p = data.xpos + 3 * object.body;
    const double distance = std::hypot(p[0] - p_W.x(), p[1] - p_W.y());
    if (best >= 0 && distance >= best) continue;
    best = distance;
    const mjtNum* size = model.geom_size + 3 * object.geom;
    width = 2.0 * std::min(size[0], size[1]);
  }
  return width;
}

std::vector<std::pair<int, int>> SkillRunner::ExpectedObjectContacts(const Robot& robot,
                                                                     int held) const {
  // the pads always (they close on an object); the rest of the hand only with the held one
  std::vector<std::pair<int, int>> contacts;
  for (const ObjectLayout& object : simulation_.layout().objects) {
    contacts.emplace_back(robot.left_pad_body, object.body);
    contacts.emplace_back(robot.right_pad_body, object.body);
  }
  if (held < 0) return contacts;
  const int held_body = simulation_.layout().objects[held].body;
  for (int body : robot.hand_bodies) contacts.emplace_back(body, held_body);
  return contacts;
}

SkillResult SkillRunner::Pick(int index, const Eigen::Vector2d& p_W, std::uint64_t seed,
                              std::optional<double> yaw) {
  Robot& robot = *robots_.at(index);
  const double t0 = simulation_.data().time;
  SkillResult result;
  // both poses first: a blocked or unreachable target moves nothing
  if (OutsideSafetyZone(robot.config, p_W, &result)) return result;
  Eigen::VectorXd q_pre, q_grasp;
  // the pads' centre at the grasp height once they touch the object's sides (a linkage's pads
  // rise as they close: the tool goes that much higher)
  const double tool_z =
      options_.table_z + GraspHeight(robot) + PadDepthAtGap(robot, ObjectWidthNear(p_W));
  result.outcome = SolveAboveAndAt(robot, p_W, tool_z, yaw, seed, &q_pre, &q_grasp, &result.detail);
  if (result.outcome != SkillOutcome::kOk) {
    result.sim_time = simulation_.data().time - t0;
    return result;
  }
  // approach with the gripper open, descend, close, lift
  simulation_.SetControl(robot.gripper, robot.config.gripper_open);
  result =
      PlanAndTrack(robot, q_pre, false, robot.config.free_speed, common::MixSeed(seed, 2), result);
  bool grasped = false;
  if (result.outcome == SkillOutcome::kOk) {
    result.outcome = DescendGripLift(
        robot, q_pre, q_grasp, robot.config.approach_speed, robot.kinematics.CommandForGap(0.0),
        [&] {
          const HandSnapshot hand = simulation_.Observe().hands[robot.hand];
          grasped = hand.holding && hand.gripper_opening > options_.min_grasp_opening;
          // nothing between the fingers: reopen, lift, go back to rest (docs/semantics.md, rule 5)
          if (!grasped) RunGripper(robot, robot.config.gripper_open);
          return grasped ? robot.config.lift_speed : robot.config.approach_speed;
        },
        &result.detail);
  }
  if (result.outcome != SkillOutcome::kOk) {
    result.sim_time = simulation_.data().time - t0;
    return result;
  }
  if (!grasped) {
    result = PlanAndTrack(robot, robot.q_rest, false, robot.config.free_speed,
                          common::MixSeed(seed, 3), result);
    if (result.outcome == SkillOutcome::kOk) result.outcome = SkillOutcome::kNothingToGrasp;
  } else if (!Holding(index)) {
    result.outcome = SkillOutcome::kGraspLost;
    result.detail = "object slipped while lifting";
  }
  result.sim_time = simulation_.data().time - t0;
  return result;
}

SkillResult SkillRunner::Place(int index, const Eigen::Vector2d& p_W, std::uint64_t seed,
                               const std::optional<GripSlip>& slip) {
  Robot& robot = *robots_.at(index);
  const double t0 = simulation_.data().time;
  SkillResult result;
  if (OutsideSafetyZone(robot.config, p_W, &result)) return result;
  Eigen::VectorXd q_pre, q_place;
  // the pads' centre at the grasp height (and the clearance) with the gap they hold now
  const double gap = simulation_.Observe().hands[robot.hand].gripper_opening;
  const double tool_z =
      options_.table_z + GraspHeight(robot) + options_.place_clearance + PadDepthAtGap(robot, gap);
  result.outcome =
      SolveAboveAndAt(robot, p_W, tool_z, std::nullopt, seed, &q_pre, &q_place, &result.detail);
  if (result.outcome != SkillOutcome::kOk) {
    result.sim_time = simulation_.data().time - t0;
    return result;
  }
  // carry gently, set down, release, lift, rest
  result = PlanAndTrack(robot, q_pre, true, robot.config.carry_speed, common::MixSeed(seed, 2),
                        result, slip ? &*slip : nullptr);
  if (result.outcome == SkillOutcome::kOk && !Holding(index)) {
    result.outcome = SkillOutcome::kGraspLost;
    result.detail = "object slipped while carrying";
  }
  if (result.outcome == SkillOutcome::kOk) {
    result.outcome = DescendGripLift(
        robot, q_pre, q_place, robot.config.lift_speed, robot.config.gripper_open,
        [&] { return robot.config.approach_speed; }, &result.detail);
  }
  if (result.outcome == SkillOutcome::kOk) {
    result = PlanAndTrack(robot, robot.q_rest, false, robot.config.free_speed,
                          common::MixSeed(seed, 3), result);
  }
  result.sim_time = simulation_.data().time - t0;
  return result;
}

SkillResult SkillRunner::CheckPlace(int index, const Eigen::Vector2d& p_W, std::uint64_t seed) {
  Robot& robot = *robots_.at(index);
  SkillResult result;
  if (OutsideSafetyZone(robot.config, p_W, &result)) return result;
  Eigen::VectorXd q_pre, q_place;
  // the tool where Place would put it: the pads' centre at the grasp height (and the
  // clearance), closed on the object the hand would carry, the one nearest the tool (it lies
  // under the resting hand); linkage pads lie that gap's depth beyond the tool
  const Eigen::Vector3d p_WT = simulation_.Observe().hands[robot.hand].p_WT;
  const double tool_z = options_.table_z + GraspHeight(robot) + options_.place_clearance +
                        PadDepthAtGap(robot, ObjectWidthNear(p_WT.head<2>()));
  result.outcome =
      SolveAboveAndAt(robot, p_W, tool_z, std::nullopt, seed, &q_pre, &q_place, &result.detail);
  return result;
}

SkillResult SkillRunner::Move(int index, const Eigen::Vector2d& p_W, std::uint64_t seed) {
  return Holding(index) ? Place(index, p_W, seed) : Pick(index, p_W, seed);
}

SkillResult SkillRunner::ReturnToRest(int index, std::uint64_t seed) {
  Robot& robot = *robots_.at(index);
  const double t0 = simulation_.data().time;
  SkillResult result = PlanAndTrack(robot, robot.q_rest, Holding(index), robot.config.free_speed,
                                    common::MixSeed(seed, 0), SkillResult{});
  result.sim_time = simulation_.data().time - t0;
  return result;
}

SkillResult SkillRunner::SetRestPosture(int index, const Eigen::VectorXd& q_rest,
                                        std::uint64_t seed) {
  Robot& robot = *robots_.at(index);
  if (q_rest.size() != robot.arm.size()) {
    throw std::invalid_argument("SetRestPosture: expected " + std::to_string(robot.arm.size()) +
                                " joint values, got " + std::to_string(q_rest.size()));
  }
  robot.q_rest = q_rest;
  return ReturnToRest(index, seed);
}

}  // namespace ecaif::sim
