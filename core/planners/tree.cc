// The tree planner. The expected free energy of a policy is a sum of one term per future step,
// and each term depends only on the predicted belief at that step. So the policy tree is
// evaluated once per node instead of once per leaf, and nodes whose predicted beliefs coincide
// (within PlannerOptions::memo_tolerance) share one evaluation: their step term, their
// children, and the log-sum-exp of gamma * G over each remaining depth. In the paper's
// near-deterministic world a handful of distinct beliefs stand for millions of leaves.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "core/check.h"
#include "core/expected_free_energy.h"
#include "core/maths.h"
#include "core/planner.h"
#include "core/planners/common.h"

namespace ecaif::core {
namespace {

constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

// A belief over every factor, each factor sparse: (state, probability) in increasing state.
struct SparseBelief {
  std::vector<std::vector<std::pair<int, double>>> factors;
};

// The step term of a predicted belief.
struct StepValue {
  double utility = 0.0;
  double info_gain = 0.0;
};

// What the planner knows about one distinct predicted belief.
struct Node {
  SparseBelief belief;
  std::optional<StepValue> value;
  std::vector<int> children;       // node id per joint action; empty until expanded
  std::vector<double> log_weight;  // [depth]: log sum over continuations of exp(gamma G)
  std::vector<double> best_G;      // [depth]: max over continuations of G
};

// Returns true when the two factor lists agree entry by entry within `tolerance` (a missing
// entry counts as 0).
bool Coincide(const std::vector<std::pair<int, double>>& x,
              const std::vector<std::pair<int, double>>& y, double tolerance) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < x.size() || j < y.size()) {
    double difference = 0.0;
    if (j == y.size() || (i < x.size() && x[i].first < y[j].first)) {
      difference = x[i++].second;
    } else if (i == x.size() || y[j].first < x[i].first) {
      difference = y[j++].second;
    } else {
      difference = x[i++].second - y[j++].second;
    }
    if (std::abs(difference) > tolerance) return false;
  }
  return true;
}

// The policy tree of one decision with its memo tables.
class PolicyTree {
 public:
  // With `exact`, no belief entry is dropped and only identical beliefs are merged.
  PolicyTree(const GenerativeModel& model, const PlannerOptions& options, bool exact)
      : model_(model),
        options_(options),
        memo_tolerance_(exact ? 0.0 : options.memo_tolerance),
        belief_floor_(exact ? 0.0 : options.belief_floor),
        num_controls_(NumControls(model)),
        num_joint_actions_(NumJointActions(num_controls_)),
        log_preferences_(LogPreferences(model)) {
    for (int n : model.num_states) scratch_.emplace_back(Eigen::VectorXd::Zero(n));
    for (std::size_t a = 0; a < num_joint_actions_; ++a) {
      joint_actions_.push_back(JointAction(num_controls_, a));
    }
  }

  // Adds the root belief (the current posterior) and returns its node id.
  int AddRoot(const Belief& qs) {
    SparseBelief root;
    for (std::size_t f = 0; f < qs.size(); ++f) {
      std::vector<std::pair<int, double>> entries;
      for (Eigen::Index s = 0; s < qs[f].size(); ++s) {
        if (qs[f][s] != 0.0) entries.emplace_back(static_cast<int>(s), qs[f][s]);
      }
      root.factors.push_back(Compress(std::move(entries)));
    }
    return Intern(std::move(root));
  }

  // Returns the child node ids of `id`, one per joint action, expanding it on first use.
  const std::vector<int>& Children(int id) {
    if (nodes_[static_cast<std::size_t>(id)].children.empty()) {
      std::vector<int> children(num_joint_actions_);
      for (std::size_t a = 0; a < num_joint_actions_; ++a) {
        children[a] =
            Intern(Predict(nodes_[static_cast<std::size_t>(id)].belief, joint_actions_[a]));
      }
      nodes_[static_cast<std::size_t>(id)].children = std::move(children);
    }
    return nodes_[static_cast<std::size_t>(id)].children;
  }

