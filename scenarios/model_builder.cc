#include "scenarios/model_builder.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

#include "core/check.h"
#include "core/component_layout.h"
#include "scenarios/model_transitions.h"

namespace ecaif::scenarios {
namespace {

constexpr long kMaxJointStates = 10'000'000;

std::vector<int> AllPoints(const Grid& grid) {
  std::vector<int> points(grid.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = static_cast<int>(i);
  return points;
}

std::string ComponentName(const Scenario& s, const StateComponent& c) {
  switch (c.what) {
    case StateComponent::What::kHand:
      return "hand(" + s.robots[c.index].name + ")";
    case StateComponent::What::kObject:
      return s.objects[c.index].name;
    case StateComponent::What::kPosture:
      return "posture(" + s.robots[c.index].name + ")";
  }
  return "";
}

// the size of each component, slowest first
std::vector<int> Sizes(const std::vector<StateComponent>& components) {
  std::vector<int> sizes;
  sizes.reserve(components.size());
  for (const StateComponent& c : components) sizes.push_back(static_cast<int>(c.values.size()));
  return sizes;
}

// the world state a joint index stands for; absent robots keep kNoPoint, postures not in the
// state keep the case's
DiscreteState Decode(const Scenario& s, const Case& c, const std::vector<StateComponent>& comps,
                     long flat) {
  DiscreteState state;
  state.hands.assign(s.robots.size(), kNoPoint);
  state.objects.assign(s.objects.size(), kNoPoint);
  state.postures = c.postures;
  for (int m = static_cast<int>(comps.size()) - 1; m >= 0; --m) {
    const StateComponent& comp = comps[m];
    const long n = static_cast<long>(comp.values.size());
    const int value = comp.values[static_cast<std::size_t>(flat % n)];
    flat /= n;
    switch (comp.what) {
      case StateComponent::What::kHand:
        state.hands[comp.index] = value;
        break;
      case StateComponent::What::kObject:
        state.objects[comp.index] = value;
        break;
      case StateComponent::What::kPosture:
        state.postures[comp.index] = value;
        break;
    }
  }
  return state;
}

// the value of a component in a state
int ValueOf(const StateComponent& comp, const DiscreteState& state) {
  switch (comp.what) {
    case StateComponent::What::kHand:
      return state.hands[comp.index];
    case StateComponent::What::kObject:
      return state.objects[comp.index];
    case StateComponent::What::kPosture:
      return state.postures[comp.index];
  }
  return kNoPoint;
}

// index of `value` among the component's values, or -1
int IndexOf(const StateComponent& comp, int value) {
  const auto it = std::find(comp.values.begin(), comp.values.end(), value);
  return it == comp.values.end() ? -1 : static_cast<int>(it - comp.values.begin());
}

// C: c_value on each object's target in that object's modality, 0 elsewhere
void SetPreference(const Scenario& s, const std::vector<int>& targets, ControllerModel* cm) {
  for (Eigen::VectorXd& c : cm->model.C) c.setZero();
  for (std::size_t o = 0; o < targets.size(); ++o) {
    const int modality = cm->object_modalities[o];
    const int k = IndexOf(cm->components[static_cast<std::size_t>(modality)], targets[o]);
    // no target, or one the modality cannot represent (outside the baseline's reach): flat
    if (k >= 0 && targets[o] != kNoTarget) cm->model.C[modality](k) = s.agent.c_value;
  }
}

// The column of a fitted observation model's A (AgentSettings::observation_matrix, rows of
// P(reported point | true point)) for the value `value` of object component `comp`: the true
// point's row, each reported point q at the component's value for q (q's off-centre value when
// `value` is off-centre and the component has it: the model says where, the centre flag is
// observed as the identity A would), a point the component has no value for at its "outside"
// (kNoPoint) when it has one. The baseline's "outside" value takes the mean of the rows of the
// points the component has no value for. Sums to 1 when every reported point has a value.
std::vector<double> FittedObjectColumn(const std::vector<std::vector<double>>& matrix,
                                       const StateComponent& comp, int value) {
  const int points = static_cast<int>(matrix.size());
  std::vector<double> row(static_cast<std::size_t>(points), 0.0);
  if (value == kNoPoint) {
    int outside = 0;
    for (int p = 0; p < points; ++p) {
      if (IndexOf(comp, p) >= 0) continue;
      ++outside;
      for (int q = 0; q < points; ++q) row[q] += matrix[p][q];
    }
    for (double& x : row) x /= std::max(outside, 1);
  } else {
    row = matrix[static_cast<std::size_t>(PointOf(value))];
  }
  std::vector<double> column(comp.values.size(), 0.0);
  for (int q = 0; q < points; ++q) {
    int k = IsOffCentre(value) ? IndexOf(comp, OffCentre(q)) : -1;
    if (k < 0) k = IndexOf(comp, q);
    if (k < 0) k = IndexOf(comp, kNoPoint);
    if (k >= 0) column[static_cast<std::size_t>(k)] += row[q];
  }
  return column;
}

// the number of joint states of components of `sizes`; throws when it exceeds kMaxJointStates
long JointSize(const std::vector<int>& sizes) {
  long n = 1;
  for (int size : sizes) {
    n *= size;
    if (n > kMaxJointStates) {
      throw std::invalid_argument("BuildModel: the joint state has more than " +
                                  std::to_string(kMaxJointStates) + " states");
    }
  }
  return n;
}

// the state each of the `n` joint indices stands for (Decode)
std::vector<DiscreteState> JointStates(const Scenario& s, const Case& c,
                                       const std::vector<StateComponent>& components, long n) {
  std::vector<DiscreteState> states;
  states.reserve(static_cast<std::size_t>(n));
  for (long flat = 0; flat < n; ++flat) states.push_back(Decode(s, c, components, flat));
  return states;
}

// the A of object component `comp` from a fitted observation model's `matrix`
// (FittedObjectColumn, one column per value of the component): num_obs x states.size()
core::SparseMatrix FittedObjectA(const std::vector<std::vector<double>>& matrix,
                                 const StateComponent& comp,
                                 const std::vector<DiscreteState>& states, int num_obs) {
  const long n = static_cast<long>(states.size());
  std::vector<Eigen::Triplet<double>> triplets;
  std::map<int, std::vector<double>> columns;  // one per value of the component
  for (long flat = 0; flat < n; ++flat) {
    const int value = ValueOf(comp, states[flat]);
    auto it = columns.find(value);
    if (it == columns.end())
      it = columns.emplace(value, FittedObjectColumn(matrix, comp, value)).first;
    for (int o = 0; o < num_obs; ++o) {
      if (it->second[o] > 0.0) triplets.emplace_back(o, flat, it->second[o]);
    }
  }
  core::SparseMatrix A(num_obs, n);
  A.setFromTriplets(triplets.begin(), triplets.end());
  return A;
}

// the A of component `comp`: the identity, or with `noise` > 0 (and more than one value) 1 -
// noise on the true value and noise / (num_obs - 1) on each other: num_obs x states.size()
core::SparseMatrix IdentityA(const StateComponent& comp, const std::vector<DiscreteState>& states,
                             int num_obs, double noise) {
  const long n = static_cast<long>(states.size());
  std::vector<Eigen::Triplet<double>> triplets;
  for (long flat = 0; flat < n; ++flat) {
    const int k = IndexOf(comp, ValueOf(comp, states[flat]));
    ECAIF_DEMAND(k >= 0);
    if (noise == 0.0 || num_obs == 1) {
      triplets.emplace_back(k, flat, 1.0);
      continue;
    }
    for (int o = 0; o < num_obs; ++o) {
      triplets.emplace_back(o, flat, o == k ? 1.0 - noise : noise / (num_obs - 1));
    }
  }
  core::SparseMatrix A(num_obs, n);
  A.setFromTriplets(triplets.begin(), triplets.end());
  return A;
}

// fills A, B, C, D and the names from the components and controls
void Assemble(const Scenario& s, const Case& c, ControllerModel* cm) {
  core::GenerativeModel& model = cm->model;
  const std::vector<int> sizes = Sizes(cm->components);
  const long n = JointSize(sizes);
  model.num_states = {static_cast<int>(n)};
  model.num_obs = sizes;
  model.factor_names = {"joint"};
  const std::vector<DiscreteState> states = JointStates(s, c, cm->components, n);

  // A: identity per modality, with optional noise (eq. 1: one modality per what), or a fitted
  // observation model's for the objects (FittedObjectColumn)
  model.A.clear();
  for (std::size_t m = 0; m < cm->components.size(); ++m) {
    const StateComponent& comp = cm->components[m];
    const bool fitted =
        comp.what == StateComponent::What::kObject && !s.agent.observation_matrix.empty();
    model.A.push_back(fitted ? FittedObjectA(s.agent.observation_matrix, comp, states, sizes[m])
                             : IdentityA(comp, states, sizes[m], s.agent.a_noise));
    model.modality_names.push_back(ComponentName(s, comp));
  }
  model.layout = core::MakeComponentLayout(model, sizes);

  // B: rules 1-5 per control (eq. 3: Move/Stop per controller), each move failing with
  // agent.b_noise
  model.B.assign(1, {});
  model.control_names.assign(1, {});
  for (const RobotAction& action : cm->controls) {
    model.B[0].push_back(internal::TransitionB(s, *cm, states, action));
    model.control_names[0].push_back(ActionName(s, action));
  }

  // C: the target preference; D: uniform; E: uniform (empty)
  model.C.clear();
  for (int size : sizes) model.C.push_back(Eigen::VectorXd::Zero(size));
  SetPreference(s, c.targets, cm);
  model.D = {Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n))};
  model.E.resize(0);
}

void CheckRobot(const Scenario& s, int robot, const char* who) {
  if (robot < 0 || robot >= static_cast<int>(s.robots.size())) {
    throw std::invalid_argument(std::string(who) + ": expected a robot index in [0, " +
                                std::to_string(s.robots.size()) + "), found " +
                                std::to_string(robot));
  }
}

}  // namespace

