#pragma once

// The MuJoCo world: SPEC.md section 3, a thin bridge from the World interface (Algorithm 1) to
// the simulator. A Move becomes the skills of sim/skills.h (pick, or carry and place, with
// contact physics only), an observation is the simulation read through sim/observer.h, and a
// posture event moves the robot to its new rest configuration. The physics, not the rules of
// scenarios/rules.h, decides every outcome.

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenarios/scenario.h"
#include "scenarios/world.h"
#include "sim/observer.h"
#include "sim/simulation.h"
#include "sim/skills.h"

namespace ecaif::scenarios {

// Parameters of the MuJoCo world that are not scenario data.
struct MujocoWorldOptions {
  // Keyframe of the scene that Reset starts from (both arms at rest, object at its start).
  std::string keyframe = "home";
  // Seeded jitter of the object's start pose at Reset: x and y uniform in +-jitter_xy (m), yaw
  // about the world z axis uniform in +-jitter_yaw (rad). 0 disables either.
  double jitter_xy = 0.002;
  double jitter_yaw = 3.0 * 3.14159265358979323846 / 180.0;
  // Simulated time (s, >= 0) Reset lets the physics settle after placing the robots and the
  // object, before the first observation.
  double settle_time = 0.2;
  // Skill settings; table_z is always taken from the scenario's grid.
  sim::SkillOptions skills;
  // Per-robot skill settings by model prefix ("ur5e", "cobotta"); a robot without an entry gets
  // sim::RobotConfig's defaults. The prefix and the safety zone's x_max are always set from the
  // scenario. The defaults are the settings that tests/sim/skills_test.cc validates.
  std::map<std::string, sim::RobotConfig> robot_configs = DefaultRobotConfigs();
  // Observation noise: standard deviation (m, >= 0) of the Gaussian noise on every observed x
  // and y, drawn from an RNG seeded by Reset's seed; 0 (the default) observes exactly.
  double noise_std = 0.0;

  // The validated per-robot settings: COBOTTA opens its 30 mm gripper to 0.015 m per finger and
  // moves freely at 0.8 rad/s; UR5e uses sim::RobotConfig's defaults.
  static std::map<std::string, sim::RobotConfig> DefaultRobotConfigs();
};

class MujocoWorld final : public World {
 public:
  // Loads the scenario's `scene` (an absolute path, as LoadScenario resolves it) and binds each
  // robot to the model's names by its prefix: the stem of its `model` file ("ur5e.xml" ->
  // "ur5e"), or its lowercased name when it has no model. The world starts in the initial
  // state of the scenario's first case with seed 0. Throws std::invalid_argument when the
  // scenario has no scene or no case, a robot's names are missing from the model, a posture's
  // q has the wrong size, or a robot's `base` position differs from the model's base body
  // `<prefix>_base` by more than 1 mm (the orientation is not checked); throws sim::SimError when the scene does not load or the keyframe is missing.
  MujocoWorld(Scenario scenario, const MujocoWorldOptions& options);
  // As above with default MujocoWorldOptions.
  explicit MujocoWorld(Scenario scenario);
  ~MujocoWorld() override;
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  // Restores the keyframe, puts every robot whose initial posture (the case's) has a q in that
  // configuration, jitters the object's start pose from `seed` alone (MujocoWorldOptions) and
  // lets the physics settle for settle_time. sim_time() restarts at 0. Throws
  // std::invalid_argument when the case's posture list does not have one valid entry per robot.
  void Reset(const Case& c, std::uint64_t seed) override;

  // Reads the simulation through sim::Discretize with the scenario's grid and tolerance: the
  // object and each hand at the nearest point within tolerance (std::nullopt when off the grid
  // or fallen off the table), a held object at the point under the hand, a hand at one of its
  // robot's rest positions at its home.
  WorldObservation Observe() const override;

  // Stop: kNothing, no physics. Move(r, w): a target outside r's safety zone is kInfeasible
  // with nothing moved. If r holds the object it carries it to w, sets it down, opens, lifts
  // and returns to rest (kPlaced). Otherwise it goes to w and closes the gripper: with the
  // object between the fingers it lifts and holds it above w (kGrasped), else it reopens and
  // returns to rest (kMoved). No IK solution before any motion: kInfeasible; a blocked pose or
  // no collision-free path before any motion: kBlocked (the hand, holding or not, stays where
  // it was). Anything that fails part way (grasp lost, timeout, a path not found after the arm
  // moved, unstable physics) is kFailed with the skill's detail; a robot that is then not
  // holding the object tries to return to rest. Throws std::invalid_argument for a robot or
  // point index out of range.
  ActionResult Apply(const RobotAction& action) override;

  // Makes the posture's q the robot's rest configuration and moves there physically
  // (sim::SkillRunner::SetRestPosture); a posture without q only changes the observed posture
  // index. The outcome of the motion is kept in last_posture_result(). Throws
  // std::invalid_argument for indices out of range.
  void SetPosture(int robot, int posture) override;

  // True when object 0 lies on the table (its centre within 3 mm of its resting height) within
  // the current case's success_tolerance (m, x-y) of grid point `target`, and no gripper pad
  // touches it. False for a target index out of range.
  bool IsSuccess(int target) const override;

  // Simulated time since the end of Reset's settling, s.
  double sim_time() const override;

  // The outcome of the last SetPosture motion (kOk with sim_time 0 before any).
  const sim::SkillResult& last_posture_result() const { return last_posture_result_; }

  // Outcome, detail, planning and simulated time of the skills of the last Apply, in order
  // (empty after Stop or an action refused before any skill ran).
  const std::vector<sim::SkillResult>& last_skills() const { return last_skills_; }

  // The simulation, read-only (for rendering and tests).
  const sim::Simulation& simulation() const { return *simulation_; }

 private:
  struct RobotBinding;

  // A seed for the next skill: a mix of the Reset seed and a counter of skills run since.
  std::uint64_t NextSeed();

  Scenario scenario_;
  MujocoWorldOptions options_;
  std::unique_ptr<sim::Simulation> simulation_;
  std::unique_ptr<sim::SkillRunner> skills_;
  std::vector<RobotBinding> robots_;
  std::vector<sim::GridPoint> grid_;
  std::vector<sim::HandGridInfo> hand_info_;
  sim::ObserverOptions observer_;
  Case case_;
  std::vector<int> postures_;
  std::uint64_t seed_ = 0;
  std::uint64_t skill_count_ = 0;
  double time_origin_ = 0.0;
  int object_qpos_ = -1;
  double object_rest_z_ = 0.0;
  mutable std::unique_ptr<std::mt19937_64> noise_rng_;
  sim::SkillResult last_posture_result_;
  std::vector<sim::SkillResult> last_skills_;
};

}  // namespace ecaif::scenarios