  // Returns the step term of node `id` (computed once).
  StepValue Value(int id) {
    Node& node = nodes_[static_cast<std::size_t>(id)];
    if (!node.value) {
      node.value = Evaluate(node.belief);
      ++nodes_evaluated_;
    }
    return *node.value;
  }

  // Returns the step term that enters G under the options' switches.
  double StepG(int id) {
    const StepValue value = Value(id);
    return (options_.use_utility ? value.utility : 0.0) +
           (options_.use_states_info_gain ? value.info_gain : 0.0);
  }

  // Returns log sum over all continuations of `depth` steps from node `id` of exp(gamma G).
  double LogWeight(int id, int depth) {
    if (depth == 0) return 0.0;
    if (double memo = Memo(id, depth, /*best=*/false); !std::isnan(memo)) return memo;
    const std::vector<int> children = Children(id);
    Eigen::VectorXd weights(static_cast<Eigen::Index>(children.size()));
    for (std::size_t a = 0; a < children.size(); ++a) {
      weights[static_cast<Eigen::Index>(a)] =
          options_.gamma * StepG(children[a]) + LogWeight(children[a], depth - 1);
    }
    const double result = LogSumExp(weights);
    Store(id, depth, /*best=*/false, result);
    return result;
  }

  // Returns the largest G over all continuations of `depth` steps from node `id`.
  double BestG(int id, int depth) {
    if (depth == 0) return 0.0;
    if (double memo = Memo(id, depth, /*best=*/true); !std::isnan(memo)) return memo;
    const std::vector<int> children = Children(id);
    double best = -std::numeric_limits<double>::infinity();
    for (int child : children) best = std::max(best, StepG(child) + BestG(child, depth - 1));
    Store(id, depth, /*best=*/true, best);
    return best;
  }

  // Appends every policy below node `id` in construct order, with its G terms.
  void Materialize(int id, int depth, double utility, double info_gain, std::vector<int>& prefix,
                   PolicyPosterior& posterior) {
    if (depth == options_.policy_len) {
      Policy policy;
      policy.horizon = options_.policy_len;
      policy.num_factors = static_cast<int>(num_controls_.size());
      policy.actions = prefix;
      posterior.policies.push_back(std::move(policy));
      utilities_.push_back(utility);
      info_gains_.push_back(info_gain);
      return;
    }
    const std::vector<int> children = Children(id);
    for (std::size_t a = 0; a < children.size(); ++a) {
      const StepValue value = Value(children[a]);
      const std::vector<int>& action = joint_actions_[a];
      prefix.insert(prefix.end(), action.begin(), action.end());
      Materialize(children[a], depth + 1, utility + (options_.use_utility ? value.utility : 0.0),
                  info_gain + (options_.use_states_info_gain ? value.info_gain : 0.0), prefix,
                  posterior);
      prefix.resize(prefix.size() - action.size());
    }
  }

  const std::vector<double>& utilities() const { return utilities_; }
  const std::vector<double>& info_gains() const { return info_gains_; }
  std::size_t nodes_evaluated() const { return nodes_evaluated_; }
  std::size_t memo_hits() const { return memo_hits_; }

 private:
  // Cuts the entries by prune_mass (approximate mode), then drops those below belief_floor
  // when their total mass stays below memo_tolerance.
  std::vector<std::pair<int, double>> Compress(std::vector<std::pair<int, double>> entries) const {
    entries = PruneToMass(std::move(entries), options_.prune_mass);
    double tail = 0.0;
    for (const auto& entry : entries) {
      if (entry.second < belief_floor_) tail += entry.second;
    }
    if (tail == 0.0 || tail >= memo_tolerance_) return entries;
    std::vector<std::pair<int, double>> kept;
    for (const auto& entry : entries) {
      if (entry.second >= belief_floor_) kept.push_back(entry);
    }
    return kept;
  }

