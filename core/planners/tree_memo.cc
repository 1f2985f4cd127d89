// The tree planner's node memo and the materialisation of G (core/planners/tree_memo.h).
#include "core/planners/tree_memo.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "core/maths.h"
#include "core/policies.h"

namespace ecaif::core::planners {
namespace {

constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

// Returns the row of every column's single stored entry when `b` is compressed and stores
// exactly one entry, equal to 1, per column (the common form of a deterministic transition,
// read from the storage arrays in one pass); otherwise an empty vector, and the caller reads
// the columns one by one (explicit zeros and all).
std::vector<int> OneHotTargets(const SparseMatrix& b) {
  if (!b.isCompressed() || b.nonZeros() != b.cols()) return {};
  const auto* outer = b.outerIndexPtr();
  const double* values = b.valuePtr();
  const auto cols = static_cast<std::size_t>(b.cols());
  // two branch-free reductions that vectorise: any column without exactly one entry, any
  // entry other than 1
  unsigned not_one_entry = 0;
  for (std::size_t col = 0; col < cols; ++col) {
    not_one_entry |= static_cast<unsigned>(outer[col + 1] - outer[col] - 1);
  }
  // 1.0 has one bit pattern, so comparing bits is comparing values
  constexpr std::uint64_t kOneBits = 0x3ff0000000000000ULL;
  std::uint64_t not_one_value = 0;
  for (std::size_t col = 0; col < cols; ++col) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, values + col, sizeof bits);
    not_one_value |= bits ^ kOneBits;
  }
  if (not_one_entry != 0 || not_one_value != 0) return {};
  const auto* inner = b.innerIndexPtr();
  return std::vector<int>(inner, inner + cols);
}

}  // namespace

std::vector<std::vector<std::vector<int>>> DeterministicTargets(const GenerativeModel& model) {
  std::vector<std::vector<std::vector<int>>> all;
  for (const auto& controls : model.B) {
    std::vector<std::vector<int>> targets;
    for (const SparseMatrix& b : controls) {
      std::vector<int> target = OneHotTargets(b);
      if (!target.empty()) {
        targets.push_back(std::move(target));
        continue;
      }
      target.assign(static_cast<std::size_t>(b.cols()), -1);
      bool deterministic = true;
      for (Eigen::Index col = 0; col < b.outerSize() && deterministic; ++col) {
        int count = 0;
        for (SparseMatrix::InnerIterator it(b, col); it; ++it) {
          if (it.value() == 0.0) continue;
          deterministic = deterministic && it.value() == 1.0 && ++count == 1;
          target[static_cast<std::size_t>(col)] = static_cast<int>(it.row());
        }
        deterministic = deterministic && count == 1;
      }
      targets.push_back(deterministic ? std::move(target) : std::vector<int>{});
    }
    all.push_back(std::move(targets));
  }
  return all;
}

TreeMemo::TreeMemo(const TreeOptions& options, const std::vector<int>& num_controls)
    : options_(options), num_factors_(num_controls.size()) {
  const std::size_t num_joint_actions = NumJointActions(num_controls);
  for (std::size_t a = 0; a < num_joint_actions; ++a) {
    joint_actions_.push_back(JointAction(num_controls, a));
  }
}

int TreeMemo::Lookup(const Key& key) {
  const auto found = by_key_.find(key);
  if (found == by_key_.end()) return -1;
  ++memo_hits_;
  return found->second;
}

int TreeMemo::AddNode(const Key& key, const StepValue& value) {
  const int id = static_cast<int>(nodes_.size());
  Node node;
  node.value = value;
  node.log_weight.assign(static_cast<std::size_t>(options_.policy_len) + 1, kNotComputed);
  node.best_G.assign(static_cast<std::size_t>(options_.policy_len) + 1, kNotComputed);
  nodes_.push_back(std::move(node));
  by_key_.emplace(key, id);
  return id;
}

void TreeMemo::Finish(int id, const std::vector<int>& children, const std::vector<double>& edges,
                      int depth) {
  if (id >= 0) {
    nodes_[static_cast<std::size_t>(id)].edge_gain = edges;
    FillMemos(id, children, depth);
  } else {
    root_edges_ = edges;
  }
}

double TreeMemo::StepG(int id) const {
  const StepValue& value = nodes_[static_cast<std::size_t>(id)].value;
  const double g = (options_.use_utility ? value.utility : 0.0) +
                   (options_.use_states_info_gain ? value.info_gain : 0.0);
  return options_.use_param ? g + value.param_info_gain : g;
}

double TreeMemo::Memo(int id, int depth, bool best) const {
  if (depth == 0) return 0.0;
  const Node& node = nodes_[static_cast<std::size_t>(id)];
  return (best ? node.best_G : node.log_weight)[static_cast<std::size_t>(depth)];
}

