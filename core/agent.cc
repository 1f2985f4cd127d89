#include "core/agent.h"

#include "core/policies.h"

namespace ecaif::core {

Belief EmpiricalPrior(const GenerativeModel& model, const AgentBeliefs& beliefs) {
  if (!beliefs.qs || !beliefs.last_action) return model.D;
  return PredictStates(model, *beliefs.qs, *beliefs.last_action);
}

Decision Decide(const GenerativeModel& model, const AgentOptions& options,
                const AgentBeliefs& beliefs, const Observation& obs, Rng& rng) {
  ValidateObservation(model, obs);
  Decision decision;
  decision.prior = EmpiricalPrior(model, beliefs);
  decision.qs = InferStates(model, obs, decision.prior, options.inference);
  ChooseAction(model, options, rng, &decision);
  return decision;
}

void ChooseAction(const GenerativeModel& model, const AgentOptions& options, Rng& rng,
                  Decision* decision) {
  PlannerOptions planner = options.planner;
  planner.si.inference = options.inference;  // sophisticated inference infers as the agent does
  decision->policies = InferPolicies(model, decision->qs, planner);
  decision->action_probabilities =
      ActionProbabilities(decision->policies.action_marginals, options.alpha);
  decision->action = SelectAction(decision->policies.action_marginals, options.selection,
                                  options.alpha, rng, options.tie_tolerance);
  decision->joint_action = 0;
  const std::vector<int> num_controls = NumControls(model);
  for (std::size_t f = 0; f < num_controls.size(); ++f) {
    decision->joint_action = decision->joint_action * static_cast<std::size_t>(num_controls[f]) +
                             static_cast<std::size_t>(decision->action[f]);
  }
}

AgentBeliefs Remember(const Decision& decision, const Action& taken) {
  AgentBeliefs beliefs;
  beliefs.qs = decision.qs;
  beliefs.last_action = taken;
  return beliefs;
}

}  // namespace ecaif::core
