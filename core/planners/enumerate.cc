// The reference planner: pymdp's update_posterior_policies, one policy at a time.

#include "core/expected_free_energy.h"
#include "core/inference.h"
#include "core/learning.h"
#include "core/planner.h"
#include "core/planners/common.h"

namespace ecaif::core {
namespace {

// Returns `qs` with every factor cut by PruneToMass (`qs` itself when prune_mass is 0).
Belief Pruned(const Belief& qs, double prune_mass) {
  if (prune_mass == 0.0) return qs;
  Belief pruned(qs.size());
  for (std::size_t f = 0; f < qs.size(); ++f) {
    std::vector<std::pair<int, double>> entries;
    for (Eigen::Index s = 0; s < qs[f].size(); ++s) {
      if (qs[f][s] != 0.0) entries.emplace_back(static_cast<int>(s), qs[f][s]);
    }
    pruned[f] = Eigen::VectorXd::Zero(qs[f].size());
    for (const auto& [s, q] : PruneToMass(std::move(entries), prune_mass)) pruned[f][s] = q;
  }
  return pruned;
}

}  // namespace

PolicyPosterior InferPoliciesEnumerate(const GenerativeModel& model, const Belief& qs,
                                       const PlannerOptions& options) {
  const std::vector<int> num_controls = NumControls(model);
  PolicyPosterior posterior;
  posterior.policies = ConstructPolicies(num_controls, options.policy_len);
  posterior.num_policies = posterior.policies.size();
  const auto n = static_cast<Eigen::Index>(posterior.num_policies);
  posterior.G = Eigen::VectorXd::Zero(n);
  posterior.utility = Eigen::VectorXd::Zero(n);
  posterior.info_gain = Eigen::VectorXd::Zero(n);
  const std::vector<Eigen::VectorXd> log_preferences = LogPreferences(model);
  // the parameter information gain (pymdp use_param_info_gain), when the model has pA or pB
  const bool use_param = options.use_param_info_gain && (!model.pA.empty() || !model.pB.empty());
  const ParameterWeights weights = use_param ? MakeParameterWeights(model) : ParameterWeights{};
  if (use_param) posterior.param_info_gain = Eigen::VectorXd::Zero(n);

  Action step(num_controls.size());
  for (Eigen::Index p = 0; p < n; ++p) {
    const Policy& policy = posterior.policies[static_cast<std::size_t>(p)];
    // roll the belief forward through the policy, scoring every future step
    Belief predicted = Pruned(qs, options.prune_mass);
    double utility = 0.0;
    double info_gain = 0.0;
    double param_info_gain = 0.0;
    for (int t = 0; t < policy.horizon; ++t) {
      for (int f = 0; f < policy.num_factors; ++f)
        step[static_cast<std::size_t>(f)] = policy.at(t, f);
      Belief next = Pruned(PredictStates(model, predicted, step), options.prune_mass);
      if (options.use_utility) {
        utility += ExpectedUtility(PredictObservations(model, next), log_preferences);
      }
      if (options.use_states_info_gain) info_gain += StatesInfoGain(model, next);
      if (use_param) {
        param_info_gain +=
            ParamInfoGain(weights, PredictObservations(model, next), predicted, next, step);
      }
      predicted = std::move(next);
      ++posterior.nodes_evaluated;
    }
    posterior.utility[p] = utility;
    posterior.info_gain[p] = info_gain;
    posterior.G[p] = utility + info_gain;
    if (use_param) {
      posterior.param_info_gain[p] = param_info_gain;
      posterior.G[p] += param_info_gain;
    }
  }
  planners::FinishFromPolicies(model, options, posterior);
  return posterior;
}

}  // namespace ecaif::core