std::vector<int> CasePostures(const Case& c, int robot) {
  std::vector<int> postures = {c.postures[static_cast<std::size_t>(robot)]};
  for (const Event& e : c.events) {
    if (e.kind == EventKind::kSetPosture && e.robot == robot) postures.push_back(e.posture);
  }
  std::sort(postures.begin(), postures.end());
  postures.erase(std::unique(postures.begin(), postures.end()), postures.end());
  return postures;
}

namespace {

// the values of an object component: `points` (grid indices, maybe kNoPoint), then with
// displaced-object values (ModelsDisplacedObjects) an off-centre value per grid point among them
std::vector<int> ObjectValues(const Scenario& s, std::vector<int> points) {
  if (!ModelsDisplacedObjects(s)) return points;
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (points[i] != kNoPoint) points.push_back(OffCentre(points[i]));
  }
  return points;
}

}  // namespace

ControllerModel BuildEcaifModel(const Scenario& s, const Case& c, int controller) {
  CheckRobot(s, controller, "BuildEcaifModel");
  ControllerModel cm;
  cm.kind = AgentKind::kEcaif;
  cm.controller = controller;
  // eq. 2: every combination of the wheres of all whats (and the observable postures)
  const std::vector<int> all = AllPoints(s.grid);
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    cm.components.push_back({StateComponent::What::kHand, static_cast<int>(r), all});
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    cm.object_modalities.push_back(static_cast<int>(cm.components.size()));
    cm.components.push_back(
        {StateComponent::What::kObject, static_cast<int>(i), ObjectValues(s, all)});
  }
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    // a posture the case never changes adds nothing (it is folded into B's keep-outs)
    const std::vector<int> postures = CasePostures(c, static_cast<int>(r));
    if (postures.size() < 2) continue;
    cm.components.push_back({StateComponent::What::kPosture, static_cast<int>(r), postures});
  }
  // eq. 3: Move(r, w) for w in reach(r), then Stop(r), robot by robot
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    for (int w : s.robots[r].reach) cm.controls.push_back({static_cast<int>(r), w});
    cm.controls.push_back({static_cast<int>(r), -1});
  }
  Assemble(s, c, &cm);
  return cm;
}

