#include "worlds/mujoco_world.h"

#include <algorithm>
#include <array>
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

namespace ecaif::worlds {

namespace {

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

// the friction group of a robot's pads: each pad's geom and its nominal friction
std::vector<std::pair<int, Eigen::Vector3d>> PadFriction(const sim::Simulation& simulation,
                                                         const sim::RobotModel& robot) {
  return {{robot.left_pad, simulation.GeomFriction(robot.left_pad)},
          {robot.right_pad, simulation.GeomFriction(robot.right_pad)}};
}

// the observer's facts of a hand: its home point and the tool's rest position at each of its
// `postures` (world frame, m), computed on `scratch` (whose qpos holds the rest of the cell)
sim::HandGridInfo RestHandInfo(const mjModel& model, const sim::ArmSpec& arm,
                               const std::vector<Eigen::VectorXd>& postures, int home,
                               mjData* scratch) {
  sim::HandGridInfo info;
  info.home = home;
  for (const Eigen::VectorXd& q : postures) {
    sim::SetArmConfiguration(arm, q, *scratch);
    mj_kinematics(&model, scratch);
    const mjtNum* p = scratch->site_xpos + 3 * arm.site_id;
    info.rest_positions.emplace_back(p[0], p[1], p[2]);
  }
  return info;
}

// the camera observer of the scenario's `observer` section: its cameras (the cell's "overhead"
// and "front" when it names none) as the compiled cell places them in `data` (after
// mj_forward), looking for each object by its colour
std::unique_ptr<sim::CameraObserver> MakeCameraObserver(const mjModel& model, const mjData& data,
                                                        const scenarios::Scenario& scenario) {
  std::vector<scenarios::ObserverCamera> wanted = scenario.observer.cameras;
  if (wanted.empty()) {
    scenarios::ObserverCamera overhead;
    overhead.name = "overhead";
    scenarios::ObserverCamera front;
    front.name = "front";
    wanted = {overhead, front};
  }
  std::vector<sim::CameraModel> cameras;
  cameras.reserve(wanted.size());
  for (const scenarios::ObserverCamera& camera : wanted) {
    cameras.push_back(sim::CameraFromModel(model, data, camera.name, camera.width, camera.height));
  }
  std::vector<std::array<double, 3>> rgb;
  std::vector<double> half_heights;
  for (const scenarios::Object& object : scenario.objects) {
    rgb.push_back({object.rgba[0], object.rgba[1], object.rgba[2]});
    half_heights.push_back(0.5 * object.size[2]);
  }
  sim::CameraObserverOptions camera_options;
  camera_options.segmentation.hue_tolerance = scenario.observer.hue_tolerance;
  camera_options.segmentation.min_pixels = scenario.observer.min_pixels;
  return std::make_unique<sim::CameraObserver>(model, std::move(cameras), rgb, half_heights,
                                               camera_options);
}

// how far below the tool site `robot` holds the centre of each object (m): a top-down grasp
// holds the pads' centre at the robot's grasp height above the table, and the tool site as far
// above it as the pads lie beyond it when closed on the object's width (0 for slide fingers;
// 2.6 mm for the 2F-140 on the 20 mm cube), as the skills place it
std::vector<double> HeldDepths(const sim::RobotModel& robot,
                               const std::vector<scenarios::Object>& objects) {
  const sim::GripperKinematics& fingers = robot.kinematics;
  std::vector<double> depths;
  depths.reserve(objects.size());
  for (const scenarios::Object& object : objects) {
    const double width = std::min(object.size[0], object.size[1]);
    const double half_height = 0.5 * object.size[2];
    depths.push_back(robot.config.grasp_height + fingers.PadDepth(fingers.CommandForGap(width)) -
                     half_height);
  }
  return depths;
}

// throws std::invalid_argument unless case `c` has one posture per robot, each a posture of
// its robot, and one start per object
void CheckCaseFits(const scenarios::Scenario& scenario, const scenarios::Case& c) {
  const int num_robots = static_cast<int>(scenario.robots.size());
  if (static_cast<int>(c.postures.size()) != num_robots) {
    throw std::invalid_argument("MujocoWorld::Reset: expected one posture per robot (" +
                                std::to_string(num_robots) + "), found " +
                                std::to_string(c.postures.size()));
  }
  for (int r = 0; r < num_robots; ++r) {
    if (c.postures[r] < 0 ||
        c.postures[r] >= static_cast<int>(scenario.robots[r].postures.size())) {
      throw std::invalid_argument("MujocoWorld::Reset: posture " + std::to_string(c.postures[r]) +
                                  " of robot " + scenario.robots[r].name + " out of range");
    }
  }
  if (c.starts.size() != scenario.objects.size()) {
    throw std::invalid_argument("MujocoWorld::Reset: expected one start per object (" +
                                std::to_string(scenario.objects.size()) + "), found " +
                                std::to_string(c.starts.size()));
  }
}

// the seeded offsets of `num_objects` objects' start poses: x, y (m, within jitter_xy) and yaw
// (rad, within jitter_yaw), from stream 0 of `seed`
std::vector<std::array<double, 3>> StartJitter(const MujocoWorldOptions& options,
                                               std::uint64_t seed, std::size_t num_objects) {
  std::mt19937_64 rng(scenarios::MixSeed(seed, 0));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::array<double, 3>> jitter;
  jitter.reserve(num_objects);
  for (std::size_t o = 0; o < num_objects; ++o) {
    const double dx = options.jitter_xy * unit(rng);
    const double dy = options.jitter_xy * unit(rng);
    const double yaw = options.jitter_yaw * unit(rng);
    jitter.push_back({dx, dy, yaw});
  }
  return jitter;
}

// sets every geom of each friction group to its nominal friction times one seeded factor per
// group in [1 - jitter, 1 + jitter], from stream 2 of `seed`
void JitterFriction(const std::vector<std::vector<std::pair<int, Eigen::Vector3d>>>& groups,
                    double jitter, std::uint64_t seed, sim::Simulation* simulation) {
  std::mt19937_64 friction_rng(scenarios::MixSeed(seed, 2));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const auto& group : groups) {
    const double factor = 1.0 + jitter * unit(friction_rng);
    for (const auto& [geom, nominal] : group) simulation->SetGeomFriction(geom, factor * nominal);
  }
}

// `robot` bound to its safety zone: the skills keep the tool at x <= zone.x_max when the zone
// gives one
sim::RobotModel WithinZone(sim::RobotModel robot, const scenarios::SafetyZone& zone) {
  robot.config.safety_x_max.reset();
  if (zone.enabled && std::isfinite(zone.x_max)) robot.config.safety_x_max = zone.x_max;
  return robot;
}

}  // namespace