  // Returns the belief one step ahead under a joint action: B[f][u_f] applied per factor.
  SparseBelief Predict(const SparseBelief& belief, const std::vector<int>& action) {
    SparseBelief next;
    next.factors.reserve(belief.factors.size());
    for (std::size_t f = 0; f < belief.factors.size(); ++f) {
      const SparseMatrix& b = model_.B[f][static_cast<std::size_t>(action[f])];
      Eigen::VectorXd& dense = scratch_[f];
      touched_.clear();
      for (const auto& [s, q] : belief.factors[f]) {
        for (SparseMatrix::InnerIterator it(b, s); it; ++it) {
          if (dense[it.row()] == 0.0) touched_.push_back(static_cast<int>(it.row()));
          dense[it.row()] += q * it.value();
        }
      }
      std::vector<std::pair<int, double>> entries;
      entries.reserve(touched_.size());
      if (touched_.size() * 8 > static_cast<std::size_t>(dense.size())) {
        // a dense result: one ordered pass beats sorting the touched states
        for (Eigen::Index s = 0; s < dense.size(); ++s) {
          if (dense[s] != 0.0) entries.emplace_back(static_cast<int>(s), dense[s]);
          dense[s] = 0.0;
        }
      } else {
        std::sort(touched_.begin(), touched_.end());
        for (int s : touched_) {
          if (dense[s] != 0.0) entries.emplace_back(s, dense[s]);
          dense[s] = 0.0;
        }
      }
      next.factors.push_back(Compress(std::move(entries)));
    }
    return next;
  }

  // Returns the step term (utility, information gain) of a sparse belief.
  StepValue Evaluate(const SparseBelief& belief) const {
    JointSupport joint;
    joint.emplace_back(0, 1.0);
    for (std::size_t f = 0; f < belief.factors.size(); ++f) {
      JointSupport next;
      next.reserve(joint.size() * belief.factors[f].size());
      for (const auto& [index, q] : joint) {
        for (const auto& [s, p] : belief.factors[f]) {
          next.emplace_back(index * model_.num_states[f] + s, q * p);
        }
      }
      joint.swap(next);
    }
    StepValue value;
    if (options_.use_utility) {
      value.utility = ExpectedUtility(PredictObservations(model_, joint), log_preferences_);
    }
    if (options_.use_states_info_gain) value.info_gain = StatesInfoGain(model_, joint);
    return value;
  }

  // Returns the hash of a belief's large entries (>= 1e-6, quantised to 1e-6), so that beliefs
  // which coincide within 1e-12 almost always share a bucket.
  static std::uint64_t Hash(const SparseBelief& belief) {
    std::uint64_t h = 1469598103934665603ULL;
    const auto mix = [&h](std::uint64_t x) {
      h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    };
    for (std::size_t f = 0; f < belief.factors.size(); ++f) {
      mix(0xfffff000ULL + f);
      for (const auto& [s, q] : belief.factors[f]) {
        if (q < 1e-6) continue;
        mix(static_cast<std::uint64_t>(s));
        mix(static_cast<std::uint64_t>(std::llround(q * 1e6)));
      }
    }
    return h;
  }

  // Returns the id of a node whose belief coincides with `belief`, adding one if none does.
  int Intern(SparseBelief belief) {
    const std::uint64_t h = Hash(belief);
    auto [first, last] = by_hash_.equal_range(h);
    for (auto it = first; it != last; ++it) {
      const SparseBelief& known = nodes_[static_cast<std::size_t>(it->second)].belief;
      bool same = true;
      for (std::size_t f = 0; f < belief.factors.size() && same; ++f) {
        same = Coincide(known.factors[f], belief.factors[f], memo_tolerance_);
      }
      if (same) {
        ++memo_hits_;
        return it->second;
      }
    }
    const int id = static_cast<int>(nodes_.size());
    Node node;
    node.belief = std::move(belief);
    node.log_weight.assign(static_cast<std::size_t>(options_.policy_len) + 1, kNotComputed);
    node.best_G.assign(static_cast<std::size_t>(options_.policy_len) + 1, kNotComputed);
    nodes_.push_back(std::move(node));
    by_hash_.emplace(h, id);
    return id;
  }

