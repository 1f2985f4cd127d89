#pragma once

// Policy inference: expected free energy of every policy, the policy posterior q(pi) and the
// action marginals. Two implementations give the same numbers:
//  - kEnumerate (core/planners/enumerate.cc): pymdp's update_posterior_policies, one policy at
//    a time; the reference.
//  - kTree (core/planners/tree.cc): the policy tree evaluated once per shared prefix, with
//    memoised subtrees whose predicted beliefs coincide, and log-sum-exp accumulation of the
//    marginals; deep horizons without enumerating leaves.
// Two more plan by sophisticated inference, a search over actions and the outcomes they may
// bring (core/sophisticated.h): kSophisticatedPymdp, pymdp.legacy 1.0.2's, and kSophisticated,
// the same search with the agent's gamma and a policy window relative to the best action.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/generative_model.h"
#include "core/inference.h"
#include "core/policies.h"

namespace ecaif::core {

enum class PlannerKind { kEnumerate, kTree, kSophisticatedPymdp, kSophisticated };

// Returns "enumerate", "tree", "si_pymdp" or "si".
std::string PlannerName(PlannerKind kind);

// Parses "enumerate", "tree", "si_pymdp" or "si"; throws std::invalid_argument otherwise.
PlannerKind ParsePlannerKind(const std::string& name);

// Returns true for the sophisticated-inference planners (kSophisticatedPymdp, kSophisticated).
bool IsSophisticated(PlannerKind kind);

// The settings of sophisticated inference (core/sophisticated.h), with pymdp.legacy's names and
// defaults (Agent's si_* arguments). Used only by the two sophisticated planners.
struct SophisticatedOptions {
  // Depth of the search in steps (pymdp si_horizon), >= 1: every node scores each one-step
  // policy; nodes at depth < horizon - 1 also search the outcomes of the policies they keep.
  int horizon = 3;
  // kSophisticatedPymdp: a policy is searched when its q (softmax of the node's one-step G at
  // gamma 1) is >= this absolute threshold (pymdp si_policy_prune_threshold), in [0, 1].
  double policy_prune_threshold = 1.0 / 16.0;
  // Both: a joint outcome is searched when the product of its per-modality predicted
  // probabilities is >= this (pymdp si_state_prune_threshold), in [0, 1]. The skipped mass is
  // not renormalised.
  double state_prune_threshold = 1.0 / 16.0;
  // Both: subtracted from the G of a policy that is not searched at a node of depth
  // < horizon - 1 (pymdp si_prune_penalty), >= 0.
  double prune_penalty = 512.0;
  // kSophisticated: a policy is searched when its q (softmax of the node's one-step G at the
  // agent's gamma) is >= max q / window, so the best policy always is; >= 1 (infinity keeps
  // every policy).
  double window = 16.0;
  // The state inference of each searched outcome (pymdp passes the agent's inference_params;
  // core::Decide sets this from AgentOptions::inference).
  InferenceOptions inference;
  // Run the reference recursion (core/planners/sophisticated_reference.cc: dense beliefs, every
  // outcome enumerated, no memo) instead of the fast search; equal within 1e-9.
  bool reference = false;
  // Inductive planning (pymdp.legacy's I, from BackwardsInduction in core/sophisticated.h):
  // inductive[f] is ii_depth x num_states[f], row 0 the goal prior H[f], row i marking with 1
  // the states i steps out from it. Empty: off. When set, every node adds InductiveCost to the
  // G of each policy. One matrix per factor.
  std::vector<Eigen::MatrixXd> inductive;
  // The epsilon of InductiveCost: a state off the induced path costs log(epsilon) (pymdp's
  // calc_inductive_cost default 1e-3), in (0, 1].
  double inductive_epsilon = 1e-3;
};

struct PlannerOptions {
  // Planning horizon in steps (pymdp policy_len), >= 1.
  int policy_len = 1;
  // Policy precision (pymdp gamma): q(pi) = softmax(gamma G + ln E).
  double gamma = 16.0;
  // Include the expected-utility term.
  bool use_utility = true;
  // Include the state-information-gain term.
  bool use_states_info_gain = true;
  // Include the parameter information gain of the model's concentrations pA and pB (pymdp
  // use_param_info_gain; core/learning.h, ParamInfoGain): every modality and factor counts,
  // learned or not. No effect on a model without pA and pB.
  bool use_param_info_gain = false;
  PlannerKind kind = PlannerKind::kTree;
  // The tree planner fills per-policy G, q_pi and policies only while the number of policies
  // is at most this; the action marginals are always exact.
  std::size_t max_materialized_policies = 100'000;
  // Tree planner: whether materialising G and q_pi also fills PolicyPosterior::policies. False
  // leaves it empty (G, q_pi and the marginals are the same, in construct order), which saves
  // an allocation per policy (e.g. 160,000 at the paper's policy_len 4).
  bool list_policies = true;
  // Tree planner, up to this many policies: every belief entry is kept and only bitwise-equal
  // beliefs share a subtree, so G and q_pi equal enumeration's to rounding, including the
  // 1e-14-sized effects of belief tails that decide pymdp's argmax among near-ties.
  std::size_t exact_tree_policies = 256;
  // Tree planner, above exact_tree_policies: predicted beliefs whose entries all differ by at
  // most this share one memoised subtree. Their values then agree to this order, far inside
  // 1e-9.
  double memo_tolerance = 1e-12;
  // Tree planner, above exact_tree_policies: belief entries below this (far below pymdp's
  // exp(-16) information-gain support, so they enter only the expected utility, linearly) are
  // dropped from the current and predicted beliefs as long as the dropped mass m keeps
  // policy_len * m * sum_m max_o |log preference| below tail_tolerance (or m below
  // memo_tolerance): the bound on what the dropped tail can change in any G. A posterior's
  // 1e-16 tail over a large joint state then costs nothing, whatever its total.
  double belief_floor = 1e-14;
  double tail_tolerance = 1e-8;
  // Approximate mode, off at 0 (the default), in [0, 1): every belief the planner scores (the
  // current posterior and each predicted belief) is first cut, factor by factor, to the
  // smallest set of states holding at least 1 - prune_mass of the factor's mass (largest
  // entries first, lower state first on ties) and rescaled to that mass, so dense beliefs cost
  // what their few likely states cost. G and q_pi then differ from the exact planner's; both
  // planners cut the same way. The scenario setting is agent.prune_mass. A cut that would
  // leave a one-factor current belief with an eighth of its states or more (CutLeavesDense)
  // saves nothing, so such a decision is planned exactly (PolicyPosterior::cut false).
  double prune_mass = 0.0;
  // The sophisticated planners' settings (kind kSophisticatedPymdp or kSophisticated only).
  SophisticatedOptions si;
};

// The result of policy inference for one decision.
struct PolicyPosterior {
  // Number of policies (NumJointActions^policy_len, saturating).
  std::size_t num_policies = 0;
  // Per policy, in construct order; empty when not materialised (too many policies).
  std::vector<Policy> policies;
  Eigen::VectorXd G;          // utility + info_gain (+ param_info_gain) (pymdp's sign)
  Eigen::VectorXd utility;    // expected-utility term, summed over the horizon
  Eigen::VectorXd info_gain;  // state-information-gain term, summed over the horizon
  // Parameter-information-gain term, summed over the horizon; empty unless
  // use_param_info_gain and the model has pA or pB (G then includes it).
  Eigen::VectorXd param_info_gain;
  Eigen::VectorXd q_pi;  // softmax(gamma G + ln E)
  // Per first joint action (flat index, JointAction order): the best G of any policy that
  // starts with it, and log of the summed q(pi) of those policies (-inf when they have none).
  Eigen::VectorXd first_action_best_G;
  Eigen::VectorXd first_action_log_q;
  // action_marginals[f][u]: summed q(pi) of the policies whose first action for factor f is u.
  std::vector<Eigen::VectorXd> action_marginals;
  // Tree planner statistics: distinct predicted beliefs evaluated, memo hits. Sophisticated
  // planners: nodes (beliefs at a depth) searched, and nodes and outcomes taken from the memos.
  std::size_t nodes_evaluated = 0;
  std::size_t memo_hits = 0;
  // Tree planner: true when the dense walk evaluated the tree (beliefs on the memo_tolerance
  // grid, prune_mass 0, one factor with deterministic transitions, a component layout and a
  // root holding at least an eighth of the states; see core/planners/tree_dense.h).
  bool dense_walk = false;
  // True when the approximate mode cut the beliefs (prune_mass > 0 and not CutLeavesDense).
  bool cut = false;
};

// The mass the search in depth (kSophisticated) leaves out of every node's belief when its cut is
// chosen automatically (AutoPruneMass): the tails a noisy observation model spreads over every
// state, which keep apart the beliefs of moves that change nothing and so multiply the nodes
// the search must score (docs/method.md, "Sophisticated inference").
inline constexpr double kSearchTailMass = 1e-3;

// Returns the cut (PlannerOptions::prune_mass) a planner of `kind` takes when none is given:
// kSearchTailMass for kSophisticated, 0 (exact) for the others. The scenario files'
// `agent.prune_mass: auto`, `ecaif infer --prune-mass auto` and ecaif.Agent's prune_mass="auto".
double AutoPruneMass(PlannerKind kind);

// Infers the policy posterior from the current belief `qs` with the planner options.kind.
// Throws std::invalid_argument on inconsistent sizes (E of the wrong length, policy_len < 1,
// prune_mass outside [0, 1))
// and when kEnumerate would exceed 10 million policies. A non-uniform E requires kEnumerate
// or a materialisable tree (the tree planner then falls back to enumeration). The
// sophisticated kinds run InferPoliciesSophisticated (core/sophisticated.h; policy_len 1); the
// other kinds throw when options.si.inductive is set (inductive planning is theirs alone).
PolicyPosterior InferPolicies(const GenerativeModel& model, const Belief& qs,
                              const PlannerOptions& options);

// Returns true when `qs` has one factor and cutting it by prune_mass (PruneToMass of its
// nonzero entries) would keep at least an eighth of its states: a dense belief, which the cut
// would not make cheaper to plan from.
bool CutLeavesDense(const Belief& qs, double prune_mass);

// Returns `entries` ((state, probability) pairs of one factor, in increasing state order) cut to
// the smallest set holding at least 1 - prune_mass of their total (largest first, lower state
// first on ties), rescaled to that total, in increasing state order; unchanged when prune_mass
// is 0. Precondition: 0 <= prune_mass < 1, probabilities >= 0.
std::vector<std::pair<int, double>> PruneToMass(std::vector<std::pair<int, double>> entries,
                                                double prune_mass);

// Reference implementation (pymdp update_posterior_policies + action marginals).
PolicyPosterior InferPoliciesEnumerate(const GenerativeModel& model, const Belief& qs,
                                       const PlannerOptions& options);

// Tree implementation; equal to InferPoliciesEnumerate within 1e-9 (see PlannerOptions).
PolicyPosterior InferPoliciesTree(const GenerativeModel& model, const Belief& qs,
                                  const PlannerOptions& options);

}  // namespace ecaif::core