MujocoWorld::MujocoWorld(scenarios::Scenario scenario, const MujocoWorldOptions& options)
    : scenario_(scenarios::TrueScenario(std::move(scenario))), options_(options) {
  if (scenario_.cases.empty()) {
    throw std::invalid_argument("MujocoWorld: the scenario has no case");
  }
  if (!(options_.friction_jitter >= 0.0 && options_.friction_jitter < 1.0)) {
    throw std::invalid_argument("MujocoWorld: expected friction_jitter in [0, 1), got " +
                                std::to_string(options_.friction_jitter));
  }
  cell_ = BuildCell(scenario_);
  for (std::size_t r = 0; r < cell_.robots.size(); ++r) {
    RobotBinding binding;
    binding.model = cell_.robots[r];
    binding.skill_index = static_cast<int>(r);
    binding.posture_q = cell_.posture_q[r];
    robots_.push_back(std::move(binding));
  }
  simulation_ = cell_.simulation.get();
  object_qpos_ = cell_.object_qpos;
  const mjModel& model = simulation_->model();

  // the friction groups: each object, then each robot's pads (nominal values of the model)
  for (const sim::ObjectLayout& object : simulation_->layout().objects) {
    friction_groups_.push_back({{object.geom, simulation_->GeomFriction(object.geom)}});
  }
  for (const RobotBinding& binding : robots_) {
    friction_groups_.push_back(PadFriction(*simulation_, binding.model));
  }

  observer_.tolerance = scenario_.grid.tolerance;
  observer_.object_radius = scenario_.grid.ObjectRadius();
  observer_.table_z = scenario_.grid.table_z;
  options_.skills.table_z = scenario_.grid.table_z;
  if (scenario_.faults.planner_time_limit > 0) {
    options_.skills.plan_time_limit = scenario_.faults.planner_time_limit;
  }

  // rest positions of the tool for every posture (the observer's home test)
  sim::MjDataPtr scratch(mj_makeData(&model));
  std::copy_n(simulation_->data().qpos, model.nq, scratch->qpos);
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    nominal_hand_info_.push_back(RestHandInfo(model, robots_[r].arm(), robots_[r].posture_q,
                                              scenario_.robots[r].home, scratch.get()));
  }
  if (scenario_.observer.kind == scenarios::ObserverKind::kCamera) {
    // the cameras as the compiled cell places them (cam_xpos and cam_xmat need mj_camlight)
    mj_forward(&model, scratch.get());
    camera_observer_ = MakeCameraObserver(model, *scratch, scenario_);
    std::vector<std::vector<double>> depths;
    for (const RobotBinding& binding : robots_) {
      depths.push_back(HeldDepths(binding.model, scenario_.objects));
    }
    camera_observer_->set_held_depths(std::move(depths));
  }
  Reset(scenario_.cases.front(), 0);
}