ControllerModel BuildBaselineModel(const Scenario& s, const Case& c, int robot) {
  CheckRobot(s, robot, "BuildBaselineModel");
  ControllerModel cm;
  cm.kind = AgentKind::kBaseline;
  cm.controller = robot;
  const std::vector<int>& reach = s.robots[robot].reach;
  // its own hand, fully known, over its reach; each object over its reach plus "outside"
  cm.components.push_back({StateComponent::What::kHand, robot, reach});
  std::vector<int> object_values = reach;
  object_values.push_back(kNoPoint);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    cm.object_modalities.push_back(static_cast<int>(cm.components.size()));
    cm.components.push_back(
        {StateComponent::What::kObject, static_cast<int>(i), ObjectValues(s, object_values)});
  }
  for (int w : reach) cm.controls.push_back({robot, w});
  cm.controls.push_back({robot, -1});
  Assemble(s, c, &cm);
  return cm;
}

ControllerModel BuildControllerModel(const Scenario& s, const Case& c, AgentKind kind,
                                     int controller) {
  if (kind == AgentKind::kOptimal) {
    throw std::invalid_argument("BuildControllerModel: the optimal agent has no model");
  }
  if (kind == AgentKind::kEcaif) return BuildEcaifModel(s, c, controller);
  ControllerModel cm = BuildBaselineModel(s, c, controller);
  cm.kind = kind;
  return cm;
}

