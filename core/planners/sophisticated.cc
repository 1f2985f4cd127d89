// The fast sophisticated-inference search (core/sophisticated.h). The recursion is the
// reference's; what differs is how a node is scored and how often:
//  - a policy's predicted belief is B qs, a deterministic B applied as its map; with a
//    component layout its predicted outcomes, its thresholded outcomes and its per-modality
//    information gain come from the components' marginals (one pass over the joint belief, by
//    runs along the last component), and a searched outcome's posterior is the exact one-factor
//    posterior in product form, its likelihood one layout entry per modality;
//  - the joint outcomes are walked modality by modality, a branch left as soon as its partial
//    product, times the largest probabilities the later modalities can contribute, falls below
//    the state threshold, so the outcomes the search drops are never built;
//  - policies of a node whose predicted beliefs share a key share one step (terms and searched
//    value); a node's value q . G is kept in a memo keyed on its depth and belief, and in one
//    keyed on its depth, its prior's key and the outcome, so that a posterior met again is not
//    inferred again. Keys are 128-bit hashes of every entry's bits, or of every entry on the
//    memo_tolerance grid in kSophisticated.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/seed.h"
#include "core/component_layout.h"
#include "core/expected_free_energy.h"
#include "core/inference.h"
#include "core/maths.h"
#include "core/planners/sophisticated_common.h"
#include "core/planners/sophisticated_kernels.h"
#include "core/sophisticated.h"

namespace ecaif::core {

namespace {

using planners::AddMarginals;
using planners::AddSparseMarginals;
using planners::DeterministicTarget;
using planners::KeyLanes;
using planners::PosteriorRun;
using planners::SparseSupport;

// A 128-bit memo key: two independent 64-bit hashes of a node's depth and belief.
struct Key {
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  bool operator==(const Key& other) const { return a == other.a && b == other.b; }
};

struct KeyHash {
  std::size_t operator()(const Key& key) const { return static_cast<std::size_t>(key.a); }
};

// One policy's step at a node: its predicted belief, its key and outcomes, its one-step terms
// and, once computed, its searched value (the outcome-weighted values of the nodes after it).
struct Step {
  Belief qs;
  // With a sparse belief (FastSearch::sparse_): its nonzero states in increasing order; empty
  // when the belief is dense.
  std::vector<int> support;
  Key key;
  std::vector<Eigen::VectorXd> outcomes;  // [m]: qo[m] = A[m] qs, over every state
  double utility = 0.0;
  double info_gain = 0.0;
  double inductive = 0.0;  // InductiveCost from the node's belief, with inductive planning
  double searched = std::numeric_limits<double>::quiet_NaN();
};

// What the search of one node returns (see core/sophisticated.h, step 4).
struct NodeResult {
  Eigen::VectorXd G;
  Eigen::VectorXd q;
  Eigen::VectorXd utility;
  Eigen::VectorXd info_gain;
};

class FastSearch {
 public:
  FastSearch(const GenerativeModel& model, const PlannerOptions& options)
      : model_(model),
        options_(options),
        gamma_(planners::SearchGamma(options)),
        grid_inverse_(options.kind == PlannerKind::kSophisticated && options.memo_tolerance > 0.0
                          ? 1.0 / options.memo_tolerance
                          : 0.0),
        actions_(planners::StepActions(model)),
        log_preferences_(LogPreferences(model)),
        layout_(model.layout.get()) {
    // deterministic transitions (every column one 1) as a target per state, else empty
    for (const std::vector<SparseMatrix>& controls : model.B) {
      std::vector<std::vector<int>> per_control;
      per_control.reserve(controls.size());
      for (const SparseMatrix& b : controls) per_control.push_back(DeterministicTarget(b));
      targets_.push_back(std::move(per_control));
    }
    sparse_ = grid_inverse_ > 0.0 && layout_ != nullptr && targets_.size() == 1 &&
              std::all_of(targets_[0].begin(), targets_[0].end(),
                          [](const std::vector<int>& target) { return !target.empty(); });
    const std::size_t num_modalities = model.A.size();
    if (layout_ != nullptr) {
      // per modality and component value: sum_o a log(a + exp(-16)) of its likelihood column
      for (std::size_t m = 0; m < num_modalities; ++m) {
        const SparseMatrix& a = layout_->likelihood[m];
        Eigen::VectorXd ell = Eigen::VectorXd::Zero(a.cols());
        for (Eigen::Index k = 0; k < a.cols(); ++k) {
          for (SparseMatrix::InnerIterator it(a, k); it; ++it) {
            ell[k] += it.value() * std::log(it.value() + InfoGainThreshold());
          }
        }
        value_log_likelihood_.push_back(std::move(ell));
        marginals_.emplace_back(Eigen::VectorXd::Zero(layout_->sizes[m]));
        rows_.emplace_back(Eigen::VectorXd::Zero(layout_->sizes[m]));
        kept_marginals_.emplace_back(Eigen::VectorXd::Zero(layout_->sizes[m]));
      }
    } else {
      // per modality and flat joint state: the same term of A[m]'s column
      const auto num_states = static_cast<Eigen::Index>(NumJointStates(model.num_states));
      for (std::size_t m = 0; m < num_modalities; ++m) {
        Eigen::VectorXd ell = Eigen::VectorXd::Zero(num_states);
        for (Eigen::Index s = 0; s < num_states; ++s) {
          for (SparseMatrix::InnerIterator it(model.A[m], s); it; ++it) {
            ell[s] += it.value() * std::log(it.value() + InfoGainThreshold());
          }
        }
        state_log_likelihood_.push_back(std::move(ell));
      }
    }
  }