namespace {

const MujocoWorldOptions& DefaultOptions() {
  static const MujocoWorldOptions options;
  return options;
}

}  // namespace

MujocoWorld::MujocoWorld(scenarios::Scenario scenario)
    : MujocoWorld(std::move(scenario), DefaultOptions()) {}

MujocoWorld::~MujocoWorld() = default;

void MujocoWorld::Reset(const scenarios::Case& c, std::uint64_t seed) {
  CheckCaseFits(scenario_, c);
  const int num_robots = static_cast<int>(scenario_.robots.size());
  case_ = c;
  hand_info_ = nominal_hand_info_;
  // an object farther from its point than the case's success tolerance (or the grid's, when
  // smaller) is reported off-centre: seen, it is not placed
  observer_.centre_tolerance = std::min(scenario_.grid.tolerance, c.success_tolerance);
  postures_ = c.postures;
  seed_ = seed;
  skill_count_ = 0;
  last_skills_.clear();
  last_posture_result_ = sim::SkillResult{};
  slip_rng_.seed(scenarios::MixSeed(seed, scenarios::kFaultStreamGraspSlip));
  disturbance_rng_.seed(scenarios::MixSeed(seed, scenarios::kFaultStreamDisturbance));
  injected_ = scenarios::InjectedFaults{};

  // no video frames while settling (time_origin_ is not yet the episode's)
  video_running_ = false;
  // the initial state of the case with the objects' seeded start poses; the skill runner is
  // rebuilt afterwards so that each robot's rest configuration is its initial posture
  skills_.reset();
  simulation_->ResetData();
  sim::SimState state =
      CaseState(scenario_, c, cell_, StartJitter(options_, seed, scenario_.objects.size()));
  // one friction factor per group, from its own stream of the seed
  JitterFriction(friction_groups_, options_.friction_jitter, seed, simulation_);
  simulation_->RestoreState(state);
  const int settle_steps =
      static_cast<int>(std::round(options_.settle_time / simulation_->model().opt.timestep));
  time_origin_ = simulation_->data().time;
  simulation_->Step(settle_steps);
  CheckPhysics("Reset (settling)");
  time_origin_ = simulation_->data().time;
  object_rest_z_.clear();
  for (int adr : object_qpos_) object_rest_z_.push_back(simulation_->data().qpos[adr + 2]);

  std::vector<sim::RobotModel> models;
  models.reserve(robots_.size());
  for (int r = 0; r < num_robots; ++r) {
    models.push_back(WithinZone(robots_[r].model, scenario_.robots[r].safety_zone));
  }
  skills_ = std::make_unique<sim::SkillRunner>(*simulation_, models, options_.skills);
  nominal_rest_.clear();
  for (int r = 0; r < num_robots; ++r) nominal_rest_.push_back(skills_->rest_configuration(r));
  applied_ = 0;
  frames_.clear();
  RecordFrame("t=0 start");
  timestep_ = 0;
  activity_ = "start";
  object_observed_.clear();
  video_next_frame_ = 0;
  video_running_ = static_cast<bool>(video_recorder_);
  if (video_running_) {
    SendVideoFrame();
    video_next_frame_ = 1;
  }
}

