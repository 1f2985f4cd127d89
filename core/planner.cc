#include "core/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/maths.h"
#include "core/planners/common.h"
#include "core/sophisticated.h"

namespace ecaif::core {

std::string PlannerName(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kEnumerate:
      return "enumerate";
    case PlannerKind::kTree:
      return "tree";
    case PlannerKind::kSophisticatedPymdp:
      return "si_pymdp";
    case PlannerKind::kSophisticated:
      return "si";
  }
  return "tree";
}

PlannerKind ParsePlannerKind(const std::string& name) {
  if (name == "enumerate") return PlannerKind::kEnumerate;
  if (name == "tree") return PlannerKind::kTree;
  if (name == "si_pymdp") return PlannerKind::kSophisticatedPymdp;
  if (name == "si") return PlannerKind::kSophisticated;
  throw std::invalid_argument("planner is '" + name +
                              "', expected 'enumerate', 'tree', 'si_pymdp' or 'si'");
}

bool IsSophisticated(PlannerKind kind) {
  return kind == PlannerKind::kSophisticatedPymdp || kind == PlannerKind::kSophisticated;
}

PolicyPosterior InferPolicies(const GenerativeModel& model, const Belief& qs,
                              const PlannerOptions& options) {
  if (options.policy_len < 1) {
    throw std::invalid_argument("policy_len is " + std::to_string(options.policy_len) +
                                ", expected >= 1");
  }
  if (IsSophisticated(options.kind)) return InferPoliciesSophisticated(model, qs, options);
  if (!options.si.inductive.empty()) {
    const std::string kind = PlannerName(options.kind);
    throw std::invalid_argument("inductive planning needs a planner si_pymdp or si, not " + kind);
  }
  if (!(options.prune_mass >= 0.0 && options.prune_mass < 1.0)) {
    throw std::invalid_argument("prune_mass is " + std::to_string(options.prune_mass) +
                                ", expected a value in [0, 1)");
  }
  if (options.prune_mass > 0.0 && CutLeavesDense(qs, options.prune_mass)) {
    // the cut would save nothing: plan exactly (the tree's dense walk takes such beliefs)
    PlannerOptions exact = options;
    exact.prune_mass = 0.0;
    return InferPolicies(model, qs, exact);
  }
  PolicyPosterior posterior = options.kind == PlannerKind::kEnumerate
                                  ? InferPoliciesEnumerate(model, qs, options)
                                  : InferPoliciesTree(model, qs, options);
  posterior.cut = options.prune_mass > 0.0;
  return posterior;
}

double AutoPruneMass(PlannerKind kind) {
  return kind == PlannerKind::kSophisticated ? kSearchTailMass : 0.0;
}

bool CutLeavesDense(const Belief& qs, double prune_mass) {
  if (qs.size() != 1 || qs[0].size() == 0) return false;
  std::vector<std::pair<int, double>> entries;
  for (Eigen::Index s = 0; s < qs[0].size(); ++s) {
    if (qs[0][s] != 0.0) entries.emplace_back(static_cast<int>(s), qs[0][s]);
  }
  return PruneToMass(std::move(entries), prune_mass).size() * 8 >=
         static_cast<std::size_t>(qs[0].size());
}

std::vector<std::pair<int, double>> PruneToMass(std::vector<std::pair<int, double>> entries,
                                                double prune_mass) {
  if (prune_mass == 0.0 || entries.size() <= 1) return entries;
  double total = 0.0;
  for (const auto& entry : entries) total += entry.second;
  const auto larger = [](const auto& x, const auto& y) {
    return x.second != y.second ? x.second > y.second : x.first < y.first;
  };
  // the kept entries: the shortest prefix, in `larger` order, reaching 1 - prune_mass of total
  std::vector<std::pair<int, double>> order = entries;
  const auto [count, kept] =
      planners::ShortestPrefixReaching(order, (1.0 - prune_mass) * total, larger,
                                       [](const std::pair<int, double>& e) { return e.second; });
  if (count == order.size()) return entries;
  order.resize(count);
  std::sort(order.begin(), order.end());
  const double scale = total / kept;
  for (auto& entry : order) entry.second *= scale;
  return order;
}