  // Searches the node of belief `qs` at depth `n`: steps 1 to 4 of core/sophisticated.h.
  NodeResult Search(const Belief& qs, int n) {
    ++nodes_;
    const auto num_policies = static_cast<Eigen::Index>(actions_.size());
    NodeResult result;
    result.G.resize(num_policies);
    result.utility.resize(num_policies);
    result.info_gain.resize(num_policies);
    // policies whose predicted beliefs share a key (equal bits, or equal on the grid) share
    // their step: its terms and its searched value
    std::vector<Step> steps;
    std::vector<std::size_t> step_of(actions_.size());
    std::unordered_map<Key, std::size_t, KeyHash> step_by_key;
    const bool leaf = n >= options_.si.horizon - 1;
    const std::vector<int> support = Support(qs);
    if (leaf) {
      // the last level searches nothing after its steps: one reused step, no keys
      for (Eigen::Index pi = 0; pi < num_policies; ++pi) {
        Predict(qs, support, actions_[static_cast<std::size_t>(pi)], leaf_step_);
        Score(leaf_step_);
        const double inductive = options_.si.inductive.empty()
                                     ? 0.0
                                     : InductiveCost(qs, leaf_step_.qs, options_.si.inductive,
                                                     options_.si.inductive_epsilon);
        result.utility[pi] = leaf_step_.utility;
        result.info_gain[pi] = leaf_step_.info_gain;
        result.G[pi] = leaf_step_.utility + leaf_step_.info_gain + inductive;
      }
      result.q = Softmax(gamma_ * result.G);
      return result;
    }
    for (Eigen::Index pi = 0; pi < num_policies; ++pi) {
      // predicted into a kept step, moved out only when its belief is new (the loop searches
      // nothing, so no deeper node uses the kept step meanwhile)
      Step& predicted = predicted_step_;
      Predict(qs, support, actions_[static_cast<std::size_t>(pi)], predicted);
      const Key key = Hash(predicted.qs, predicted.support, -1);
      const auto [found, added] = step_by_key.emplace(key, steps.size());
      if (added) {
        steps.push_back(std::move(predicted));
        predicted = Step{};
        Step& step = steps.back();
        step.key = key;
        Score(step);
        if (!options_.si.inductive.empty()) {
          step.inductive =
              InductiveCost(qs, step.qs, options_.si.inductive, options_.si.inductive_epsilon);
        }
      }
      step_of[static_cast<std::size_t>(pi)] = found->second;
      const Step& step = steps[found->second];
      result.utility[pi] = step.utility;
      result.info_gain[pi] = step.info_gain;
      result.G[pi] = step.utility + step.info_gain + step.inductive;
    }
    const Eigen::VectorXd q = Softmax(gamma_ * result.G);
    const double threshold = planners::SearchThreshold(q, options_);
    for (Eigen::Index pi = 0; pi < num_policies; ++pi) {
      if (!(q[pi] >= threshold)) {
        result.G[pi] -= options_.si.prune_penalty;
        continue;
      }
      Step& step = steps[step_of[static_cast<std::size_t>(pi)]];
      if (std::isnan(step.searched)) step.searched = SearchedValue(step, n);
      result.G[pi] += step.searched;
    }
    result.q = Softmax(gamma_ * result.G);
    return result;
  }

