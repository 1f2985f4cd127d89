#include "scenarios/mujoco_world.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "core/action_selection.h"
#include "sim/arm.h"

namespace ecaif::scenarios {

// One scenario robot bound to the model's names.
struct MujocoWorld::RobotBinding {
  // Model prefix, e.g. "ur5e".
  std::string prefix;
  // Index in SkillRunner (same as the scenario's robot index).
  int skill_index = -1;
  // Index of the hand in WorldSnapshot::hands.
  int hand = -1;
  sim::ArmSpec arm;
  // Actuator ids of the arm servos, joint order.
  std::vector<int> servos;
  // q of every posture (empty when the posture has none).
  std::vector<Eigen::VectorXd> posture_q;
};

namespace {

// Arm joint names by prefix (docs/models.md, "Fixed names").
std::vector<std::string> ArmJointNames(const std::string& prefix) {
  if (prefix == "ur5e") {
    return {"ur5e_shoulder_pan", "ur5e_shoulder_lift", "ur5e_elbow",
            "ur5e_wrist_1",      "ur5e_wrist_2",       "ur5e_wrist_3"};
  }
  std::vector<std::string> names;
  for (int i = 1; i <= 6; ++i) names.push_back(prefix + "_j" + std::to_string(i));
  return names;
}

std::string RobotPrefix(const Robot& robot) {
  std::string prefix =
      robot.model.empty() ? robot.name : std::filesystem::path(robot.model).stem().string();
  std::transform(prefix.begin(), prefix.end(), prefix.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return prefix;
}

// MuJoCo's messages on one line, or what the status says when MuJoCo wrote none
std::string FaultCause(const std::vector<std::string>& messages, sim::SimStatus status) {
  std::string cause;
  for (const std::string& message : messages) {
    std::string line = message;
    std::replace(line.begin(), line.end(), '\n', ' ');
    cause += (cause.empty() ? "" : "; ") + line;
  }
  if (!cause.empty()) return cause;
  return status == sim::SimStatus::kUnstable ? "NaN, Inf or huge value in the state"
                                             : "MuJoCo counted a warning";
}

bool InsideZone(const SafetyZone& zone, double x, double y) {
  return !zone.enabled ||
         (x >= zone.x_min && x <= zone.x_max && y >= zone.y_min && y <= zone.y_max);
}

}  // namespace

std::map<std::string, sim::RobotConfig> MujocoWorldOptions::DefaultRobotConfigs() {
  return {{"cobotta", sim::DefaultRobotConfig("cobotta")},
          {"ur5e", sim::DefaultRobotConfig("ur5e")}};
}

MujocoWorld::MujocoWorld(Scenario scenario, const MujocoWorldOptions& options)
    : scenario_(std::move(scenario)), options_(options) {
  if (scenario_.scene.empty()) {
    throw std::invalid_argument("MujocoWorld: the scenario '" + scenario_.name + "' has no scene");
  }
  if (scenario_.cases.empty()) {
    throw std::invalid_argument("MujocoWorld: the scenario has no case");
  }
  simulation_ =
      std::make_unique<sim::Simulation>(sim::Simulation::Load(scenario_.scene, options_.keyframe));
  const mjModel& model = simulation_->model();
  const sim::WorldSnapshot snapshot = simulation_->Observe();

  const int object_joint = mj_name2id(&model, mjOBJ_JOINT, "object_free");
  if (object_joint < 0 || model.jnt_type[object_joint] != mjJNT_FREE) {
    throw std::invalid_argument("MujocoWorld: the scene has no free joint 'object_free'");
  }
  object_qpos_ = model.jnt_qposadr[object_joint];
  if (!(options_.friction_jitter >= 0.0 && options_.friction_jitter < 1.0)) {
    throw std::invalid_argument("MujocoWorld: expected friction_jitter in [0, 1), got " +
                                std::to_string(options_.friction_jitter));
  }
  // the friction groups: the object, then each robot's pads (nominal values of the model)
  auto friction_group = [&](const std::vector<std::string>& geoms) {
    std::vector<std::pair<int, Eigen::Vector3d>> group;
    for (const std::string& name : geoms) {
      const int id = mj_name2id(&model, mjOBJ_GEOM, name.c_str());
      if (id < 0) {
        throw std::invalid_argument("MujocoWorld: the model has no geom '" + name + "'");
      }
      group.emplace_back(id, simulation_->GeomFriction(id));
    }
    friction_groups_.push_back(std::move(group));
  };
  friction_group({"object_geom"});
  for (const Robot& robot : scenario_.robots) {
    const std::string prefix = RobotPrefix(robot);
    friction_group({prefix + "_pad_left", prefix + "_pad_right"});
  }

  for (const GridPoint& p : scenario_.grid.points) grid_.push_back({p.name, p.xy[0], p.xy[1]});
  observer_.tolerance = scenario_.grid.tolerance;
  observer_.table_z = scenario_.grid.table_z;
  observer_.noise_std = options_.noise_std;
  options_.skills.table_z = scenario_.grid.table_z;
  if (scenario_.faults.planner_time_limit > 0) {
    options_.skills.plan_time_limit = scenario_.faults.planner_time_limit;
  }
  object_body_ = mj_name2id(&model, mjOBJ_BODY, "object");
  if (object_body_ <= 0) throw std::invalid_argument("MujocoWorld: the scene has no body 'object'");

  hand_info_.resize(snapshot.hands.size());
  sim::MjDataPtr scratch(mj_makeData(&model));
  std::copy_n(simulation_->data().qpos, model.nq, scratch->qpos);
  for (std::size_t r = 0; r < scenario_.robots.size(); ++r) {
    const Robot& robot = scenario_.robots[r];
    RobotBinding binding;
    binding.prefix = RobotPrefix(robot);
    binding.skill_index = static_cast<int>(r);
    for (std::size_t h = 0; h < snapshot.hands.size(); ++h) {
      if (snapshot.hands[h].robot == binding.prefix) binding.hand = static_cast<int>(h);
    }
    if (binding.hand < 0) {
      throw std::invalid_argument("MujocoWorld: robot " + robot.name + " has no tool site '" +
                                  binding.prefix + "_tcp' in " + scenario_.scene);
    }
    binding.arm = sim::MakeArmSpec(model, ArmJointNames(binding.prefix), binding.prefix + "_tcp");
    for (const std::string& joint : binding.arm.joint_names) {
      const int id = mj_name2id(&model, mjOBJ_ACTUATOR, (joint + "_servo").c_str());
      if (id < 0) {
        throw std::invalid_argument("MujocoWorld: the model has no actuator '" + joint + "_servo'");
      }
      binding.servos.push_back(id);
    }
    if (robot.has_base) {
      const int base = mj_name2id(&model, mjOBJ_BODY, (binding.prefix + "_base").c_str());
      if (base < 0) {
        throw std::invalid_argument("MujocoWorld: the model has no body '" + binding.prefix +
                                    "_base'");
      }
      const Eigen::Vector3d model_xyz(simulation_->data().xpos[3 * base],
                                      simulation_->data().xpos[3 * base + 1],
                                      simulation_->data().xpos[3 * base + 2]);
      const Eigen::Vector3d file_xyz(robot.base_xyz[0], robot.base_xyz[1], robot.base_xyz[2]);
      if ((model_xyz - file_xyz).norm() > 1e-3) {
        throw std::invalid_argument("MujocoWorld: robot " + robot.name +
                                    ": the scenario's base differs from body " + binding.prefix +
                                    "_base of the model by more than 1 mm");
      }
    }
    // rest positions of the tool for every posture with a q (the observer's home test)
    sim::HandGridInfo& info = hand_info_[binding.hand];
    info.home = robot.home;
    for (const Posture& posture : robot.postures) {
      Eigen::VectorXd q;
      if (!posture.q.empty()) {
        if (static_cast<int>(posture.q.size()) != binding.arm.size()) {
          throw std::invalid_argument("MujocoWorld: posture " + posture.name + " of " + robot.name +
                                      " has " + std::to_string(posture.q.size()) +
                                      " joint values, expected " +
                                      std::to_string(binding.arm.size()));
        }
        q = Eigen::Map<const Eigen::VectorXd>(posture.q.data(), posture.q.size());
        sim::SetArmConfiguration(binding.arm, q, *scratch);
        mj_kinematics(&model, scratch.get());
        const mjtNum* p = scratch->site_xpos + 3 * binding.arm.site_id;
        info.rest_positions.emplace_back(p[0], p[1], p[2]);
        std::copy_n(simulation_->data().qpos, model.nq, scratch->qpos);
      }
      binding.posture_q.push_back(q);
    }
    // the keyframe's own rest configuration counts too (a robot whose postures have no q)
    {
      const mjtNum* p = simulation_->data().site_xpos + 3 * binding.arm.site_id;
      info.rest_positions.emplace_back(p[0], p[1], p[2]);
    }
    robots_.push_back(std::move(binding));
  }
  Reset(scenario_.cases.front(), 0);
}

namespace {

const MujocoWorldOptions& DefaultOptions() {
  static const MujocoWorldOptions options;
  return options;
}

}  // namespace

MujocoWorld::MujocoWorld(Scenario scenario) : MujocoWorld(std::move(scenario), DefaultOptions()) {}

MujocoWorld::~MujocoWorld() = default;

void MujocoWorld::Reset(const Case& c, std::uint64_t seed) {
  const int num_robots = static_cast<int>(scenario_.robots.size());
  if (static_cast<int>(c.postures.size()) != num_robots) {
    throw std::invalid_argument("MujocoWorld::Reset: expected one posture per robot (" +
                                std::to_string(num_robots) + "), found " +
                                std::to_string(c.postures.size()));
  }
  for (int r = 0; r < num_robots; ++r) {
    if (c.postures[r] < 0 ||
        c.postures[r] >= static_cast<int>(scenario_.robots[r].postures.size())) {
      throw std::invalid_argument("MujocoWorld::Reset: posture " + std::to_string(c.postures[r]) +
                                  " of robot " + scenario_.robots[r].name + " out of range");
    }
  }
  case_ = c;
  postures_ = c.postures;
  seed_ = seed;
  skill_count_ = 0;
  last_skills_.clear();
  last_posture_result_ = sim::SkillResult{};
  noise_rng_ = std::make_unique<std::mt19937_64>(MixSeed(seed, 1));
  slip_rng_.seed(MixSeed(seed, kFaultStreamGraspSlip));
  disturbance_rng_.seed(MixSeed(seed, kFaultStreamDisturbance));
  injected_ = InjectedFaults{};

  // the keyframe, then the initial state of the case (arms at rest in their postures, servos
  // holding them, the object's seeded start pose); the skill runner is rebuilt afterwards so
  // that each robot's rest configuration is its initial posture
  skills_.reset();
  simulation_->ResetToKeyframe(options_.keyframe);
  sim::SimState state = simulation_->SaveState();
  for (int r = 0; r < num_robots; ++r) {
    const RobotBinding& binding = robots_[r];
    const Eigen::VectorXd& q = binding.posture_q[postures_[r]];
    if (q.size() == 0) continue;
    for (int j = 0; j < binding.arm.size(); ++j) {
      state.qpos[binding.arm.qpos_adr[j]] = q[j];
      state.qvel[binding.arm.dof_adr[j]] = 0.0;
      state.ctrl[binding.servos[j]] = q[j];
    }
  }
  std::mt19937_64 rng(MixSeed(seed, 0));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dx = options_.jitter_xy * unit(rng);
  const double dy = options_.jitter_xy * unit(rng);
  const double yaw = options_.jitter_yaw * unit(rng);
  state.qpos[object_qpos_] += dx;
  state.qpos[object_qpos_ + 1] += dy;
  const Eigen::Quaterniond q0(state.qpos[object_qpos_ + 3], state.qpos[object_qpos_ + 4],
                              state.qpos[object_qpos_ + 5], state.qpos[object_qpos_ + 6]);
  const Eigen::Quaterniond q1 =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * q0).normalized();
  state.qpos[object_qpos_ + 3] = q1.w();
  state.qpos[object_qpos_ + 4] = q1.x();
  state.qpos[object_qpos_ + 5] = q1.y();
  state.qpos[object_qpos_ + 6] = q1.z();
  // one friction factor per group, from its own stream of the seed
  std::mt19937_64 friction_rng(MixSeed(seed, 2));
  for (const auto& group : friction_groups_) {
    const double factor = 1.0 + options_.friction_jitter * unit(friction_rng);
    for (const auto& [geom, nominal] : group) simulation_->SetGeomFriction(geom, factor * nominal);
  }
  std::fill(state.qacc_warmstart.begin(), state.qacc_warmstart.end(), 0.0);
  simulation_->RestoreState(state);
  const int settle_steps =
      static_cast<int>(std::round(options_.settle_time / simulation_->model().opt.timestep));
  time_origin_ = simulation_->data().time;
  simulation_->Step(settle_steps);
  CheckPhysics("Reset (settling)");
  time_origin_ = simulation_->data().time;
  object_rest_z_ = simulation_->data().qpos[object_qpos_ + 2];

