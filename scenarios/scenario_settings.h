#pragma once

// The settings sections of a scenario file as plain structs: `agent` (AgentSettings, shared by
// every controller), `unmodelled` (UnmodelledFacts, what the world does and the models are not
// told), `faults` (FaultSettings, with the seed streams of the faults) and `observer`
// (ObserverSettings). Split from scenarios/scenario.h, which includes this file, so that every
// includer of scenario.h sees them as before; the sections are read and written by
// scenario_agent.cc and scenario_settings.cc (docs/scenarios.md documents the format).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/seed.h"
#include "core/action_selection.h"
#include "core/planner.h"

namespace ecaif::scenarios {

// How the agent-centric baseline's controllers share a timestep.
enum class BaselineSchedule {
  kAlgorithm1,  // the paper's: asked in robot order until one sends a move
  kEveryRobot,  // each robot's model decides and its move is applied, in robot order
};

// Whether the models carry displaced-object values (AgentSettings::displaced_objects): the
// file's `auto` (the default), `false` or `true`.
enum class DisplacedObjects { kAuto, kOff, kOn };

// Where the models expect a dropped object to land (AgentSettings::drop_landing): anywhere on the
// grid, or near the carry's path (the grid points within AgentSettings::drop_radius of the
// straight x-y line from where the carry starts to where it ends, and the carrier's home).
enum class DropLanding { kAnywhere, kNearPath };

// The agents' settings, shared by every controller. The defaults reproduce the paper
// (docs/method.md: pymdp's defaults and policy_len 4).
struct AgentSettings {
  // Planning horizon in timesteps (pymdp policy_len), in [1, 64].
  int policy_len = 4;
  // `policy_len: auto` (the classic planners) and `si_horizon: auto` (the SI planners): the
  // horizon is chosen per case by PlanningHorizon (scenarios/model_builder.h): the case's
  // shortest plan under the rules, at least policy_len (si_horizon), which keep their defaults
  // as the least horizon, and at most auto_horizon_max; written as `auto`.
  bool policy_len_auto = false;
  bool si_horizon_auto = false;
  // The longest horizon `auto` may choose, in [1, 64]: a case whose shortest plan is longer is
  // refused when the scenario is read. Written only with an automatic horizon.
  int auto_horizon_max = 8;
  // Policy precision (pymdp gamma), finite and > 0.
  double gamma = 16.0;
  // Action precision of stochastic selection (pymdp alpha), finite and > 0.
  double alpha = 16.0;
  // pymdp's action selection: argmax (first on ties) or a sample at precision alpha.
  core::SelectionMode selection = core::SelectionMode::kDeterministic;
  // Policy inference: the tree planner or pymdp's enumeration (the same numbers), or
  // sophisticated inference (core/sophisticated.h): si_pymdp, pymdp.legacy's search, or si, the
  // same search at the agent's gamma with a window relative to the best action. Both need
  // policy_len 1 (ParseScenario refuses any other).
  core::PlannerKind planner = core::PlannerKind::kTree;
  // Sophisticated inference only (written only with an SI planner): the depth of the search
  // in steps (pymdp si_horizon), in [1, 64]; the window of si (a policy is searched when its q
  // is >= max q / si_window), >= 1; pymdp's absolute thresholds on a policy's q (si_pymdp) and
  // on an outcome's probability (both), in [0, 1]; and the penalty on a policy not searched, >= 0.
  int si_horizon = 3;
  double si_window = 16.0;
  double si_policy_prune_threshold = 1.0 / 16.0;
  double si_state_prune_threshold = 1.0 / 16.0;
  double si_prune_penalty = 512.0;
  // Expected-free-energy terms (pymdp use_utility, use_states_info_gain).
  bool use_utility = true;
  bool use_states_info_gain = true;
  // Observation noise of the identity A: each column puts 1 - a_noise on the true value and
  // spreads a_noise evenly over the others; 0 <= a_noise < 1.
  double a_noise = 0.0;
  // A fitted observation model of the objects (scenarios/observation_model.h, written by
  // `ecaif calibrate`): the file's absolute path (agent.observation_model, relative to the
  // scenario file's folder), or empty (the default) for the identity A with a_noise. With it
  // every object modality's A is the file's (a_noise then applies to the other modalities only).
  std::string observation_model;
  // With observation_model: the file's ReportedPointMatrix, read by ParseScenario:
  // observation_matrix[p][q] = P(object reported at grid point q | object at point p), one row of
  // one entry per grid point each, every row summing to 1 (an object reported nowhere is left to
  // the core's missing-observation path). Empty otherwise.
  std::vector<std::vector<double>> observation_matrix;
  // Log-preference on the target point of the object modality (0 elsewhere), finite.
  double c_value = 1.0;
  // The planners' approximate mode (core::PlannerOptions::prune_mass): each belief cut to the
  // smallest support holding 1 - prune_mass of its mass; 0 is exact. In [0, 1). Used as given
  // when prune_mass_auto is false.
  double prune_mass = 0.0;
  // True (the default, the file's `prune_mass: auto` or no key): the planners' cut is
  // PlannerPruneMass's: core::AutoPruneMass of the planner (for si the noise's tails, 1e-3; 0,
  // exact, for the others); plus, when the models have displaced-object values, drop_probability +
  // displacement_probability, the mass of the unintended changes the models expect, so that
  // planning under faults costs what it costs without them while state inference keeps every
  // change (docs/method.md, "Decisions under faults" and "Sophisticated inference").
  bool prune_mass_auto = true;
  // Whether every model's object `where` also has an off-centre value per point (OffCentre,
  // scenarios/rules.h): an object a fault left near a point but outside the case's success
  // tolerance is then seen as displaced, not as placed, and the agents pick it up again
  // (docs/semantics.md, "Displaced objects"). It doubles each object's values. kAuto (the
  // default) turns it on exactly when the faults can displace an object, so that fault-free
  // runs keep the paper's models; ModelsDisplacedObjects resolves it.
  DisplacedObjects displaced_objects = DisplacedObjects::kAuto;
  // With displaced-object values: the probability, per timestep, that the models give an object
  // resting centred on a point (held by no hand) of becoming off-centre there, an unintended
  // change they expect, so that seeing one is not an impossible observation. In [0, 1).
  double displacement_probability = 0.01;
  // With displaced-object values: the probability that the models give a carry of dropping its
  // object on the way (a grasp slip), which then lies at one of the points drop_landing names,
  // centred or displaced, evenly. In [0, 1).
  double drop_probability = 0.01;
  // With displaced-object values: where a dropped object may land. kAnywhere (the default):
  // every grid point, so that no landing is an impossible observation (MuJoCo's slips have left
  // a cube 0.12 m from the straight line of its carry); kNearPath: the grid points within
  // drop_radius of the carry's path and the carrying robot's home, so that a carry's predicted
  // belief spreads over a few values instead of every point's two (the exact planner's decision
  // with the object in hand then takes a sixth of the time).
  DropLanding drop_landing = DropLanding::kAnywhere;
  // With drop_landing kNearPath: the largest x-y distance (metres, > 0) of a grid point from the
  // straight line between the carry's start and end points at which a drop may leave the
  // object; the start and end points are always included.
  double drop_radius = 0.05;
  // The schedule of the agent-centric baseline (agent kind "aif"): algorithm1 (the default,
  // the paper's) or every_robot.
  BaselineSchedule baseline_schedule = BaselineSchedule::kAlgorithm1;
  // The probability the models give a Move that would change the state of not happening at
  // all (the state stays as it was), in [0, 1); 0 (the default) keeps the rules' deterministic
  // B. A transition the model gives probability 0 can never be learned (pymdp masks its counts
  // with B > 0), so learning that a move keeps failing needs b_noise > 0.
  double b_noise = 0.0;
  // Parameter learning (core/learning.h, pymdp 0.0.7.1's update_A, update_B, update_D): which
  // of the models' A, B and D the controllers learn, each from its own observations (none by
  // default). What is learned is carried from one trial to the next of the same seed (a run's
  // --trials), never across seeds.
  bool learn_A = false;
  bool learn_B = false;
  bool learn_D = false;
  // Learning rates (pymdp lr_pA, lr_pB, lr_pD), >= 0.
  double lr_pA = 1.0;
  double lr_pB = 1.0;
  double lr_pD = 1.0;
  // The prior concentrations: pA = pA_scale * A (pymdp utils.dirichlet_like(A, scale)), pB =
  // pB_scale * B and pD = pD_scale * D; each > 0. A smaller scale learns faster.
  double pA_scale = 1.0;
  double pB_scale = 1.0;
  double pD_scale = 1.0;
  // pymdp's use_param_info_gain: the information gain about pA and pB joins each policy's G
  // (only with learn_A or learn_B).
  bool use_param_info_gain = false;