  std::size_t nodes() const { return nodes_; }
  std::size_t memo_hits() const { return memo_hits_; }

 private:
  // Returns SparseSupport of `qs` when the search is sparse; empty (dense) otherwise.
  std::vector<int> Support(const Belief& qs) const {
    return sparse_ ? SparseSupport(qs[0]) : std::vector<int>{};
  }

  // Writes PredictStates(qs, action) into `next.qs` (its buffers reused), a deterministic
  // B[f][u] applied as its map: state s adds its probability to target[s], in increasing s, the
  // sparse product's sums bit for bit. With a sparse `support` (the nonzero states of qs) only
  // those states are mapped (the others would add 0), and next.support is the predicted
  // belief's; otherwise it is empty.
  void Predict(const Belief& qs, const std::vector<int>& support, const Action& action,
               Step& next) const {
    next.support.clear();
    if (!support.empty()) {
      const std::vector<int>& target = targets_[0][static_cast<std::size_t>(action[0])];
      next.qs.resize(1);
      next.qs[0].setZero(qs[0].size());
      double* out = next.qs[0].data();
      const double* in = qs[0].data();
      for (int s : support) {
        out[target[static_cast<std::size_t>(s)]] += in[s];
        next.support.push_back(target[static_cast<std::size_t>(s)]);
      }
      std::sort(next.support.begin(), next.support.end());
      next.support.erase(std::unique(next.support.begin(), next.support.end()),
                         next.support.end());
      return;
    }
    Belief& belief = next.qs;
    belief.resize(qs.size());
    for (std::size_t f = 0; f < qs.size(); ++f) {
      const auto u = static_cast<std::size_t>(action[f]);
      const std::vector<int>& target = targets_[f][u];
      if (target.empty()) {
        belief[f] = model_.B[f][u] * qs[f];
        continue;
      }
      belief[f].setZero(qs[f].size());
      double* out = belief[f].data();
      const double* in = qs[f].data();
      for (std::size_t s = 0; s < target.size(); ++s) out[target[s]] += in[s];
    }
  }

