// The parts of scenarios/model_builder.h about the agents rather than the arrays of a model:
// the agent kinds by name, the planning horizon of a case (PlanningHorizon), the core options of
// the agent settings (MakeAgentOptions) and the prior concentrations of what they learn
// (AddConcentrations). Split from model_builder.cc, which builds the models.

#include "scenarios/model_builder.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/optimal_agent.h"

namespace ecaif::scenarios {

const char* AgentKindName(AgentKind kind) {
  switch (kind) {
    case AgentKind::kEcaif:
      return "ecaif";
    case AgentKind::kBaseline:
      return "aif";
    case AgentKind::kBaselineEveryRobot:
      return "aif_every_robot";
    case AgentKind::kOptimal:
      return "optimal";
  }
  return "unknown";
}

AgentKind ParseAgentKind(const std::string& name) {
  std::string names;
  for (AgentKind kind : kAllAgentKinds) {
    if (name == AgentKindName(kind)) return kind;
    names += (names.empty() ? "" : ", ") + std::string(AgentKindName(kind));
  }
  throw std::invalid_argument("expected agent kind " + names + ", found '" + name + "'");
}

bool IsBaseline(AgentKind kind) {
  return kind == AgentKind::kBaseline || kind == AgentKind::kBaselineEveryRobot;
}

namespace {

bool PlansBySi(const AgentSettings& settings) {
  return settings.planner == core::PlannerKind::kSophisticated ||
         settings.planner == core::PlannerKind::kSophisticatedPymdp;
}

}  // namespace

int PlanningHorizon(const Scenario& scenario, const Case& c) {
  const AgentSettings& a = scenario.agent;
  const bool si = PlansBySi(a);
  const int given = si ? a.si_horizon : a.policy_len;
  if (!(si ? a.si_horizon_auto : a.policy_len_auto)) return given;
  // the targets and postures of the case as its events change them, from its initial state
  DiscreteState state = InitialState(scenario, c);
  std::vector<int> targets = c.targets;
  std::size_t needed = 0;
  const auto plan_now = [&] {
    const std::optional<std::vector<RobotAction>> plan = ShortestPlan(scenario, state, targets);
    if (plan) needed = std::max(needed, plan->size());
  };
  plan_now();
  for (const Event& e : c.events) {
    if (e.kind == EventKind::kSetTarget) targets[static_cast<std::size_t>(e.object)] = e.point;
    if (e.kind == EventKind::kSetPosture)
      state.postures[static_cast<std::size_t>(e.robot)] = e.posture;
    plan_now();
  }
  if (needed > static_cast<std::size_t>(a.auto_horizon_max)) {
    throw ScenarioError("case " + c.name + ": its shortest plan has " + std::to_string(needed) +
                        " moves, more than agent.auto_horizon_max " +
                        std::to_string(a.auto_horizon_max) +
                        ": an automatic horizon cannot reach its target (raise the bound)");
  }
  return std::max(given, static_cast<int>(needed));
}

core::AgentOptions MakeAgentOptions(const AgentSettings& settings, int horizon) {
  core::AgentOptions options = MakeAgentOptions(settings);
  if (PlansBySi(settings)) {
    options.planner.si.horizon = horizon;
  } else {
    options.planner.policy_len = horizon;
  }
  return options;
}

core::AgentOptions MakeAgentOptions(const AgentSettings& settings) {
  core::AgentOptions options;
  options.planner.policy_len = settings.policy_len;
  options.planner.gamma = settings.gamma;
  options.planner.use_utility = settings.use_utility;
  options.planner.use_states_info_gain = settings.use_states_info_gain;
  options.planner.prune_mass = settings.prune_mass;
  options.planner.kind = settings.planner;
  options.planner.si.horizon = settings.si_horizon;
  options.planner.si.window = settings.si_window;
  options.planner.si.policy_prune_threshold = settings.si_policy_prune_threshold;
  options.planner.si.state_prune_threshold = settings.si_state_prune_threshold;
  options.planner.si.prune_penalty = settings.si_prune_penalty;
  options.selection = settings.selection;
  options.alpha = settings.alpha;
  // learning: every modality and factor of the one joint factor; a trial starts from D
  options.planner.use_param_info_gain = settings.use_param_info_gain;
  options.learning.lr_pA = settings.lr_pA;
  options.learning.lr_pB = settings.lr_pB;
  options.learning.lr_pD = settings.lr_pD;
  options.learning.trial_start = core::TrialStart::kFromD;
  return options;
}

void AddConcentrations(const AgentSettings& settings, core::GenerativeModel* model) {
  if (settings.learn_A) {
    model->pA.clear();
    for (const core::SparseMatrix& A : model->A) {
      model->pA.push_back(core::MakeOnPattern(A, settings.pA_scale * A));
    }
  }
  if (settings.learn_B) {
    model->pB.assign(model->B.size(), {});
    for (std::size_t f = 0; f < model->B.size(); ++f) {
      for (const core::SparseMatrix& B : model->B[f]) {
        model->pB[f].push_back(core::MakeOnPattern(B, settings.pB_scale * B));
      }
    }
  }
  if (settings.learn_D) {
    model->pD.clear();
    for (const Eigen::VectorXd& D : model->D) model->pD.push_back(settings.pD_scale * D);
  }
}

core::AgentOptions MakeAgentOptions(const Scenario& scenario) {
  core::AgentOptions options = MakeAgentOptions(scenario.agent);
  options.planner.prune_mass = PlannerPruneMass(scenario);
  return options;
}

core::AgentOptions MakeAgentOptions(const Scenario& scenario, int horizon) {
  core::AgentOptions options = MakeAgentOptions(scenario.agent, horizon);
  options.planner.prune_mass = PlannerPruneMass(scenario);
  return options;
}

}  // namespace ecaif::scenarios