  // True when some parameter is learned.
  bool learns() const { return learn_A || learn_B || learn_D; }
};

// What the world does and the models are not told (the file's `unmodelled` section): the
// worlds and the optimal agent play by it (TrueScenario), the builders of the generative
// models never read it, so that the models' predictions fail where it matters. Empty by
// default.
struct UnmodelledFacts {
  // Grid indices, sorted, of points an obstacle stands on: every move to such a point is
  // blocked (rule 2: nothing changes). On MuJoCo a static box of obstacle_size stands on the
  // table there, which motion planning avoids and which leaves no room to grasp or place. No
  // object may start on one (in any case) and no robot's home may be one.
  std::vector<int> obstacles;
  // Edge lengths of every obstacle's box (m, each in (0, 1]); MuJoCo only.
  std::array<double, 3> obstacle_size{0.08, 0.08, 0.06};
  // unreachable[r]: grid indices, sorted, of points of robot r's declared reach that it cannot
  // really reach: a move there is infeasible (rule 1: nothing changes). Empty, or one entry per
  // robot; a robot's home is never one.
  std::vector<std::vector<int>> unreachable;

  // True when the section states nothing.
  bool empty() const;
};

// A grasp slip fault (MuJoCo backend only; the symbolic world ignores it): during a carry (a
// Move while the robot holds the object) the grip force drops for a while, so the object may
// really fall.
struct GraspSlipFault {
  // Probability per carry that a slip happens, [0, 1]; 0 (the default) turns it off.
  double probability = 0.0;
  // Grip force multiplier during the slip, [0, 1) (0: the gripper goes slack).
  double force_scale = 0.0;
  // Length of the slip, simulated s, > 0; it starts at a seeded time inside the carry motion.
  double duration = 0.3;
};

// A disturbance between timesteps (MuJoCo backend only; the symbolic world ignores it): with
// `probability` per timestep, the object is pushed (a force applied for a short time, not a
// teleport) and/or a robot's rest configuration is offset (it moves there physically).
struct DisturbanceFault {
  // Probability per timestep, [0, 1]; 0 (the default) turns it off.
  double probability = 0.0;
  // Largest push of the object, m, >= 0: the push aims at a seeded distance in [0, object_push]
  // in a seeded direction on the table; 0 pushes nothing. A held object is not pushed.
  double object_push = 0.0;
  // Index of the robot whose rest configuration is offset, or -1 for none (the file names it;
  // an empty name is none).
  int robot = -1;
  // Largest offset per joint of that robot's rest configuration from its posture's, rad, >= 0;
  // each joint's offset is seeded, uniform in [-joint_offset, joint_offset]. A robot holding the
  // object is not disturbed.
  double joint_offset = 0.0;
};

// Faults injected into episodes, all seeded (each from its own stream of the episode seed, so
// that turning one on does not change the draws of another) and off by default: with every
// fault off an episode is exactly what it was before faults existed.
struct FaultSettings {
  // A grip force drop during carries (MuJoCo only).
  GraspSlipFault grasp_slip;
  // Per observed hand or object value and observation given to the agents: the probability that
  // it reports a uniformly drawn other grid point instead, [0, 1] (a value observed as off the
  // grid stays so). Both backends; the episode record keeps the true observations.
  double observation_noise = 0.0;
  // Per observed hand or object value and observation given to the agents: the probability that
  // it is missing (core::kMissingObservation, a flat likelihood), [0, 1]. Both backends.
  double dropped_observations = 0.0;
  // Wall-time limit of the motion planner per path, s, >= 0; 0 keeps the skills' default
  // (sim::SkillOptions::plan_time_limit). MuJoCo only.
  double planner_time_limit = 0.0;
  // A push of the object or an offset of a robot's rest configuration between timesteps.
  DisturbanceFault disturbance;

