#pragma once

// The MuJoCo world: a thin bridge from the World interface (Algorithm 1) to the simulator. The
// cell is assembled from the scenario (CellSpecOf, sim/cell.h): every robot's MJCF at its base
// with its names prefixed, every object a free box at its start, the grid and the table. A Move
// becomes the skills of sim/skills.h (pick, or carry and place, with contact physics only), an
// observation is the simulation read through sim/observer.h, and a posture event moves the
// robot to its new rest configuration. The physics, not the rules of scenarios/rules.h, decides
// every outcome (docs/method.md, "From action to physics").

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenarios/frame_source.h"
#include "scenarios/scenario.h"
#include "scenarios/world.h"
#include "sim/camera_observer.h"
#include "sim/cell.h"
#include "sim/observer.h"
#include "sim/render.h"
#include "sim/simulation.h"
#include "sim/skills.h"
#include "worlds/mujoco_cell.h"

namespace ecaif::worlds {

// Parameters of the MuJoCo world that are not scenario data.
struct MujocoWorldOptions {
  // Seeded jitter of the object's start pose at Reset: x and y uniform in +-jitter_xy (m), yaw
  // about the world z axis uniform in +-jitter_yaw (rad). 0 disables either.
  double jitter_xy = 0.002;
  double jitter_yaw = 3.0 * 3.14159265358979323846 / 180.0;
  // Seeded friction jitter at Reset, relative: the object's friction coefficients, and those of
  // each robot's two pads, are the model's nominal values times one factor per group (object;
  // each robot's pads) drawn uniformly in [1 - friction_jitter, 1 + friction_jitter], from
  // Reset's seed alone. In [0, 1); 0 restores the nominal values.
  double friction_jitter = 0.05;
  // Simulated time (s, >= 0) Reset lets the physics settle after placing the robots and the
  // object, before the first observation.
  double settle_time = 0.2;
  // Skill settings; table_z is always taken from the scenario's grid. Each robot's own settings
  // (speeds, gripper, grasp height) come from its robot file (sim::BindRobot), its safety zone
  // from the scenario.
  sim::SkillOptions skills;
  // Motion frames (MujocoWorld::set_record_frames): the camera that renders them ("front" or
  // "overhead", which the cell assembler adds) and their size in pixels (positive, at most the
  // scene's <visual><global offwidth/offheight>, 1280 x 960 in models/scene.xml).
  std::string frame_camera = "front";
  int frame_width = 480;
  int frame_height = 360;
  // Video (MujocoWorld::set_video_recorder): an action that takes no simulated time (Stop, or a
  // move refused before any motion) is shown for this long (s of video, >= 0) as still frames,
  // so that its label can be read; the frames' sim_time does not advance meanwhile.
  double video_still_time = 0.5;
  // How a disturbance pushes the object (FaultSettings::disturbance.object_push): a horizontal
  // force at the object's centre of mass, with the torque that puts its line of action on the
  // table plane (so the push does not tip the object), servoing the object towards the pushed
  // position (gains 1/s^2 and 1/s, times the object's mass, plus its sliding friction) for
  // push_time s, after which the force is removed and the object left to come to rest for
  // push_settle_time s.
  double push_kp = 100.0;
  double push_kd = 20.0;
  double push_time = 0.5;
  double push_settle_time = 0.3;
  // After a move that failed part way (a lost grasp drops the object), the physics runs on
  // until every object is at rest (linear speed below rest_speed m/s and angular speed below
  // 10 x rest_speed rad/s) or for at most drop_settle_time s, so that the next observation sees
  // where a dropped object came to rest, not where it was in the air.
  double drop_settle_time = 2.0;
  double rest_speed = 0.005;
};

// A World on MuJoCo physics that renders: it is its own FrameSource (frames()).
class MujocoWorld final : public scenarios::World, public scenarios::FrameSource {
 public:
  // Assembles and compiles the scenario's cell as the world plays it (CellSpecOf of
  // TrueScenario(scenario): with the unmodelled obstacles standing on the table) and binds each
  // robot to it (sim::BindRobot with RobotPrefix); a Move to a point of the robot's
  // unmodelled.unreachable is infeasible before anything moves. The world starts in the initial
  // state of the scenario's first case with seed 0. Throws std::invalid_argument when the scenario
  // has no case, a robot has no model or base, a robot file lacks a fact the skills need, a posture
  // has no q or a q of the wrong size, friction_jitter is outside [0, 1), or the camera observer
  // is asked for with an object whose colour is grey; throws sim::SimError naming the file and
  // line when the scene or a robot file does not parse or the cell does not compile, and when
  // an observer camera that is not placed is not a camera of the cell.
  MujocoWorld(scenarios::Scenario scenario, const MujocoWorldOptions& options);
  // As above with default MujocoWorldOptions.
  explicit MujocoWorld(scenarios::Scenario scenario);
  ~MujocoWorld() override;
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  // Resets the simulation to the case's initial state: every robot at rest in its initial posture
  // (the case's; servos holding it, gripper at its rest opening), every object at the case's
  // start point, upright; seeds the fault streams of the scenario's `faults` from `seed`, jitters
  // the object's start pose and the object and pad friction from `seed` alone (MujocoWorldOptions;
  // the friction is set from the nominal values of the loaded model each time, so nothing carries
  // over from an earlier episode) and lets the physics settle for settle_time. sim_time() restarts
  // at 0: a reused world then behaves exactly like a new one reset with the same case and seed.
  // Throws std::invalid_argument when the case's posture list does not have one valid entry per
  // robot, WorldFault when the settling is unstable.
  void Reset(const scenarios::Case& c, std::uint64_t seed) override;