namespace planners {

Eigen::VectorXd LogPolicyPrior(const GenerativeModel& model, std::size_t num_policies) {
  if (model.E.size() == 0) {
    return Eigen::VectorXd::Constant(
        static_cast<Eigen::Index>(num_policies),
        std::log(1.0 / static_cast<double>(num_policies) + kLogEpsilon));
  }
  if (static_cast<std::size_t>(model.E.size()) != num_policies) {
    throw std::invalid_argument("E has " + std::to_string(model.E.size()) + " entries, expected " +
                                std::to_string(num_policies) + " (one per policy)");
  }
  return LogStable(model.E);
}

std::vector<Eigen::VectorXd> MarginalsFromFirstActions(const std::vector<int>& num_controls,
                                                       const Eigen::VectorXd& first_action_log_q) {
  std::vector<Eigen::VectorXd> marginals;
  marginals.reserve(num_controls.size());
  for (int n : num_controls) marginals.push_back(Eigen::VectorXd::Zero(n));
  for (Eigen::Index a = 0; a < first_action_log_q.size(); ++a) {
    const double q = std::exp(first_action_log_q[a]);
    const std::vector<int> action = JointAction(num_controls, static_cast<std::size_t>(a));
    for (std::size_t f = 0; f < num_controls.size(); ++f) marginals[f][action[f]] += q;
  }
  for (auto& m : marginals) m /= m.sum();
  return marginals;
}

void FinishFromPolicies(const GenerativeModel& model, const PlannerOptions& options,
                        PolicyPosterior& posterior) {
  const std::vector<int> num_controls = NumControls(model);
  const auto num_policies = static_cast<std::size_t>(posterior.G.size());
  // q_pi = softmax(gamma G + ln E), built in place: ln E is one constant when E is uniform
  Eigen::VectorXd& q_pi = posterior.q_pi;
  if (model.E.size() == 0) {
    const double log_prior = std::log(1.0 / static_cast<double>(num_policies) + kLogEpsilon);
    q_pi = (options.gamma * posterior.G).array() + log_prior;
  } else {
    q_pi = options.gamma * posterior.G + LogPolicyPrior(model, num_policies);
  }
  SoftmaxInPlace(q_pi);

  // policies are in construct order, so the first joint action is the slowest digit; each
  // policy's q_pi goes to its first joint action and to the controls of it, in policy order
  const auto per_step = static_cast<Eigen::Index>(NumJointActions(num_controls));
  const Eigen::Index per_first = static_cast<Eigen::Index>(num_policies) / per_step;
  posterior.first_action_best_G.resize(per_step);
  Eigen::VectorXd first_q(per_step);
  posterior.action_marginals.clear();
  for (int n : num_controls) posterior.action_marginals.push_back(Eigen::VectorXd::Zero(n));
  const double* q = q_pi.data();
  const double* G = posterior.G.data();
  for (Eigen::Index first = 0; first < per_step; ++first) {
    const std::vector<int> action = JointAction(num_controls, static_cast<std::size_t>(first));
    double sum = 0.0;
    double best = -std::numeric_limits<double>::infinity();
    const Eigen::Index begin = first * per_first;
    if (num_controls.size() == 1) {
      // one factor: its marginal takes the same additions in the same pass
      double marginal = posterior.action_marginals[0][action[0]];
      for (Eigen::Index p = begin; p < begin + per_first; ++p) {
        sum += q[p];
        marginal += q[p];
        best = std::max(best, G[p]);
      }
      posterior.action_marginals[0][action[0]] = marginal;
    } else {
      for (Eigen::Index p = begin; p < begin + per_first; ++p) {
        sum += q[p];
        best = std::max(best, G[p]);
      }
      for (std::size_t f = 0; f < num_controls.size(); ++f) {
        double& marginal = posterior.action_marginals[f][action[f]];
        for (Eigen::Index p = begin; p < begin + per_first; ++p) marginal += q[p];
      }
    }
    first_q[first] = sum;
    posterior.first_action_best_G[first] = best;
  }
  posterior.first_action_log_q = first_q.array().log().matrix();
  for (auto& m : posterior.action_marginals) m /= m.sum();
}

}  // namespace planners
}  // namespace ecaif::core