void TreeMemo::Prepare(std::size_t num_policies, PolicyPosterior& posterior) {
  const auto n = static_cast<Eigen::Index>(num_policies);
  posterior.utility.resize(n);
  posterior.info_gain.resize(n);
  posterior.G.resize(n);
  if (options_.use_param) posterior.param_info_gain.resize(n);
  if (options_.list_policies) posterior.policies.reserve(num_policies);
  // the terms that enter G under the options' switches (0 for a term switched off), one
  // contiguous entry per node
  step_terms_.resize(nodes_.size());
  for (std::size_t id = 0; id < nodes_.size(); ++id) {
    const StepValue& value = nodes_[id].value;
    step_terms_[id].utility = options_.use_utility ? value.utility : 0.0;
    step_terms_[id].info_gain = options_.use_states_info_gain ? value.info_gain : 0.0;
    step_terms_[id].param_info_gain = value.param_info_gain;
  }
}

void TreeMemo::Materialize(const std::vector<int>& children, const std::vector<double>& edges,
                           int depth, double utility, double info_gain, double param_info_gain,
                           std::vector<int>& prefix, PolicyPosterior& posterior,
                           Eigen::Index& next) {
  if (depth == 1 && !options_.list_policies) {
    MaterializeLeaves(children, edges, utility, info_gain, param_info_gain, posterior, next);
    return;
  }
  for (std::size_t a = 0; a < children.size(); ++a) {
    const StepValue& value = step_terms_[static_cast<std::size_t>(children[a])];
    const double u = utility + value.utility;
    const double ig = info_gain + value.info_gain;
    const double pig = param_info_gain + value.param_info_gain + (edges.empty() ? 0.0 : edges[a]);
    const std::vector<int>& action = joint_actions_[a];
    if (options_.list_policies) prefix.insert(prefix.end(), action.begin(), action.end());
    if (depth == 1) {
      Policy policy;
      policy.horizon = options_.policy_len;
      policy.num_factors = static_cast<int>(num_factors_);
      policy.actions = prefix;
      posterior.policies.push_back(std::move(policy));
      // G = utility + info_gain (+ param_info_gain), summed in that order
      posterior.utility[next] = u;
      posterior.info_gain[next] = ig;
      if (options_.use_param) {
        posterior.param_info_gain[next] = pig;
        posterior.G[next] = (u + ig) + pig;
      } else {
        posterior.G[next] = u + ig;
      }
      ++next;
    } else {
      // no node is added while materialising, so the references stay valid
      const Node& node = nodes_[static_cast<std::size_t>(children[a])];
      Materialize(node.children, node.edge_gain, depth - 1, u, ig, pig, prefix, posterior, next);
    }
    if (options_.list_policies) prefix.resize(prefix.size() - action.size());
  }
}

void TreeMemo::MaterializeLeaves(const std::vector<int>& children, const std::vector<double>& edges,
                                 double utility, double info_gain, double param_info_gain,
                                 PolicyPosterior& posterior, Eigen::Index& next) const {
  const std::size_t count = children.size();
  const int* child = children.data();
  const StepValue* terms = step_terms_.data();
  double* out_utility = posterior.utility.data() + next;
  double* out_info_gain = posterior.info_gain.data() + next;
  double* out_G = posterior.G.data() + next;
  if (options_.use_param) {
    double* out_param = posterior.param_info_gain.data() + next;
    for (std::size_t a = 0; a < count; ++a) {
      const StepValue& value = terms[child[a]];
      const double u = utility + value.utility;
      const double ig = info_gain + value.info_gain;
      const double pig = param_info_gain + value.param_info_gain + (edges.empty() ? 0.0 : edges[a]);
      out_utility[a] = u;
      out_info_gain[a] = ig;
      out_param[a] = pig;
      out_G[a] = (u + ig) + pig;
    }
  } else {
    for (std::size_t a = 0; a < count; ++a) {
      const StepValue& value = terms[child[a]];
      const double u = utility + value.utility;
      const double ig = info_gain + value.info_gain;
      out_utility[a] = u;
      out_info_gain[a] = ig;
      out_G[a] = u + ig;
    }
  }
  next += static_cast<Eigen::Index>(count);
}

void TreeMemo::FillMemos(int id, const std::vector<int>& children, int depth) {
  Node& node = nodes_[static_cast<std::size_t>(id)];
  node.children = children;
  Eigen::VectorXd weights(static_cast<Eigen::Index>(joint_actions_.size()));
  for (int d = std::max(node.expanded_to, 0) + 1; d <= depth; ++d) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < joint_actions_.size(); ++a) {
      const double g = StepG(children[a], node.edge_gain, a);
      weights[static_cast<Eigen::Index>(a)] =
          options_.gamma * g + Memo(children[a], d - 1, /*best=*/false);
      best = std::max(best, g + Memo(children[a], d - 1, /*best=*/true));
    }
    node.log_weight[static_cast<std::size_t>(d)] = LogSumExp(weights);
    node.best_G[static_cast<std::size_t>(d)] = best;
  }
  node.expanded_to = depth;
}

}  // namespace ecaif::core::planners