  // Reads the simulation through sim::Discretize with the scenario's grid and tolerance: every
  // object at the nearest point within the recovery radius (Grid::ObjectRadius) and each hand
  // at the nearest point within tolerance (std::nullopt when off the grid or fallen off the
  // table), a held object at the point under the hand, a hand at one of its
  // robot's rest positions at its home.
  // With the scenario's observer.kind camera the objects are observed through
  // sim::CameraObserver instead (the scenario's cameras, or the cell's "overhead" and "front"
  // at 640 x 480): each object at the point nearest the cameras' estimate within the recovery
  // radius, none when no camera sees it; the hands as above. Its renders are made on the
  // calling thread (renderers made at the first observation) and the estimate is kept for the
  // state it was made of (simulated time and qpos), so that observing an unchanged state again
  // renders nothing. The skills aim and LostObject decides from the simulation's state either
  // way. A render that fails throws sim::SimError.
  scenarios::WorldObservation Observe() const override;

  // What the ground-truth observer sees now (sim::Discretize, as Observe without the camera
  // observer), whatever the scenario's observer: `ecaif calibrate` compares the two.
  scenarios::WorldObservation GroundTruthObservation() const;
  // The robot (scenario index) whose hand holds each object now (sim::HandSnapshot::
  // held_object), -1 for an object no hand holds; one entry per object.
  std::vector<int> ObjectHolders() const;

  // The camera observer, or nullptr with the ground-truth observer (for tests and pictures).
  sim::CameraObserver* camera_observer() const { return camera_observer_.get(); }
  // What the cameras saw at the last Observe (nullopt before the first, and with the
  // ground-truth observer).
  const std::optional<sim::CameraEstimates>& camera_estimates() const { return camera_estimates_; }

