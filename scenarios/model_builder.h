#pragma once

// The generative models of a scenario case (no MuJoCo):
//  - EC-AIF (paper Eq. 1-3): the Markov blanket drawn around the environment. One hidden-state
//    factor, the joint `where` of every `what` (each robot's hand over all grid points, each
//    object over all grid points, plus the posture of every robot that can take more than one
//    posture during the case (a robot whose posture cannot change during the case, because it has
//    one posture or no event changes it, adds no component: its posture is a constant folded into
//    B's keep-outs); one modality per component, observing it through an identity A; one control
//    factor with Move(r, w) for w in reach(r) in grid order, then Stop(r), for each robot in order.
//    B follows the rules 1-5 of docs/semantics.md (scenarios/rules.h). For the paper's cell this is
//    the 3375-state, 3-modality, 20-control model of the world_ecaif_* fixtures.
//  - Agent-centric (the baseline): the blanket drawn around one robot r. One factor, r's hand
//    over reach(r) times each object over reach(r) plus one "outside" value (last); one
//    modality per component; controls Move(r, w) for w in reach(r), then Stop(r). The other robots
//    do not exist in it (rule 2 is absent). For UR5e this is the 132-state model of the
//    world_baseline_* fixtures.
// In both, the flat joint index is C order over the components, the first slowest: for the
// paper's EC-AIF model s = u * 225 + c * 15 + o (UR5e hand u, COBOTTA hand c, object o), and
// in S2c, where COBOTTA can take two postures, s = (u * 225 + c * 15 + o) * 2 + p.

#include <string>
#include <vector>

#include "core/agent.h"
#include "core/generative_model.h"
#include "scenarios/rules.h"
#include "scenarios/scenario.h"
#include "scenarios/world.h"