  // True when some fault is on (a probability or the planner limit is not 0).
  bool any() const {
    return grasp_slip.probability > 0 || observation_noise > 0 || dropped_observations > 0 ||
           planner_time_limit > 0 || disturbance.probability > 0;
  }
};

// Which observer tells the agents where the objects are (the MuJoCo world; the symbolic world has
// no images and ignores it).
enum class ObserverKind {
  kGroundTruth,  // the object's true pose snapped to the nearest grid point (sim/observer.h)
  kCamera,       // the object found by its colour in rendered images (sim/camera_observer.h)
};

// One camera of the camera observer.
struct ObserverCamera {
  // Name of the camera in the assembled cell; distinct among the observer's cameras.
  std::string name;
  // False: a camera the cell already has (its "overhead" and "front", or one of the scene), at
  // its own pose and fovy. True (the file gives position and look_at): a camera added to the
  // cell under `name`, which must then be none of the cell's own.
  bool placed = false;
  // A placed camera's optical centre and the point it looks at, world frame, m (they differ);
  // the image's top is towards +z (sim::LookAtRotation).
  std::array<double, 3> position{0.0, 0.0, 1.0};
  std::array<double, 3> look_at{0.0, 0.0, 0.0};
  // A placed camera's vertical field of view, degrees, in (0, 180).
  double fovy = 45.0;
  // Image size, pixels, each in [16, 4096] and within the scene's offscreen buffer
  // (<visual><global offwidth/offheight>, 1280 x 960 in models/scene.xml). 320 x 240 sees every
  // resting object at every grid point as 640 x 480 does, but misses a cube COBOTTA holds that
  // 640 x 480 sees (docs/performance.md, "The camera observer"), so the default stays 640 x 480.
  int width = 640;
  int height = 480;
};

// The file's `observer` section: how the MuJoCo world observes the objects. Hands are always
// observed from the robots' joints. The default is the ground-truth observer.
struct ObserverSettings {
  ObserverKind kind = ObserverKind::kGroundTruth;
  // The camera observer's cameras; empty (the default) means the cell's "overhead" and "front"
  // cameras at 640 x 480, which see the whole table.
  std::vector<ObserverCamera> cameras;
  // Colour segmentation (sim::ColourSegmentation): the largest hue difference, degrees, in
  // (0, 180], of a pixel taken for an object's colour, and the fewest pixels, >= 1, of a blob
  // that counts as seeing it.
  double hue_tolerance = 12.0;
  int min_pixels = 6;
};

// MixSeed(seed, stream) returns the seed of random stream `stream` of a seed (common/seed.h,
// the project's one splitmix64 mixer). Every fault draws from its own stream of the episode seed
// (the kFaultStream* constants), so that one seed gives one result whatever the thread count and
// turning one fault on leaves the draws of the others alone; the MuJoCo world seeds its jitter
// and its skills' streams the same way.
using common::MixSeed;
inline constexpr std::uint64_t kFaultStreamObservationNoise = 0x6f62736e6f697365ULL;
inline constexpr std::uint64_t kFaultStreamDroppedObservations = 0x6f627364726f7073ULL;
inline constexpr std::uint64_t kFaultStreamGraspSlip = 0x6772617370736c70ULL;
inline constexpr std::uint64_t kFaultStreamDisturbance = 0x6469737475726262ULL;

}  // namespace ecaif::scenarios