  // Fills the one-step terms of `step` from its predicted belief.
  void Score(Step& step) {
    const Eigen::VectorXd* joint = &step.qs[0];
    if (step.qs.size() > 1) {
      joint_ = JointBelief(step.qs);
      joint = &joint_;
    }
    const double threshold = InfoGainThreshold();
    const std::size_t num_modalities = model_.A.size();
    step.outcomes.resize(num_modalities);
    step.info_gain = 0.0;
    if (layout_ != nullptr) {
      // the components' marginals over every state and over the states above exp(-16)
      for (std::size_t m = 0; m < num_modalities; ++m) {
        marginals_[m].setZero();
        kept_marginals_[m].setZero();
      }
      if (step.support.empty()) {
        AddMarginals(*layout_, *joint, marginals_, kept_marginals_, digits_);
      } else {
        AddSparseMarginals(*layout_, *joint, step.support, marginals_, kept_marginals_);
      }
      for (std::size_t m = 0; m < num_modalities; ++m) {
        step.outcomes[m] = layout_->likelihood[m] * marginals_[m];
        if (kept_marginals_[m].sum() == 0.0) continue;
        const Eigen::VectorXd kept = layout_->likelihood[m] * kept_marginals_[m];
        step.info_gain +=
            kept_marginals_[m].dot(value_log_likelihood_[m]) - kept.dot(LogStable(kept));
      }
    } else {
      for (std::size_t m = 0; m < num_modalities; ++m) {
        const SparseMatrix& a = model_.A[m];
        step.outcomes[m] = a * (*joint);
        Eigen::VectorXd kept = Eigen::VectorXd::Zero(model_.num_obs[m]);
        double expected_log_likelihood = 0.0;
        bool any = false;
        for (Eigen::Index s = 0; s < joint->size(); ++s) {
          const double q = (*joint)[s];
          if (!(q > threshold)) continue;
          any = true;
          expected_log_likelihood += q * state_log_likelihood_[m][s];
          for (SparseMatrix::InnerIterator it(a, s); it; ++it) kept[it.row()] += q * it.value();
        }
        if (any) step.info_gain += expected_log_likelihood - kept.dot(LogStable(kept));
      }
    }
    step.utility = ExpectedUtility(step.outcomes, log_preferences_);
  }

  // Returns sum over the joint outcomes k of `step` with probability p >= state_prune_threshold
  // of p times the value (q . G) of the node after observing k, at depth n + 1.
  double SearchedValue(const Step& step, int n) {
    const std::size_t num_modalities = step.outcomes.size();
    // bound[m]: the largest product the modalities m.. can contribute (at least 1 per modality,
    // with room for rounding), so a partial product times it bounds every completion
    std::vector<double> bound(num_modalities + 1, 1.0);
    for (std::size_t m = num_modalities; m-- > 0;) {
      bound[m] = bound[m + 1] * std::max(1.0, step.outcomes[m].maxCoeff()) * (1.0 + 1e-12);
    }
    const double threshold = options_.si.state_prune_threshold;
    double total = 0.0;
    Observation k(num_modalities, 0);
    std::vector<double> partial(num_modalities + 1, 1.0);
    // depth-first over the modalities, values in increasing order: the reference's order
    std::size_t m = 0;
    k[0] = -1;
    while (true) {
      // advance modality m to its next value that can still reach the threshold
      const Eigen::VectorXd& qo = step.outcomes[m];
      int value = k[m] + 1;
      while (value < qo.size() && partial[m] * qo[value] * bound[m + 1] < threshold) ++value;
      if (value >= qo.size()) {
        if (m == 0) break;
        --m;
        continue;
      }
      k[m] = value;
      partial[m + 1] = partial[m] * qo[value];
      if (m + 1 < num_modalities) {
        ++m;
        k[m] = -1;
        continue;
      }
      const double probability = partial[num_modalities];
      if (probability < threshold) continue;
      total += OutcomeValue(step, k, n + 1) * probability;
    }
    return total;
  }