namespace ecaif::scenarios {

// The agents a batch can run: which Markov blanket a controller's model draws, or the
// optimal reference, which has no model.
enum class AgentKind {
  kEcaif,               // environment-centric (paper Eq. 1-3)
  kBaseline,            // agent-centric ("normal AIF"), on the scenario's baseline_schedule
  kBaselineEveryRobot,  // agent-centric, every robot acting each timestep (every_robot)
  kOptimal,             // the shortest plan over the rules (scenarios/optimal_agent.h)
};

// Every agent kind, in the order batches run them.
inline constexpr AgentKind kAllAgentKinds[] = {AgentKind::kEcaif, AgentKind::kBaseline,
                                               AgentKind::kBaselineEveryRobot, AgentKind::kOptimal};

// Returns "ecaif", "aif", "aif_every_robot" or "optimal" (the agent column of the CSV files).
const char* AgentKindName(AgentKind kind);

// Parses a name of AgentKindName; throws std::invalid_argument, listing the names, otherwise.
AgentKind ParseAgentKind(const std::string& name);

// True for the agents whose controllers carry agent-centric models (both baseline kinds).
bool IsBaseline(AgentKind kind);

// One component of a model's joint hidden state, observed by the modality of the same index.
struct StateComponent {
  // A robot's hand `where`, an object's `where`, or a robot's posture.
  enum class What { kHand, kObject, kPosture };
  What what = What::kHand;
  // Robot index (kHand, kPosture) or object index (kObject).
  int index = 0;
  // values[k]: what state value k means: a grid index for kHand and kObject (kNoPoint for the
  // agent-centric model's "outside", always last), a posture index for kPosture.
  std::vector<int> values;
};

// A controller's generative model and how it maps to the world.
struct ControllerModel {
  // The blanket this model draws.
  AgentKind kind = AgentKind::kEcaif;
  // Robot index of the controller that owns this copy of the model.
  int controller = 0;
  // One hidden-state factor (num_states[0] = product of the components' sizes), one modality
  // per component, one control factor; E empty (uniform).
  core::GenerativeModel model;
  // The joint state's components, slowest-varying first; modality m observes component m.
  std::vector<StateComponent> components;
  // controls[u]: the robot action of control u of factor 0.
  std::vector<RobotAction> controls;
  // object_modalities[i]: index of the modality of object i's `where`, which carries its
  // preference (one entry per object).
  std::vector<int> object_modalities;
};

// Returns the posture indices robot `robot` can be in during case `c` (its initial posture and
// those of set_posture events for it), sorted and distinct. The EC-AIF model has a posture
// component for the robot exactly when there are two or more.
std::vector<int> CasePostures(const Case& c, int robot);

// Builds the EC-AIF model of case `c` for controller `controller` (every controller gets an
// identical copy; the index is recorded). B follows the rules; with agent.b_noise = b > 0 every
// move that would change the state keeps it instead with probability b (and does what the rules
// say with 1 - b). A is the identity, or with agent.a_noise = e > 0 puts
// 1 - e on the true value and e / (n - 1) on each other value of an n-valued modality; with
// agent.observation_matrix (a fitted observation model, scenarios/observation_model.h) every
// object modality's A is that model's instead (docs/scenarios.md, "Observation models"). C is
// agent.c_value on each object's target in that object's modality, 0 elsewhere (and flat for
// an object without a target). D is uniform.
// Throws std::invalid_argument when `controller` is out of range or the joint state would
// exceed 10 million states.
ControllerModel BuildEcaifModel(const Scenario& scenario, const Case& c, int controller);

// Builds the agent-centric model of robot `robot` for case `c`: states and controls as described
// at the top of this file, B from rules 1, 3, 4, 5 with no other robot, identity (or noisy) A,
// or the fitted object A of agent.observation_matrix (a report of a point outside the reach at
// "outside", the state "outside" the mean of the rows of the points outside the reach),
// C = agent.c_value on each object's target when it lies in reach(robot), flat (all 0) for that
// object otherwise,
// D uniform. Throws std::invalid_argument when `robot` is out of range.
ControllerModel BuildBaselineModel(const Scenario& scenario, const Case& c, int robot);

// Builds the model of `kind` (EC-AIF or either baseline) for `controller`. Throws
// std::invalid_argument for kOptimal, which has no model.
ControllerModel BuildControllerModel(const Scenario& scenario, const Case& c, AgentKind kind,
                                     int controller);

// Rewrites the preference of `model` for new targets (one entry per object, kNoTarget where
// none; a set_target event), with the same rule as the builders (an agent-centric model's C
// for an object turns flat when its target leaves the robot's reach). Throws
// std::invalid_argument when `targets` has not one entry per object.
void SetTargets(const Scenario& scenario, const std::vector<int>& targets, ControllerModel* model);

// Returns the model's observation of `obs`: per modality the index of the observed value; the
// agent-centric object modality maps a point outside reach to "outside"; a `what` observed as
// none, or a value the modality cannot represent, is core::kMissingObservation.
core::Observation ToModelObservation(const ControllerModel& model, const WorldObservation& obs);

// Returns the flat joint state index of `state` in `model`, or -1 when some component's value is
// not representable. Used by tests and by the symbolic world cross-checks.
long JointIndex(const ControllerModel& model, const DiscreteState& state);

// Returns the planning horizon of case `c`: agent.policy_len (the classic planners) or
// agent.si_horizon (the SI planners) as the file gives it; with `auto`, the number of moves of
// the case's shortest plan under the rules (ShortestPlan, scenarios/optimal_agent.h, from the
// case's initial state, for its targets and for those its events set, with the postures the
// events have set by then: the longest), at least the given value (the default: 4, or 3 for SI)
// and at most agent.auto_horizon_max. The plan is of the scenario the models are told (its
// `unmodelled` facts left out). A case that no plan solves keeps the given value. Throws
// ScenarioError naming the case when its shortest plan is longer than auto_horizon_max.
int PlanningHorizon(const Scenario& scenario, const Case& c);

// Returns the core agent options of the scenario's agent settings (the planner, selection and
// learning rates; a learning agent's trial starts from D, core::TrialStart::kFromD).
// The horizon is the file's policy_len and si_horizon; `MakeAgentOptions(settings, h)` puts
// horizon h (PlanningHorizon) in place of the one the planner uses.
core::AgentOptions MakeAgentOptions(const AgentSettings& settings);
core::AgentOptions MakeAgentOptions(const AgentSettings& settings, int horizon);
// MakeAgentOptions of scenario.agent with the planners' cut that PlannerPruneMass resolves (the
// overloads above take agent.prune_mass as it is: 0 under auto). What the agents of a run use.
core::AgentOptions MakeAgentOptions(const Scenario& scenario);
core::AgentOptions MakeAgentOptions(const Scenario& scenario, int horizon);

// Gives `model` the prior concentrations of what `settings` learns (pymdp
// utils.dirichlet_like): pA = pA_scale * A with learn_A, pB = pB_scale * B with learn_B, pD =
// pD_scale * D with learn_D, each on its array's pattern; the others stay as they are.
void AddConcentrations(const AgentSettings& settings, core::GenerativeModel* model);

}  // namespace ecaif::scenarios