void SetTargets(const Scenario& s, const std::vector<int>& targets, ControllerModel* model) {
  if (targets.size() != model->object_modalities.size()) {
    throw std::invalid_argument("SetTargets: expected one target per object (" +
                                std::to_string(model->object_modalities.size()) + "), found " +
                                std::to_string(targets.size()));
  }
  SetPreference(s, targets, model);
}

core::Observation ToModelObservation(const ControllerModel& cm, const WorldObservation& obs) {
  core::Observation out;
  for (const StateComponent& comp : cm.components) {
    std::optional<int> value;
    switch (comp.what) {
      case StateComponent::What::kHand:
        value = obs.hands[comp.index];
        break;
      case StateComponent::What::kObject:
        value = obs.objects[comp.index];
        // a displaced object, where the model has the values for it
        if (value && obs.off_centre(static_cast<std::size_t>(comp.index)) &&
            IndexOf(comp, OffCentre(*value)) >= 0) {
          value = OffCentre(*value);
        }
        break;
      case StateComponent::What::kPosture:
        value = obs.postures[comp.index];
        break;
    }
    int k = value ? IndexOf(comp, *value) : -1;
    // (a displaced object at a point outside the agent-centric model is outside as well)
    // a point the agent-centric model does not represent is its "outside"
    if (value && k < 0 && comp.what == StateComponent::What::kObject) k = IndexOf(comp, kNoPoint);
    out.push_back(k >= 0 ? k : core::kMissingObservation);
  }
  return out;
}

long JointIndex(const ControllerModel& cm, const DiscreteState& state) {
  long flat = 0;
  for (const StateComponent& comp : cm.components) {
    const int k = IndexOf(comp, ValueOf(comp, state));
    if (k < 0) return -1;
    flat = flat * static_cast<long>(comp.values.size()) + k;
  }
  return flat;
}

}  // namespace ecaif::scenarios