  // Stop: kNothing, no physics. Move(r, w): a target outside r's safety zone is kInfeasible
  // with nothing moved. If r holds an object (or rests at its home over an object seen there,
  // which it then picks up first; w its home: kPlaced with nothing moved) it carries it to w,
  // sets it down, opens, lifts and returns to rest (kPlaced). Otherwise it goes to w and closes
  // the gripper, aiming at an object seen at w where it lies (centre and turn, PickObject), else
  // at w: with the object between the fingers it lifts and holds it (kGrasped), else it reopens
  // and returns to rest (kMoved). No IK solution before any motion: kInfeasible; a blocked pose or
  // no collision-free path before any motion: kBlocked (the hand, holding or not, stays where
  // it was). Anything that fails part way (grasp lost, timeout, a path not found after the arm
  // moved) is kFailed with the skill's detail; a robot that is then not holding the object
  // tries to return to rest. A carry may suffer a seeded grasp slip (the scenario's
  // faults.grasp_slip; sim::GripSlip). Throws std::invalid_argument for a robot or point index
  // out of range, and WorldFault when the physics became unstable or MuJoCo warned (see
  // WorldFault; then, and after any other call that throws WorldFault, only Reset may follow).
  scenarios::ActionResult Apply(const scenarios::RobotAction& action) override;

  // Makes the posture's q the robot's rest configuration and moves there physically
  // (sim::SkillRunner::SetRestPosture); a posture without q only changes the observed posture
  // index. The outcome of the motion is kept in last_posture_result(). Throws
  // std::invalid_argument for indices out of range, WorldFault as Apply.
  void SetPosture(int robot, int posture) override;

  // True when every object with a target lies on the table (its centre within 3 mm of its
  // resting height) within the current case's success_tolerance (m, x-y) of its target grid
  // point, held by no hand and touched by no gripper pad. False for a target index out of range
  // or when no object has a target.
  bool IsSuccess(const std::vector<int>& targets) const override;

  // Simulated time since the end of Reset's settling, s.
  double sim_time() const override;

  // The disturbance of the scenario's `faults` (FaultSettings::disturbance): with its
  // probability, pushes a resting object (MujocoWorldOptions::push_*) and offsets the
  // configured robot's rest configuration (unless it holds the object), which then moves there
  // physically (sim::SkillRunner::SetRestPosture). Draws the same numbers from its own stream
  // every timestep, whatever happens. Nothing when the disturbance is off.
  void BeginTimestep(int tau) override;

  // An object that no hand holds and no Move can reach any more: fallen off the table (lower
  // than its top by ObserverOptions::fall_margin), or farther than the grid's recovery radius
  // (Grid::ObjectRadius) from every point; says which and where, e.g. "object lies at x 0.170,
  // y 0.095 m, farther than the recovery radius 0.120 m from every grid point".
  std::optional<std::string> LostObject() const override;

  // Grasp slips and disturbances injected since the last Reset.
  scenarios::InjectedFaults injected_faults() const override { return injected_; }

  // The outcome of the last SetPosture motion (kOk with sim_time 0 before any).
  const sim::SkillResult& last_posture_result() const { return last_posture_result_; }

  // Outcome, detail, planning and simulated time of the skills of the last Apply, in order
  // (empty after Stop or an action refused before any skill ran).
  const std::vector<sim::SkillResult>& last_skills() const { return last_skills_; }

  // This world's frames and video: the world itself.
  scenarios::FrameSource* frames() override { return this; }

  // Turns motion-frame recording on or off (off when the world is made). While on, Reset
  // discards the frames recorded so far and records the initial state, and every Apply and every
  // SetPosture motion records the state after it (WorldFrame::label), rendered from
  // MujocoWorldOptions::frame_camera through OSMesa (sim::Renderer, one per world, made at the
  // first frame and used on the calling thread only). Rendering reads the simulation and never
  // changes it: the physics is the same with recording on or off. A frame that cannot be
  // rendered (OSMesa not available) throws sim::SimError from the call that records it.
  void set_record_frames(bool on) override { record_frames_ = on; }
  // True while frames are recorded.
  bool record_frames() const { return record_frames_; }
  // Returns the frames recorded since the last Reset or call, oldest first, and forgets them
  // (WorldFrame::label says what each shows). Empty when recording is off.
  std::vector<scenarios::WorldFrame> TakeRecordedFrames() override;