scenarios::WorldObservation MujocoWorld::Observe() const {
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  sim::GridObservation grid;
  if (camera_observer_) {
    const mjData& data = simulation_->data();
    const mjtNum* qpos = data.qpos;
    const int nq = simulation_->model().nq;
    const bool same = camera_estimates_ && camera_time_ == data.time &&
                      std::equal(qpos, qpos + nq, camera_qpos_.begin(), camera_qpos_.end());
    if (!same) {
      camera_estimates_ = camera_observer_->Estimate(data, snapshot, observer_.table_z);
      camera_time_ = data.time;
      camera_qpos_.assign(qpos, qpos + nq);
    }
    grid = sim::CameraObserver::DiscretizeEstimates(*camera_estimates_, snapshot,
                                                    scenario_.grid.points, hand_info_, observer_);
  } else {
    grid = sim::Discretize(snapshot, scenario_.grid.points, hand_info_, observer_, nullptr);
  }
  scenarios::WorldObservation obs;
  for (const RobotBinding& binding : robots_) obs.hands.push_back(grid.hands[binding.skill_index]);
  obs.objects = grid.objects;
  obs.objects_off_centre = grid.objects_off_centre;
  obs.postures = postures_;
  // what the video shows of this observation
  if (!obs.objects.empty()) {
    object_observed_ =
        obs.objects[0] ? scenarios::PointLabel(scenario_.grid, *obs.objects[0]) : "off grid";
  }
  return obs;
}

scenarios::WorldObservation MujocoWorld::GroundTruthObservation() const {
  const sim::GridObservation grid = sim::Discretize(simulation_->Observe(), scenario_.grid.points,
                                                    hand_info_, observer_, nullptr);
  scenarios::WorldObservation obs;
  for (const RobotBinding& binding : robots_) obs.hands.push_back(grid.hands[binding.skill_index]);
  obs.objects = grid.objects;
  obs.objects_off_centre = grid.objects_off_centre;
  obs.postures = postures_;
  return obs;
}

std::vector<int> MujocoWorld::ObjectHolders() const {
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  std::vector<int> holders(snapshot.objects.size(), -1);
  for (const RobotBinding& binding : robots_) {
    const int held = snapshot.hands[static_cast<std::size_t>(binding.skill_index)].held_object;
    if (held >= 0 && held < static_cast<int>(holders.size())) {
      holders[static_cast<std::size_t>(held)] = static_cast<int>(&binding - robots_.data());
    }
  }
  return holders;
}