  std::vector<sim::RobotConfig> configs;
  for (int r = 0; r < num_robots; ++r) {
    const auto it = options_.robot_configs.find(robots_[r].prefix);
    sim::RobotConfig config = it != options_.robot_configs.end() ? it->second : sim::RobotConfig{};
    config.prefix = robots_[r].prefix;
    const SafetyZone& zone = scenario_.robots[r].safety_zone;
    config.safety_x_max.reset();
    if (zone.enabled && std::isfinite(zone.x_max)) config.safety_x_max = zone.x_max;
    configs.push_back(config);
  }
  skills_ = std::make_unique<sim::SkillRunner>(*simulation_, configs, options_.skills);
  nominal_rest_.clear();
  for (int r = 0; r < num_robots; ++r) nominal_rest_.push_back(skills_->rest_configuration(r));
  applied_ = 0;
  frames_.clear();
  RecordFrame("t=0 start");
}

void MujocoWorld::RecordFrame(const std::string& label) {
  if (!record_frames_) return;
  if (!renderer_) {
    renderer_ = std::make_unique<sim::Renderer>(simulation_->model(), options_.frame_width,
                                                options_.frame_height);
  }
  frames_.push_back({renderer_->Render(simulation_->data(), options_.frame_camera), label});
}

std::vector<Frame> MujocoWorld::TakeFrames() {
  std::vector<Frame> frames;
  frames.swap(frames_);
  return frames;
}

WorldObservation MujocoWorld::Observe() const {
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  const sim::GridObservation grid = sim::Discretize(
      snapshot, grid_, hand_info_, observer_, observer_.noise_std > 0 ? noise_rng_.get() : nullptr);
  WorldObservation obs;
  for (const RobotBinding& binding : robots_) obs.hands.push_back(grid.hands[binding.hand]);
  obs.objects.push_back(grid.object);
  obs.postures = postures_;
  return obs;
}

std::uint64_t MujocoWorld::NextSeed() { return MixSeed(seed_, 1000 + skill_count_++); }

ActionResult MujocoWorld::Apply(const RobotAction& action) {
  const ActionResult result = ApplyAction(action);
  ++applied_;
  RecordFrame("t=" + std::to_string(applied_) + " " + ActionName(scenario_, action));
  return result;
}

ActionResult MujocoWorld::ApplyAction(const RobotAction& action) {
  const int num_robots = static_cast<int>(scenario_.robots.size());
  const int num_points = static_cast<int>(scenario_.grid.points.size());
  if (action.robot < 0 || action.robot >= num_robots || action.point >= num_points) {
    throw std::invalid_argument(
        "MujocoWorld::Apply: expected robot in [0, " + std::to_string(num_robots) +
        ") and point < " + std::to_string(num_points) + ", found robot " +
        std::to_string(action.robot) + " point " + std::to_string(action.point));
  }
  last_skills_.clear();
  const Robot& robot = scenario_.robots[action.robot];
  if (action.is_stop()) return {Outcome::kNothing, "Stop: nothing moved"};
  const GridPoint& point = scenario_.grid.points[action.point];
  const std::string label = PointLabel(scenario_.grid, action.point);
  if (!InsideZone(robot.safety_zone, point.xy[0], point.xy[1])) {
    return {Outcome::kInfeasible, label + " lies outside the safety zone of " + robot.name};
  }
  const int r = robots_[action.robot].skill_index;
  const bool holding = skills_->Holding(r);
  const Eigen::Vector2d p_W(point.xy[0], point.xy[1]);
  const std::string name = ActionName(scenario_, action);
  const sim::SkillResult skill =
      holding ? skills_->Place(r, p_W, NextSeed(), NextSlip()) : skills_->Pick(r, p_W, NextSeed());
  last_skills_.push_back(skill);
  CheckPhysics(name);
  const std::string verb = robot.name + (holding ? " placing at " : " picking at ") + label;
  const bool moved = skill.sim_time > 0.0;
  switch (skill.outcome) {
    case sim::SkillOutcome::kOk:
      return holding
                 ? ActionResult{Outcome::kPlaced, robot.name + " placed the object at " + label}
                 : ActionResult{Outcome::kGrasped, robot.name + " grasped the object at " + label};
    case sim::SkillOutcome::kNothingToGrasp:
      return {Outcome::kMoved,
              robot.name + " found nothing to grasp at " + label + " and returned to rest"};
    case sim::SkillOutcome::kOutsideSafetyZone:
      return {Outcome::kInfeasible, label + " lies outside the safety zone of " + robot.name};
    case sim::SkillOutcome::kIkFailed:
      if (!moved) {
        return {Outcome::kInfeasible,
                label + " is beyond the reach of " + robot.name + " (" + skill.detail + ")"};
      }
      break;
    case sim::SkillOutcome::kNoPath:
      if (!moved) {
        return {Outcome::kBlocked,
                label + " is blocked for " + robot.name + " (" + skill.detail + ")"};
      }
      break;
    case sim::SkillOutcome::kGraspLost:
    case sim::SkillOutcome::kTimeout:
    case sim::SkillOutcome::kUnstable:
      break;
  }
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
  return {Outcome::kFailed, text};
}

void MujocoWorld::SetPosture(int robot, int posture) {
  if (robot < 0 || robot >= static_cast<int>(scenario_.robots.size()) || posture < 0 ||
      posture >= static_cast<int>(scenario_.robots[robot].postures.size())) {
    throw std::invalid_argument("MujocoWorld::SetPosture: robot " + std::to_string(robot) +
                                " posture " + std::to_string(posture) + " out of range");
  }
  postures_[robot] = posture;
  const Eigen::VectorXd& q = robots_[robot].posture_q[posture];
  last_posture_result_ = sim::SkillResult{};
  if (q.size() == 0) return;
  nominal_rest_[robot] = q;
  last_posture_result_ = skills_->SetRestPosture(robots_[robot].skill_index, q, NextSeed());
  CheckPhysics(scenario_.robots[robot].name + " posture " +
               scenario_.robots[robot].postures[posture].name);
  RecordFrame("t=" + std::to_string(applied_) + " " + scenario_.robots[robot].name + " posture " +
              scenario_.robots[robot].postures[posture].name);
}

bool MujocoWorld::IsSuccess(int target) const {
  if (target < 0 || target >= static_cast<int>(scenario_.grid.points.size())) return false;
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  const GridPoint& point = scenario_.grid.points[target];
  const double distance =
      std::hypot(snapshot.p_WO.x() - point.xy[0], snapshot.p_WO.y() - point.xy[1]);
  if (distance > case_.success_tolerance) return false;
  if (std::abs(snapshot.p_WO.z() - object_rest_z_) > 0.003) return false;
  for (const sim::HandSnapshot& hand : snapshot.hands) {
    if (hand.holding) return false;
  }
  for (const sim::ContactInfo& contact : snapshot.contacts) {
    const bool pad1 = contact.geom1.find("_pad_") != std::string::npos;
    const bool pad2 = contact.geom2.find("_pad_") != std::string::npos;
    const bool object = contact.body1 == "object" || contact.body2 == "object";
    if ((pad1 || pad2) && object) return false;
  }
  return true;
}

double MujocoWorld::sim_time() const { return simulation_->data().time - time_origin_; }

void MujocoWorld::CheckPhysics(const std::string& during) const {
  const sim::SimStatus status = simulation_->Status();
  if (status == sim::SimStatus::kOk) return;
  char time[48];
  std::snprintf(time, sizeof(time), "%.3f", simulation_->first_fault_time() - time_origin_);
  throw WorldFault(std::string("MuJoCo ") +
                   (status == sim::SimStatus::kUnstable ? "unstable" : "warning") + " during " +
                   during + " at sim time " + time +
                   " s: " + FaultCause(sim::TakeMujocoMessages(), status));
}

std::optional<sim::GripSlip> MujocoWorld::NextSlip() {
  const GraspSlipFault& fault = scenario_.faults.grasp_slip;
  if (fault.probability <= 0) return std::nullopt;
  // two draws per carry: whether, and when in the carry
  const double happens = core::UniformUnit(slip_rng_);
  const double start = core::UniformUnit(slip_rng_);
  if (happens >= fault.probability) return std::nullopt;
  ++injected_.slips;
  sim::GripSlip slip;
  slip.start_fraction = start;
  slip.force_scale = fault.force_scale;
  slip.duration = fault.duration;
  return slip;
}

void MujocoWorld::BeginTimestep(int tau) {
  const DisturbanceFault& fault = scenario_.faults.disturbance;
  if (fault.probability <= 0) return;
  // the same draws every timestep: whether, the push, and one offset per joint of the robot
  const double happens = core::UniformUnit(disturbance_rng_);
  const double push = core::UniformUnit(disturbance_rng_);
  const double angle = core::UniformUnit(disturbance_rng_);
  Eigen::VectorXd offset;
  if (fault.robot >= 0) {
    offset.resize(robots_[fault.robot].arm.size());
    for (int j = 0; j < offset.size(); ++j) {
      offset[j] = fault.joint_offset * (2.0 * core::UniformUnit(disturbance_rng_) - 1.0);
    }
  }
  if (happens >= fault.probability) return;
  ++injected_.disturbances;
  const std::string during = "a disturbance before timestep " + std::to_string(tau);
  if (fault.object_push > 0) {
    PushObject(fault.object_push * push, 2.0 * 3.14159265358979323846 * angle);
    CheckPhysics(during + " (object push)");
  }
  if (fault.robot >= 0 && fault.joint_offset > 0 && !skills_->Holding(fault.robot)) {
    const RobotBinding& binding = robots_[fault.robot];
    const mjModel& model = simulation_->model();
    Eigen::VectorXd q = nominal_rest_[fault.robot] + offset;
    // stay inside the joint limits
    for (int j = 0; j < binding.arm.size(); ++j) {
      const int joint = mj_name2id(&model, mjOBJ_JOINT, binding.arm.joint_names[j].c_str());
      if (joint >= 0 && model.jnt_limited[joint]) {
        q[j] = std::clamp(q[j], model.jnt_range[2 * joint], model.jnt_range[2 * joint + 1]);
      }
    }
    last_posture_result_ = skills_->SetRestPosture(binding.skill_index, q, NextSeed());
    CheckPhysics(during + " (" + scenario_.robots[fault.robot].name + " rest offset)");
  }
}

void MujocoWorld::PushObject(double distance, double angle) {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    if (skills_->Holding(static_cast<int>(r))) return;
  }
  const mjModel& model = simulation_->model();
  const mjData& data = simulation_->data();
  const double dt = model.opt.timestep;
  const double mass = model.body_mass[object_body_];
  // sliding friction of the object on the table (MuJoCo takes the larger coefficient)
  const int geom = mj_name2id(&model, mjOBJ_GEOM, "object_geom");
  const int table = mj_name2id(&model, mjOBJ_GEOM, "table");
  double mu = geom >= 0 ? model.geom_friction[3 * geom] : 0.0;
  if (table >= 0) mu = std::max(mu, model.geom_friction[3 * table]);
  const double weight = mass * -model.opt.gravity[2];
  const Eigen::Vector2d p0(data.qpos[object_qpos_], data.qpos[object_qpos_ + 1]);
  const Eigen::Vector2d goal = p0 + distance * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  const int push_steps = static_cast<int>(std::round(options_.push_time / dt));
  for (int k = 0; k < push_steps; ++k) {
    const Eigen::Vector2d p(data.qpos[object_qpos_], data.qpos[object_qpos_ + 1]);
    const Eigen::Vector2d v(data.qvel[model.jnt_dofadr[model.body_jntadr[object_body_]]],
                            data.qvel[model.jnt_dofadr[model.body_jntadr[object_body_]] + 1]);
    const Eigen::Vector2d error = goal - p;
    Eigen::Vector2d f = mass * (options_.push_kp * error - options_.push_kd * v);
    if (error.norm() > 1e-3) f += mu * weight * error.normalized();
    // the force acts at the centre of mass; the torque moves its line of action down to the
    // table plane, where friction acts, so that the push does not tip the object
    const Eigen::Vector3d f_W(f.x(), f.y(), 0.0);
    const Eigen::Vector3d r_W(0.0, 0.0, scenario_.grid.table_z - data.xipos[3 * object_body_ + 2]);
    simulation_->SetBodyWrench(object_body_, f_W, r_W.cross(f_W));
    if (simulation_->Step(1) == sim::SimStatus::kUnstable) break;
  }
  simulation_->SetBodyWrench(object_body_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  simulation_->Step(static_cast<int>(std::round(options_.push_settle_time / dt)));
}

}  // namespace ecaif::scenarios