  // Returns the posterior after observing `k` (every modality) with prior `prior`: InferStates,
  // or, for one factor with a layout, its exact one-step posterior in product form,
  // (lik + 1e-16)(prior + 1e-16) normalised (softmax of the sum of the logs, without the logs:
  // equal to rounding), the likelihood a product of one layout entry per modality.
  Belief Posterior(const Belief& prior, const Observation& k) {
    if (layout_ == nullptr || prior.size() != 1) {
      return InferStates(model_, k, prior, options_.si.inference);
    }
    const std::size_t num_modalities = k.size();
    const Eigen::Index num_states = prior[0].size();
    for (std::size_t m = 0; m < num_modalities; ++m) {
      rows_[m] = layout_->dense_likelihood[m].row(k[m]).transpose();
    }
    // the likelihood by runs along the last component: the earlier modalities' product once
    // per run (in modality order, as InferStates multiplies), times the last one's row
    const std::size_t last = num_modalities - 1;
    const Eigen::Index run = layout_->sizes[last];
    const Eigen::Index runs = num_states / run;
    Eigen::VectorXd posterior(num_states);
    digits_.assign(last, 0);
    const double* q = prior[0].data();
    const double* row = rows_[last].data();
    double total = 0.0;
    for (Eigen::Index r = 0; r < runs; ++r) {
      double prefix = 1.0;
      for (std::size_t m = 0; m < last; ++m) prefix *= rows_[m][digits_[m]];
      total += PosteriorRun(q + r * run, row, prefix, run, posterior.data() + r * run);
      for (std::size_t m = last; m-- > 0;) {
        if (++digits_[m] < layout_->sizes[m]) break;
        digits_[m] = 0;
      }
    }
    posterior /= total;
    return {std::move(posterior)};
  }

  // Returns the value of the node after observing `k` from `step`'s predicted belief, at depth
  // `n`: from the outcome memo (keyed on the prior's key and k) when this prior and outcome
  // were met before, so that the posterior is not inferred again; else through Value.
  double OutcomeValue(const Step& step, const Observation& k, int n) {
    std::uint64_t a = step.key.a ^ (static_cast<std::uint64_t>(n) * 0x9e3779b97f4a7c15ULL);
    std::uint64_t b = step.key.b + static_cast<std::uint64_t>(n);
    for (int value : k) {
      a = common::Splitmix64(a ^ static_cast<std::uint64_t>(value));
      b = common::Splitmix64(b + static_cast<std::uint64_t>(value) * 0xc2b2ae3d27d4eb4fULL);
    }
    const Key key{a, b};
    const auto found = outcome_memo_.find(key);
    if (found != outcome_memo_.end()) {
      ++memo_hits_;
      return found->second;
    }
    const double value = Value(planners::NodeBelief(Posterior(step.qs, k), options_), n);
    outcome_memo_.emplace(key, value);
    return value;
  }

  // Returns q . G of the node of `qs` at depth `n`, from the memo when it was searched before.
  double Value(const Belief& qs, int n) {
    const Key key = Hash(qs, Support(qs), n);
    const auto found = memo_.find(key);
    if (found != memo_.end()) {
      ++memo_hits_;
      return found->second;
    }
    const NodeResult result = Search(qs, n);
    const double value = result.q.dot(result.G);
    memo_.emplace(key, value);
    return value;
  }

  // Returns the memo key of (depth, belief): per factor, the wrapping sum over its entries of
  // each entry's bits (or, when grid_inverse_ > 0, its value on the memo_tolerance grid, 0 for
  // entries that round to 0) mixed with a random salt and odd multiplier per state and lane,
  // the factors' sums then mixed in order. The entries' terms are independent of each other, so
  // the sum is computed in parallel lanes.
  // With a sparse `support` (the nonzero states of one factor, on the grid) only those add
  // their terms; the others would add nothing.
  Key Hash(const Belief& qs, const std::vector<int>& support, int n) {
    std::uint64_t a = 0x243f6a8885a308d3ULL ^ static_cast<std::uint64_t>(n);
    std::uint64_t b = 0x13198a2e03707344ULL + static_cast<std::uint64_t>(n);
    for (std::size_t f = 0; f < qs.size(); ++f) {
      const Eigen::Index size = qs[f].size();
      GrowSalts(static_cast<std::size_t>(size));
      std::uint64_t sum_a = 0;
      std::uint64_t sum_b = 0;
      if (support.empty()) {
        KeyLanes(qs[f].data(), size, grid_inverse_, salt_a_.data(), salt_b_.data(),
                 multiplier_a_.data(), multiplier_b_.data(), sum_a, sum_b);
      } else {
        for (int s : support) {
          KeyLanes(qs[f].data() + s, 1, grid_inverse_, salt_a_.data() + s, salt_b_.data() + s,
                   multiplier_a_.data() + s, multiplier_b_.data() + s, sum_a, sum_b);
        }
      }
      a = common::Splitmix64(a ^ sum_a ^ (0xfffff000ULL + f));
      b = common::Splitmix64(b + sum_b + f);
    }
    return Key{common::Splitmix64(a), common::Splitmix64(b ^ a)};
  }

