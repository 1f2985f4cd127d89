#pragma once

// The tree planner's sparse walk (core/planners/tree.cc): beliefs as (state, probability) lists
// per factor, predicted through sparse B, keyed by a hash of every entry (exact) or of every
// entry on the memo_tolerance grid, scored through the general expected free energy. Internal
// to the core.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/expected_free_energy.h"
#include "core/generative_model.h"
#include "core/inference.h"
#include "core/learning.h"
#include "core/planners/tree_memo.h"
#include "core/planners/tree_options.h"

namespace ecaif::core::planners {

// A belief over every factor, each factor sparse: (state, probability) in increasing state.
struct SparseBelief {
  std::vector<std::vector<std::pair<int, double>>> factors;
};

// The depth-first walk over sparse beliefs that fills a TreeMemo. Every argument of the
// constructor is kept by reference and must outlive the walk.
class SparseWalk {
 public:
  // A walk over `model` under `options` (MakeTreeOptions), with the parameter weights
  // `weights` (empty without the parameter information gain), the model's deterministic
  // transitions `targets` (DeterministicTargets) and log preferences `log_preferences`
  // (LogPreferences), into `memo`.
  SparseWalk(const GenerativeModel& model, const TreeOptions& options,
             const ParameterWeights& weights,
             const std::vector<std::vector<std::vector<int>>>& targets,
             const std::vector<Eigen::VectorXd>& log_preferences, TreeMemo& memo);

  // Returns the root belief (the current posterior, pruned and compressed as every node is).
  SparseBelief Root(const Belief& qs) const;

  // Expands `belief` (node `id`, or -1 for the root) to `depth` remaining steps and returns the
  // node ids of its children, one per joint action. Every node below is scored once and its
  // log_weight and best_G memos for the depths it is reached at are filled.
  std::vector<int> Expand(int id, const SparseBelief& belief, int depth);

 private:
  // Cuts the entries by prune_mass (approximate mode), then drops those below belief_floor
  // when their total mass stays below the tail budget.
  std::vector<std::pair<int, double>> Compress(std::vector<std::pair<int, double>> entries) const;

  // Writes into `next` the belief one step ahead under a joint action: B[f][u_f] per factor.
  void Predict(const SparseBelief& belief, const std::vector<int>& action, SparseBelief& next);

  // Returns the step term (utility, information gain) of a sparse belief.
  StepValue Evaluate(const SparseBelief& belief);

  // Returns the pB term of the step from `belief` to `next` under `action`, summed over the
  // factors (ParamInfoGainB).
  double EdgeGain(const SparseBelief& belief, const std::vector<int>& action,
                  const SparseBelief& next);

  // Returns the key of a belief: every entry's bits (exact), or every entry rounded to the
  // memo_tolerance grid, entries that round to 0 left out (so tails below it do not count).
  Key Hash(const SparseBelief& belief) const;

  // Returns the id of the node of `belief`, adding (and scoring) one if it is new.
  int Intern(const SparseBelief& belief);

  const GenerativeModel& model_;
  const TreeOptions& options_;
  const ParameterWeights& weights_;
  const std::vector<std::vector<std::vector<int>>>& targets_;  // [f][u][s], if deterministic
  const std::vector<Eigen::VectorXd>& log_preferences_;
  TreeMemo& memo_;
  std::vector<Eigen::VectorXd> scratch_;  // per factor, all zero between uses
  std::vector<int> touched_;
  std::vector<SparseBelief> levels_;  // [remaining depth]: the child being expanded there
  JointSupport joint_;
  JointSupport joint_next_;
  mutable std::vector<std::uint64_t> words_;  // Hash's per-entry words, reused
};

}  // namespace ecaif::core::planners