std::optional<std::string> MujocoWorld::LostObject() const {
  // the observer's own decision: an object no hand holds that it sees at no point (fallen off
  // the table, or beyond the recovery radius of every point)
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  const sim::GridObservation seen =
      sim::Discretize(snapshot, scenario_.grid.points, hand_info_, observer_, nullptr);
  for (std::size_t o = 0; o < snapshot.objects.size(); ++o) {
    bool held = false;
    for (const sim::HandSnapshot& hand : snapshot.hands) {
      held = held || hand.held_object == static_cast<int>(o);
    }
    if (held || seen.objects[o]) continue;
    const Eigen::Vector3d& p = snapshot.objects[o].p_WO;
    char where[160];
    if (p.z() < scenario_.grid.table_z - observer_.fall_margin) {
      std::snprintf(where, sizeof(where), " fell off the table (at x %.3f, y %.3f, z %.3f m)",
                    p.x(), p.y(), p.z());
    } else {
      std::snprintf(where, sizeof(where),
                    " lies at x %.3f, y %.3f m, farther than the recovery radius %.3f m from "
                    "every grid point",
                    p.x(), p.y(), scenario_.grid.ObjectRadius());
    }
    return scenario_.objects[o].name + where;
  }
  return std::nullopt;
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
  activity_ =
      scenario_.robots[robot].name + " posture " + scenario_.robots[robot].postures[posture].name;
  nominal_rest_[robot] = q;
  last_posture_result_ = skills_->SetRestPosture(robots_[robot].skill_index, q, NextSeed());
  CheckPhysics(scenario_.robots[robot].name + " posture " +
               scenario_.robots[robot].postures[posture].name);
  RecordFrame("t=" + std::to_string(applied_) + " " + scenario_.robots[robot].name + " posture " +
              scenario_.robots[robot].postures[posture].name);
}

bool MujocoWorld::IsSuccess(const std::vector<int>& targets) const {
  if (targets.size() != scenario_.objects.size()) return false;
  const sim::WorldSnapshot snapshot = simulation_->Observe();
  bool any = false;
  for (std::size_t o = 0; o < targets.size(); ++o) {
    const int target = targets[o];
    if (target == scenarios::kNoTarget) continue;
    if (target < 0 || target >= static_cast<int>(scenario_.grid.points.size())) return false;
    any = true;
    if (!ObjectRestsAt(snapshot, static_cast<int>(o), scenario_.grid.points[target])) return false;
  }
  return any;
}

bool MujocoWorld::ObjectRestsAt(const sim::WorldSnapshot& snapshot, int object,
                                const scenarios::GridPoint& point) const {
  const Eigen::Vector3d& p_WO = snapshot.objects[object].p_WO;
  const double distance = std::hypot(p_WO.x() - point.xy[0], p_WO.y() - point.xy[1]);
  if (distance > case_.success_tolerance) return false;
  if (std::abs(p_WO.z() - object_rest_z_[object]) > 0.003) return false;
  for (const sim::HandSnapshot& hand : snapshot.hands) {
    if (hand.held_object == object) return false;
  }
  // no pad may touch it
  const int object_geom = simulation_->layout().objects[object].geom;
  for (const sim::ContactInfo& contact : snapshot.contacts) {
    for (const RobotBinding& binding : robots_) {
      for (int pad : {binding.model.left_pad, binding.model.right_pad}) {
        if ((contact.geom1_id == pad && contact.geom2_id == object_geom) ||
            (contact.geom2_id == pad && contact.geom1_id == object_geom)) {
          return false;
        }
      }
    }
  }
  return true;
}

double MujocoWorld::sim_time() const { return simulation_->data().time - time_origin_; }

void MujocoWorld::CheckPhysics(const std::string& during) const {
  const sim::SimStatus status = simulation_->Status();
  if (status == sim::SimStatus::kOk) return;
  char time[48];
  std::snprintf(time, sizeof(time), "%.3f", simulation_->first_fault_time() - time_origin_);
  throw scenarios::WorldFault(std::string("MuJoCo ") +
                              (status == sim::SimStatus::kUnstable ? "unstable" : "warning") +
                              " during " + during + " at sim time " + time +
                              " s: " + FaultCause(sim::TakeMujocoMessages(), status));
}

}  // namespace ecaif::worlds