  double Memo(int id, int depth, bool best) const {
    const Node& node = nodes_[static_cast<std::size_t>(id)];
    return (best ? node.best_G : node.log_weight)[static_cast<std::size_t>(depth)];
  }

  void Store(int id, int depth, bool best, double value) {
    Node& node = nodes_[static_cast<std::size_t>(id)];
    (best ? node.best_G : node.log_weight)[static_cast<std::size_t>(depth)] = value;
  }

  const GenerativeModel& model_;
  const PlannerOptions& options_;
  const double memo_tolerance_;
  const double belief_floor_;
  const std::vector<int> num_controls_;
  const std::size_t num_joint_actions_;
  const std::vector<Eigen::VectorXd> log_preferences_;
  std::vector<std::vector<int>> joint_actions_;
  std::vector<Node> nodes_;
  std::unordered_multimap<std::uint64_t, int> by_hash_;
  std::vector<Eigen::VectorXd> scratch_;  // per factor, all zero between uses
  std::vector<int> touched_;
  std::vector<double> utilities_;
  std::vector<double> info_gains_;
  std::size_t nodes_evaluated_ = 0;
  std::size_t memo_hits_ = 0;
};

}  // namespace

PolicyPosterior InferPoliciesTree(const GenerativeModel& model, const Belief& qs,
                                  const PlannerOptions& options) {
  const std::vector<int> num_controls = NumControls(model);
  PolicyPosterior posterior;
  posterior.num_policies = NumPolicies(num_controls, options.policy_len);
  const bool materialize = posterior.num_policies <= options.max_materialized_policies;
  if (model.E.size() != 0 && !materialize) {
    throw std::invalid_argument("a non-uniform policy prior E needs every policy scored: " +
                                std::to_string(posterior.num_policies) +
                                " policies exceed max_materialized_policies (" +
                                std::to_string(options.max_materialized_policies) + ")");
  }

  PolicyTree tree(model, options, posterior.num_policies <= options.exact_tree_policies);
  const int root = tree.AddRoot(qs);
  const std::vector<int> children = tree.Children(root);
  const auto num_first = static_cast<Eigen::Index>(children.size());

  if (materialize) {
    // every policy's G from the tree's shared prefixes, then q_pi and marginals as pymdp
    std::vector<int> prefix;
    tree.Materialize(root, 0, 0.0, 0.0, prefix, posterior);
    const auto n = static_cast<Eigen::Index>(posterior.policies.size());
    posterior.utility = Eigen::Map<const Eigen::VectorXd>(tree.utilities().data(), n);
    posterior.info_gain = Eigen::Map<const Eigen::VectorXd>(tree.info_gains().data(), n);
    posterior.G = posterior.utility + posterior.info_gain;
    planners::FinishFromPolicies(model, options, posterior);
  } else {
    // log-sum-exp over each first action's subtree; ln E is uniform and cancels
    Eigen::VectorXd log_weights(num_first);
    posterior.first_action_best_G.resize(num_first);
    for (Eigen::Index a = 0; a < num_first; ++a) {
      const int child = children[static_cast<std::size_t>(a)];
      log_weights[a] =
          options.gamma * tree.StepG(child) + tree.LogWeight(child, options.policy_len - 1);
      posterior.first_action_best_G[a] =
          tree.StepG(child) + tree.BestG(child, options.policy_len - 1);
    }
    posterior.first_action_log_q = log_weights.array() - LogSumExp(log_weights);
    posterior.action_marginals =
        planners::MarginalsFromFirstActions(num_controls, posterior.first_action_log_q);
  }
  posterior.nodes_evaluated = tree.nodes_evaluated();
  posterior.memo_hits = tree.memo_hits();
  return posterior;
}

}  // namespace ecaif::core
