// The reference sophisticated-inference search: the recursion of core/sophisticated.h written
// step by step, on dense joint beliefs and the general A and B, every joint outcome enumerated
// and tested, nothing shared between nodes. Slow by design; the fast search is checked
// against it.

#include <utility>
#include <vector>

#include "core/expected_free_energy.h"
#include "core/inference.h"
#include "core/maths.h"
#include "core/planners/sophisticated_common.h"
#include "core/sophisticated.h"

namespace ecaif::core {
namespace {

// What the search of one node returns: its G per policy and q = softmax(gamma G), and the
// one-step terms of G before the penalties and searched values.
struct NodeResult {
  Eigen::VectorXd G;
  Eigen::VectorXd q;
  Eigen::VectorXd utility;
  Eigen::VectorXd info_gain;
};

class ReferenceSearch {
 public:
  ReferenceSearch(const GenerativeModel& model, const PlannerOptions& options)
      : model_(model),
        options_(options),
        gamma_(planners::SearchGamma(options)),
        actions_(planners::StepActions(model)),
        log_preferences_(LogPreferences(model)) {}

  // Searches the node of belief `qs` at depth `n` (steps 1 to 4 of core/sophisticated.h).
  NodeResult Search(const Belief& qs, int n) {
    ++nodes_;
    const auto num_policies = static_cast<Eigen::Index>(actions_.size());
    NodeResult result;
    result.G = Eigen::VectorXd::Zero(num_policies);
    result.utility = Eigen::VectorXd::Zero(num_policies);
    result.info_gain = Eigen::VectorXd::Zero(num_policies);

    // 1. one step of every policy: predicted states and outcomes, utility, information gain
    // (and the inductive cost, with inductive planning)
    std::vector<Belief> predicted(actions_.size());
    std::vector<std::vector<Eigen::VectorXd>> outcomes(actions_.size());
    for (Eigen::Index pi = 0; pi < num_policies; ++pi) {
      const auto p = static_cast<std::size_t>(pi);
      predicted[p] = PredictStates(model_, qs, actions_[p]);
      const Eigen::VectorXd joint = JointBelief(predicted[p]);
      for (const SparseMatrix& a : model_.A) outcomes[p].emplace_back(a * joint);
      double info_gain = 0.0;
      for (std::size_t m = 0; m < model_.A.size(); ++m) {
        info_gain += ModalityInfoGain(model_, joint, m);
      }
      result.utility[pi] = ExpectedUtility(outcomes[p], log_preferences_);
      result.info_gain[pi] = info_gain;
      result.G[pi] = result.utility[pi] + info_gain;
      if (!options_.si.inductive.empty()) {
        result.G[pi] +=
            InductiveCost(qs, predicted[p], options_.si.inductive, options_.si.inductive_epsilon);
      }
    }

    // 2. the one-step posterior decides which policies are searched
    const Eigen::VectorXd q = Softmax(gamma_ * result.G);

    // 3. below the last level: penalise the pruned policies, average the searched ones over
    // their likely outcomes
    if (n < options_.si.horizon - 1) {
      const double threshold = planners::SearchThreshold(q, options_);
      for (Eigen::Index pi = 0; pi < num_policies; ++pi) {
        if (!(q[pi] >= threshold)) {
          result.G[pi] -= options_.si.prune_penalty;
          continue;
        }
        const auto p = static_cast<std::size_t>(pi);
        Observation k(model_.A.size(), 0);
        do {
          double probability = 1.0;
          for (std::size_t m = 0; m < k.size(); ++m) probability *= outcomes[p][m][k[m]];
          if (probability < options_.si.state_prune_threshold) continue;
          const Belief next = planners::NodeBelief(
              InferStates(model_, k, predicted[p], options_.si.inference), options_);
          const NodeResult child = Search(next, n + 1);
          result.G[pi] += child.q.dot(child.G) * probability;
        } while (NextOutcome(k));
      }
    }

    // 4. the node's posterior
    result.q = Softmax(gamma_ * result.G);
    return result;
  }

  std::size_t nodes() const { return nodes_; }

 private:
  // Advances `k` to the next joint outcome (the last modality fastest); false after the last.
  bool NextOutcome(Observation& k) const {
    for (std::size_t m = k.size(); m-- > 0;) {
      if (++k[m] < model_.num_obs[m]) return true;
      k[m] = 0;
    }
    return false;
  }

  const GenerativeModel& model_;
  const PlannerOptions& options_;
  const double gamma_;
  const std::vector<Action> actions_;
  const std::vector<Eigen::VectorXd> log_preferences_;
  std::size_t nodes_ = 0;
};

}  // namespace

PolicyPosterior InferPoliciesSophisticatedReference(const GenerativeModel& model, const Belief& qs,
                                                    const PlannerOptions& options) {
  planners::ValidateSophisticated(model, options);
  ReferenceSearch search(model, options);
  NodeResult root = search.Search(planners::NodeBelief(qs, options), 0);
  PolicyPosterior posterior =
      planners::FinishSophisticated(model, std::move(root.G), std::move(root.q),
                                    std::move(root.utility), std::move(root.info_gain));
  posterior.nodes_evaluated = search.nodes();
  return posterior;
}

}  // namespace ecaif::core