  // Extends the per-state salts and odd multipliers of Hash to `size` states (drawn from a
  // fixed splitmix64 sequence, so keys do not depend on the order beliefs are met).
  void GrowSalts(std::size_t size) {
    for (std::size_t i = salt_a_.size(); i < size; ++i) {
      const std::uint64_t base = 0x5851f42d4c957f2dULL * (i + 1);
      salt_a_.push_back(common::Splitmix64(base));
      salt_b_.push_back(common::Splitmix64(base ^ 0x14057b7ef767814fULL));
      multiplier_a_.push_back(common::Splitmix64(base + 1) | 1);
      multiplier_b_.push_back(common::Splitmix64(base + 2) | 1);
    }
  }

  const GenerativeModel& model_;
  const PlannerOptions& options_;
  const double gamma_;
  const double grid_inverse_;  // 0: bitwise keys
  const std::vector<Action> actions_;
  const std::vector<Eigen::VectorXd> log_preferences_;
  const ComponentLayout* layout_;
  // Beliefs may be walked over their nonzero states (Support): one factor, deterministic B, a
  // layout and keys on the memo grid (where a zero entry adds nothing to a key).
  bool sparse_ = false;
  std::vector<Eigen::VectorXd> value_log_likelihood_;  // layout: [m][component value]
  std::vector<Eigen::VectorXd> state_log_likelihood_;  // no layout: [m][flat joint state]
  std::vector<Eigen::VectorXd> marginals_;             // layout: buffers per modality
  std::vector<Eigen::VectorXd> kept_marginals_;
  std::vector<Eigen::VectorXd> rows_;  // layout: per modality, the observed row of a_m
  std::vector<int> digits_;
  Step leaf_step_;       // the last level's step, reused from policy to policy
  Step predicted_step_;  // the other levels' predicted step until it proves new
  std::vector<std::vector<std::vector<int>>> targets_;  // [f][u][s], empty unless deterministic
  std::vector<std::uint64_t> salt_a_;  // Hash: per state, salts and odd multipliers
  std::vector<std::uint64_t> salt_b_;
  std::vector<std::uint64_t> multiplier_a_;
  std::vector<std::uint64_t> multiplier_b_;
  Eigen::VectorXd joint_;
  std::unordered_map<Key, double, KeyHash> memo_;          // (depth, belief) -> q . G
  std::unordered_map<Key, double, KeyHash> outcome_memo_;  // (depth, prior, outcome) -> q . G
  std::size_t nodes_ = 0;
  std::size_t memo_hits_ = 0;
};

}  // namespace

PolicyPosterior InferPoliciesSophisticated(const GenerativeModel& model, const Belief& qs,
                                           const PlannerOptions& options) {
  if (options.si.reference) return InferPoliciesSophisticatedReference(model, qs, options);
  planners::ValidateSophisticated(model, options);
  FastSearch search(model, options);
  NodeResult root = search.Search(planners::NodeBelief(qs, options), 0);
  PolicyPosterior posterior =
      planners::FinishSophisticated(model, std::move(root.G), std::move(root.q),
                                    std::move(root.utility), std::move(root.info_gain));
  posterior.nodes_evaluated = search.nodes();
  posterior.memo_hits = search.memo_hits();
  return posterior;
}

}  // namespace ecaif::core
