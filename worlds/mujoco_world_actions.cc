// The MuJoCo world's actions: Apply turned into the skills of one Move (pick, or carry and
// place) and their outcome, and what they need (the object seen at a point, a pick aimed at
// it, the end of a skill that failed part way). Split from mujoco_world.cc, which holds the
// world's state, Reset, observation and success.
#include "worlds/mujoco_world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

namespace ecaif::worlds {
namespace {

// the stream of CheckPlace's IK seeds (apart from the skills' NextSeed streams, so that a check
// changes none of their draws)
constexpr std::uint64_t kCheckStream = 0x636865636b706c63ULL;

// true when (x, y) lies inside the zone, or the zone is off
bool InsideZone(const scenarios::SafetyZone& zone, double x, double y) {
  return !zone.enabled ||
         (x >= zone.x_min && x <= zone.x_max && y >= zone.y_min && y <= zone.y_max);
}

// the refusal of a move of the cell before any motion: to a point (label `label`) outside the
// robot's safety zone, or beyond its real reach (unmodelled.unreachable); nullopt otherwise
std::optional<scenarios::ActionResult> RefusedByCell(const scenarios::Scenario& scenario,
                                                     const scenarios::RobotAction& action,
                                                     const std::string& label) {
  const scenarios::Robot& robot = scenario.robots[action.robot];
  const scenarios::GridPoint& point = scenario.grid.points[action.point];
  if (!InsideZone(robot.safety_zone, point.xy[0], point.xy[1])) {
    return scenarios::ActionResult{scenarios::Outcome::kInfeasible,
                                   label + " lies outside the safety zone of " + robot.name};
  }
  const std::vector<std::vector<int>>& unreachable = scenario.unmodelled.unreachable;
  if (static_cast<std::size_t>(action.robot) < unreachable.size() &&
      scenarios::Contains(unreachable[static_cast<std::size_t>(action.robot)], action.point)) {
    return scenarios::ActionResult{scenarios::Outcome::kInfeasible,
                                   label + " is beyond the real reach of " + robot.name};
  }
  return std::nullopt;
}

// the refusal of a carry of object `held` to `point` (label `label`) where `seen` has another
// object: a point takes one object, the cell does not set one down on another (rule 3); nullopt
// when the point is free
std::optional<scenarios::ActionResult> Occupied(const scenarios::Scenario& scenario,
                                                const sim::GridObservation& seen, int held,
                                                int point, const std::string& label) {
  for (std::size_t o = 0; o < seen.objects.size(); ++o) {
    if (static_cast<int>(o) != held && seen.objects[o] == point) {
      return scenarios::ActionResult{scenarios::Outcome::kBlocked,
                                     label + " is occupied by " + scenario.objects[o].name};
    }
  }
  return std::nullopt;
}

// The result of a move by `robot` to `label` whose skill ended with `skill` when that is no
// failure part way: nothing to grasp (the hand went back to rest, kMoved), or, when nothing
// moved, a refusal (outside the safety zone or beyond reach: kInfeasible; no path: kBlocked).
// nullopt for the rest (a success is the caller's; a lost grasp, a timeout or an instability
// failed part way).
std::optional<scenarios::ActionResult> UnfinishedMove(const sim::SkillResult& skill, bool moved,
                                                      const std::string& robot,
                                                      const std::string& label) {
  switch (skill.outcome) {
    case sim::SkillOutcome::kNothingToGrasp:
      return scenarios::ActionResult{
          scenarios::Outcome::kMoved,
          robot + " found nothing to grasp at " + label + " and returned to rest"};
    case sim::SkillOutcome::kOutsideSafetyZone:
      if (moved) break;
      return scenarios::ActionResult{scenarios::Outcome::kInfeasible,
                                     label + " lies outside the safety zone of " + robot};
    case sim::SkillOutcome::kIkFailed:
      if (moved) break;
      return scenarios::ActionResult{
          scenarios::Outcome::kInfeasible,
          label + " is beyond the reach of " + robot + " (" + skill.detail + ")"};
    case sim::SkillOutcome::kNoPath:
      if (moved) break;
      return scenarios::ActionResult{
          scenarios::Outcome::kBlocked,
          label + " is blocked for " + robot + " (" + skill.detail + ")"};
    case sim::SkillOutcome::kOk:
    case sim::SkillOutcome::kGraspLost:
    case sim::SkillOutcome::kTimeout:
    case sim::SkillOutcome::kUnstable:
      break;
  }
  return std::nullopt;
}

}  // namespace

std::uint64_t MujocoWorld::NextSeed() { return scenarios::MixSeed(seed_, 1000 + skill_count_++); }

scenarios::ActionResult MujocoWorld::Apply(const scenarios::RobotAction& action) {
  const bool valid = action.robot >= 0 &&
                     action.robot < static_cast<int>(scenario_.robots.size()) &&
                     action.point < static_cast<int>(scenario_.grid.points.size());
  // (ApplyAction throws for an invalid action, before any name of it is needed)
  activity_ = valid ? scenarios::ActionName(scenario_, action) : std::string("an invalid action");
  const double started = simulation_->data().time;
  scenarios::ActionResult result = ApplyAction(action);
  // an action without motion is held still for a moment in the video
  if (video_running_ && simulation_->data().time == started) {
    SendVideoFrame(static_cast<int>(std::lround(options_.video_still_time * video_fps_)));
  }
  ++applied_;
  RecordFrame("t=" + std::to_string(applied_) + " " + scenarios::ActionName(scenario_, action));
  return result;
}

scenarios::ActionResult MujocoWorld::ApplyAction(const scenarios::RobotAction& action) {
  const int num_robots = static_cast<int>(scenario_.robots.size());
  const int num_points = static_cast<int>(scenario_.grid.points.size());
  if (action.robot < 0 || action.robot >= num_robots || action.point >= num_points) {
    throw std::invalid_argument(
        "MujocoWorld::Apply: expected robot in [0, " + std::to_string(num_robots) +
        ") and point < " + std::to_string(num_points) + ", found robot " +
        std::to_string(action.robot) + " point " + std::to_string(action.point));
  }
  last_skills_.clear();
  const scenarios::Robot& robot = scenario_.robots[action.robot];
  if (action.is_stop()) return {scenarios::Outcome::kNothing, "Stop: nothing moved"};
  const scenarios::GridPoint& point = scenario_.grid.points[action.point];
  const std::string label = scenarios::PointLabel(scenario_.grid, action.point);
  if (std::optional<scenarios::ActionResult> refused = RefusedByCell(scenario_, action, label)) {
    return std::move(*refused);
  }
  const int r = robots_[action.robot].skill_index;
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  const sim::GridObservation seen =
      sim::Discretize(snapshot, scenario_.grid.points, hand_info_, observer_, nullptr);
  const bool holding = skills_->Holding(r);
  // a hand resting at home over an object that lies there holds it by the rules (docs/
  // semantics.md, "Holding"): its carry picks the object up first
  const int home_object =
      holding || seen.hands[r] != robot.home ? -1 : ObjectSeenAt(seen, robot.home);
  const bool carrying = holding || home_object >= 0;
  const int held = holding ? skills_->HeldObject(r) : home_object;
  if (carrying) {
    if (std::optional<scenarios::ActionResult> occupied =
            Occupied(scenario_, seen, held, action.point, label)) {
      return std::move(*occupied);
    }
  }
  const std::string name = scenarios::ActionName(scenario_, action);
  if (home_object >= 0) {
    if (std::optional<scenarios::ActionResult> ended =
            PickUpAtHome(r, action, snapshot, seen, home_object, name)) {
      return std::move(*ended);
    }
  }
  const Eigen::Vector2d p_W(point.xy[0], point.xy[1]);
  // a pick aims at the object seen at the point, where it lies
  const int target_object = carrying ? -1 : ObjectSeenAt(seen, action.point);
  const sim::SkillResult skill = carrying ? skills_->Place(r, p_W, NextSeed(), NextSlip())
                                 : target_object >= 0
                                     ? PickObject(r, snapshot, target_object, NextSeed())
                                     : skills_->Pick(r, p_W, NextSeed());
  last_skills_.push_back(skill);
  CheckPhysics(name);
  if (skill.outcome == sim::SkillOutcome::kOk) {
    return carrying ? scenarios::ActionResult{scenarios::Outcome::kPlaced,
                                              robot.name + " placed the object at " + label, held}
                    : scenarios::ActionResult{scenarios::Outcome::kGrasped,
                                              robot.name + " grasped the object at " + label,
                                              skills_->HeldObject(r)};
  }
  const bool moved = skill.sim_time > 0.0 || home_object >= 0;
  if (std::optional<scenarios::ActionResult> unfinished =
          UnfinishedMove(skill, moved, robot.name, label)) {
    return std::move(*unfinished);
  }
  return FailedPart(r, name, robot.name + (carrying ? " placing at " : " picking at ") + label,
                    skill);
}

std::optional<scenarios::ActionResult> MujocoWorld::PickUpAtHome(
    int r, const scenarios::RobotAction& action, const sim::WorldSnapshot& snapshot,
    const sim::GridObservation& seen, int object, const std::string& name) {
  const scenarios::Robot& robot = scenario_.robots[action.robot];
  const scenarios::GridPoint& point = scenario_.grid.points[action.point];
  const std::string label = scenarios::PointLabel(scenario_.grid, action.point);
  // left at home: a centred object stays as it lies; a displaced one is picked up where it
  // lies and placed again, centred (rule 3)
  if (action.point == robot.home && !seen.objects_off_centre[static_cast<std::size_t>(object)]) {
    return scenarios::ActionResult{scenarios::Outcome::kPlaced,
                                   robot.name + " leaves the object at its home " + label, object};
  }
  // a carry that could not set the object down does not pick it up (no motion: rule 2)
  const Eigen::Vector2d target(point.xy[0], point.xy[1]);
  const sim::SkillResult check =
      skills_->CheckPlace(r, target, scenarios::MixSeed(seed_, kCheckStream));
  if (check.outcome == sim::SkillOutcome::kNoPath) {
    return scenarios::ActionResult{
        scenarios::Outcome::kBlocked,
        label + " is blocked for " + robot.name + " (" + check.detail + ")"};
  }
  if (check.outcome != sim::SkillOutcome::kOk) {
    return scenarios::ActionResult{
        scenarios::Outcome::kInfeasible,
        label + " is beyond the reach of " + robot.name + " (" + check.detail + ")"};
  }
  const sim::SkillResult pick = PickObject(r, snapshot, object, NextSeed());
  last_skills_.push_back(pick);
  CheckPhysics(name + " (picking the object up at home)");
  if (pick.outcome != sim::SkillOutcome::kOk || !skills_->Holding(r)) {
    return FailedPart(r, name,
                      robot.name + " picking the object up at its home " +
                          scenarios::PointLabel(scenario_.grid, robot.home),
                      pick);
  }
  return std::nullopt;
}

scenarios::ActionResult MujocoWorld::FailedPart(int r, const std::string& name,
                                                const std::string& verb,
                                                const sim::SkillResult& skill) {
  // failed part way: report it; a hand left holding nothing tries to go back to rest
  std::string text =
      verb + " failed: " + sim::SkillOutcomeName(skill.outcome) + " (" + skill.detail + ")";
  if (skill.outcome != sim::SkillOutcome::kUnstable && !skills_->Holding(r)) {
    const sim::SkillResult back = skills_->ReturnToRest(r, NextSeed());
    last_skills_.push_back(back);
    CheckPhysics(name + " (return to rest)");
    text += back.outcome == sim::SkillOutcome::kOk
                ? "; returned to rest"
                : std::string("; return to rest: ") + sim::SkillOutcomeName(back.outcome) + " (" +
                      back.detail + ")";
  }
  if (skill.outcome != sim::SkillOutcome::kUnstable) {
    SettleObjects();
    CheckPhysics(name + " (the objects coming to rest)");
  }
  return {scenarios::Outcome::kFailed, text};
}

void MujocoWorld::SettleObjects() {
  const mjModel& m = simulation_->model();
  const double dt = m.opt.timestep;
  const int chunk = std::max(1, static_cast<int>(std::round(0.01 / dt)));
  for (double waited = 0.0; waited < options_.drop_settle_time; waited += chunk * dt) {
    const mjData& d = simulation_->data();
    bool at_rest = true;
    for (const sim::ObjectLayout& object : simulation_->layout().objects) {
      const int dof = ObjectDofAddress(object.body);
      const Eigen::Map<const Eigen::Vector3d> linear(d.qvel + dof);
      const Eigen::Map<const Eigen::Vector3d> angular(d.qvel + dof + 3);
      at_rest = at_rest && linear.norm() < options_.rest_speed &&
                angular.norm() < 10.0 * options_.rest_speed;
    }
    if (at_rest) return;
    if (simulation_->Step(chunk) == sim::SimStatus::kUnstable) return;
  }
}

int MujocoWorld::ObjectDofAddress(int body) const {
  const mjModel& m = simulation_->model();
  return m.jnt_dofadr[m.body_jntadr[body]];
}

int MujocoWorld::ObjectSeenAt(const sim::GridObservation& seen, int point) const {
  for (std::size_t o = 0; o < seen.objects.size(); ++o) {
    if (seen.objects[o] != point) continue;
    bool held = false;
    for (const RobotBinding& binding : robots_) {
      held = held || skills_->HeldObject(binding.skill_index) == static_cast<int>(o);
    }
    if (!held) return static_cast<int>(o);
  }
  return -1;
}

sim::SkillResult MujocoWorld::PickObject(int r, const sim::WorldSnapshot& snapshot, int object,
                                         std::uint64_t seed) {
  const sim::ObjectSnapshot& pose = snapshot.objects[static_cast<std::size_t>(object)];
  // the object's turn about z, folded onto the symmetry of its footprint (a quarter turn for a
  // square one, a half turn otherwise), added to the hand's yaw for an upright, unturned object
  const Eigen::Vector3d x_axis = pose.R_WO * Eigen::Vector3d::UnitX();
  const std::array<double, 3>& size = scenario_.objects[static_cast<std::size_t>(object)].size;
  constexpr double kPi = static_cast<double>(EIGEN_PI);
  const double period = std::abs(size[0] - size[1]) < 1e-9 ? kPi / 2 : kPi;
  double turn = std::atan2(x_axis.y(), x_axis.x());
  turn -= period * std::round(turn / period);
  const double yaw = robots_[static_cast<std::size_t>(r)].model.config.grasp_yaw + turn;
  return skills_->Pick(r, Eigen::Vector2d(pose.p_WO.x(), pose.p_WO.y()), seed, yaw);
}

}  // namespace ecaif::worlds