  // Starts (a non-empty `recorder`) or stops (an empty one) the recording of a video at `fps`
  // frames per second of simulated time (> 0, else std::invalid_argument). While on, Reset sends
  // the first frame (sim_time 0) after its settling, and every physics step the skills, posture
  // motions and disturbances take sends the frames whose time k / fps it reached (one frame per
  // 1/fps of simulated time, rendered through the same OSMesa renderer as the motion frames:
  // each frame shows the state at the start of the step that reached its time, one physics
  // timestep behind). An action that takes no simulated time adds video_still_time of still
  // frames. Rendering only reads the simulation: the physics and every result are the same
  // with recording on or off. A frame that cannot be rendered throws sim::SimError from the call
  // that stepped. The recorder is kept across Reset until it is replaced or cleared.
  void set_video_recorder(double fps, scenarios::VideoRecorder recorder) override;

  // The size of the motion and video frames (MujocoWorldOptions::frame_width, frame_height).
  scenarios::FrameSize frame_size() const override;

  // The simulation, read-only (for rendering and tests).
  const sim::Simulation& simulation() const { return *simulation_; }

  // The options in effect: those given, with the skills' table_z from the grid and their
  // plan_time_limit from faults.planner_time_limit when that is set.
  const MujocoWorldOptions& options() const { return options_; }

 private:
  // One scenario robot bound to the assembled model.
  struct RobotBinding {
    // Its ids and settings in the model (sim/robot_model.h).
    sim::RobotModel model;
    // Index in SkillRunner, in the cell layout's hands and in WorldSnapshot::hands (the scenario's
    // robot index).
    int skill_index = -1;
    // q of every posture.
    std::vector<Eigen::VectorXd> posture_q;
    // Shorthands for model.arm.
    const sim::ArmSpec& arm() const { return model.arm; }
  };

  // The end of an action whose skill failed part way: kFailed with `verb`, the skill's outcome
  // and detail; a robot `r` (skill index) then holding nothing tries to return to rest, and the
  // objects come to rest (SettleObjects).
  scenarios::ActionResult FailedPart(int r, const std::string& name, const std::string& verb,
                                     const sim::SkillResult& skill);
  // Steps the physics, the arms servoing where they are, until every object is at rest or
  // options_.drop_settle_time has passed (MujocoWorldOptions::rest_speed); stops early on an
  // unstable step, which the caller's CheckPhysics reports.
  void SettleObjects();
  // Address in qvel of the free joint of the object body `body`: its linear velocity (m/s, W)
  // is qvel[a..a+2], its angular velocity (rad/s) qvel[a+3..a+5].
  int ObjectDofAddress(int body) const;
  // Index of an object no hand holds that `seen` shows at grid point `point`, or -1.
  int ObjectSeenAt(const sim::GridObservation& seen, int point) const;
  // Robot r (skill index) picks object `object` where `snapshot` shows it: the hand over its
  // centre, turned to its faces (the pose a camera's estimate would give).
  sim::SkillResult PickObject(int r, const sim::WorldSnapshot& snapshot, int object,
                              std::uint64_t seed);
  // A seed for the next skill: a mix of the Reset seed and a counter of skills run since.
  std::uint64_t NextSeed();
  // Apply without the frame: the skills of one action and their outcome.
  scenarios::ActionResult ApplyAction(const scenarios::RobotAction& action);
  // ApplyAction's first part of a carry from home (robot r, skill index, resting at home over
  // `object`, seen in `seen`; docs/semantics.md, "Holding"): the move's result when it ends
  // here (a centred object left at home, a target it could not set the object down at, a pick
  // that failed), else std::nullopt once the hand holds the object. `name` names the action.
  std::optional<scenarios::ActionResult> PickUpAtHome(int r, const scenarios::RobotAction& action,
                                                      const sim::WorldSnapshot& snapshot,
                                                      const sim::GridObservation& seen, int object,
                                                      const std::string& name);
  // Renders the current state and appends it to frames_ with `label`, when recording.
  void RecordFrame(const std::string& label);
  // The renderer, made at the first frame.
  sim::Renderer& FrameRenderer();
  // Renders the current state and sends it to the video recorder `copies` times.
  void SendVideoFrame(int copies = 1);
  // After a physics step: sends the frames whose time the simulation reached.
  void OnVideoStep(const mjData& data);
  // Throws WorldFault naming `during` and MuJoCo's messages when the simulation's status is not
  // kOk.
  void CheckPhysics(const std::string& during) const;
  // True when object `object` of `snapshot` rests released at `point` (IsSuccess's test).
  bool ObjectRestsAt(const sim::WorldSnapshot& snapshot, int object,
                     const scenarios::GridPoint& point) const;
  // The grasp slip of the next carry, drawn from the slip stream (two draws per carry).
  std::optional<sim::GripSlip> NextSlip();
  // Pushes the object towards p_W + distance * (cos angle, sin angle) (MujocoWorldOptions::
  // push_*), unless a hand holds it.
  void PushObject(double distance, double angle);

  scenarios::Scenario scenario_;
  MujocoWorldOptions options_;
  // the compiled cell; simulation_ is its simulation
  BoundCell cell_;
  sim::Simulation* simulation_ = nullptr;
  std::unique_ptr<sim::SkillRunner> skills_;
  std::vector<RobotBinding> robots_;
  // the observer's home test per robot: the rest positions of its postures, and in hand_info_
  // (reset from nominal_hand_info_ at Reset) also those a disturbance moved its rest to
  std::vector<sim::HandGridInfo> nominal_hand_info_;
  std::vector<sim::HandGridInfo> hand_info_;
  sim::ObserverOptions observer_;
  scenarios::Case case_;
  std::vector<int> postures_;
  std::uint64_t seed_ = 0;
  std::uint64_t skill_count_ = 0;
  double time_origin_ = 0.0;
  // qpos address of each object's free joint, and each object's resting height after Reset
  std::vector<int> object_qpos_;
  std::vector<double> object_rest_z_;
  // geoms whose friction Reset jitters, one group per factor (the object; each robot's pads),
  // with the nominal coefficients of the loaded model
  std::vector<std::vector<std::pair<int, Eigen::Vector3d>>> friction_groups_;
  // fault streams (seeded at Reset), counts, and each robot's rest configuration before any
  // disturbance (its posture's)
  std::mt19937_64 slip_rng_;
  std::mt19937_64 disturbance_rng_;
  scenarios::InjectedFaults injected_;
  std::vector<Eigen::VectorXd> nominal_rest_;
  sim::SkillResult last_posture_result_;
  std::vector<sim::SkillResult> last_skills_;
  bool record_frames_ = false;
  // Apply calls since Reset (the t of a frame's label)
  int applied_ = 0;
  std::vector<scenarios::WorldFrame> frames_;
  // video: rate, recorder, whether Reset has started it, the index of the next frame on the
  // simulated-time schedule, and what the frames show
  double video_fps_ = 0.0;
  scenarios::VideoRecorder video_recorder_;
  bool video_running_ = false;
  std::int64_t video_next_frame_ = 0;
  int timestep_ = 0;
  std::string activity_;
  mutable std::string object_observed_;
  // made at the first frame; declared after simulation_, so destroyed before its model
  std::unique_ptr<sim::Renderer> renderer_;
  // the camera observer (observer.kind camera), and its last estimate with the state it was
  // made of; declared after simulation_, so destroyed before its model
  mutable std::unique_ptr<sim::CameraObserver> camera_observer_;
  mutable std::optional<sim::CameraEstimates> camera_estimates_;
  mutable double camera_time_ = 0.0;
  mutable std::vector<mjtNum> camera_qpos_;
};

}  // namespace ecaif::worlds
