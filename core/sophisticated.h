#pragma once

// Sophisticated inference (SI): policy inference by a search over one-step actions and the
// outcomes they may bring, each outcome answered by the best next action after it (pymdp.legacy
// 1.0.2's sophisticated_inference_search). Two modes, two planner kinds (core/planner.h):
//
//  - kSophisticatedPymdp, pymdp's, with its quirks kept: the search runs at gamma 1.0 whatever
//    the agent's gamma, ignores E and the use_utility / use_states_info_gain flags, sums the
//    information gain of each modality alone, takes an outcome's probability as the product of
//    the per-modality predicted marginals, and prunes policies by an absolute threshold on q.
//  - kSophisticated, this project's: the same recursion at the agent's gamma, a policy searched
//    when its q is within a window of the best one (SophisticatedOptions::window), so that the
//    search goes deep where one action stands out (docs/method.md, "Sophisticated inference").
//
// The search, for a belief qs at depth n (n = 0: the current posterior), with g the gamma of the
// mode:
//   1. for every one-step policy pi (joint action, construct order): qs_pi = B qs per factor,
//      qo[m] = A[m] qs_pi and G_pi = sum_m qo[m] . log(softmax(C[m]) + 1e-16)
//      + sum_m InfoGain_m(qs_pi) (ModalityInfoGain), + InductiveCost(qs, qs_pi, I) with
//      inductive planning (SophisticatedOptions::inductive);
//   2. q = softmax(g G);
//   3. if n < horizon - 1, for every pi: if pi is pruned (mode's rule on q), G_pi -= penalty;
//      else for every joint outcome k (modalities in order, the last fastest) with
//      p = prod_m qo[m][k_m] >= state_prune_threshold: qs' = InferStates(onehot k, prior qs_pi),
//      search qs' at depth n + 1, giving (q', G'), and G_pi += p (q' . G');
//   4. return (softmax(g G), G).
// The policy posterior is the root's (q, G).

#include <cstddef>
#include <vector>

#include "core/generative_model.h"
#include "core/planner.h"

namespace ecaif::core {

// Returns pymdp's spm_MDP_G with the likelihood of modality m alone: over the flat joint states
// s with q(s) > exp(-16), sum_s q(s) sum_o A[m](o, s) log(A[m](o, s) + exp(-16)) minus
// sum_o q'(o) log(q'(o) + 1e-16), q'(o) = sum of those states' q(s) A[m](o, s). `joint` holds
// one entry per flat joint state. 0 when no state is above exp(-16). Precondition: m is a
// modality of `model`.
double ModalityInfoGain(const GenerativeModel& model, const Eigen::VectorXd& joint, std::size_t m);

// Returns pymdp.legacy's backwards induction of the goal prior `H` (one vector per factor, as
// D): per factor f a depth x num_states[f] matrix I[f] whose row 0 is H[f] and whose row i is
// 1 where (b I[f].row(i - 1))[s] > 0.1, 0 elsewhere, with b(s', s) = 1 when some control u of
// factor f has B[f][u](s', s) > threshold. As in pymdp, b is contracted over its second index
// (the state transitioned from), so row i marks the states reachable in i steps FROM the goal's
// support; in a world whose moves can be reversed those are the states that can reach it.
// Throws std::invalid_argument unless H has one vector of num_states[f] entries per factor,
// depth >= 1 and threshold lies in [0, 1].
std::vector<Eigen::MatrixXd> BackwardsInduction(const GenerativeModel& model, const Belief& H,
                                                double threshold, int depth);

// Returns pymdp.legacy's inductive cost of reaching `predicted` from `qs`: per factor f with
// s* = argmax qs[f] (first index on ties), if some row of I[f] holds exactly 1 at s*, with i the
// first such row and r = max(i - 1, 0): log(epsilon) (1 - I[f].row(r)) . predicted[f]; summed
// over the factors (a factor with no such row adds 0). At most 0. Preconditions: I has one
// matrix per factor with num_states[f] columns, and the beliefs have matching sizes.
double InductiveCost(const Belief& qs, const Belief& predicted,
                     const std::vector<Eigen::MatrixXd>& I, double epsilon);

// Infers the policy posterior by sophisticated inference, the fast search: beliefs predicted
// through the sparse B and scored through the component layout when the model has one, equal
// beliefs met again at the same depth taken from a memo (bitwise-equal ones in
// kSophisticatedPymdp; in kSophisticated also those whose entries agree on the
// options.memo_tolerance grid), as are a node's policies with equal predicted beliefs and a
// prior met again with the same outcome, and only the outcomes at or above
// state_prune_threshold ever built. options.si.reference runs
// InferPoliciesSophisticatedReference instead.
// The result has one policy per joint action (policy_len 1): policies, G and q_pi as the root's,
// utility and info_gain the root's one-step terms (before any penalty or searched value),
// first_action_best_G = G, and the action marginals of q_pi; nodes_evaluated counts the nodes
// searched, memo_hits the nodes and outcomes taken from the memos.
// Throws std::invalid_argument unless options.kind is a sophisticated kind, policy_len is 1 (the
// search's depth is si.horizon), si.horizon >= 1, the thresholds lie in [0, 1], the penalty is
// >= 0 and finite, the window is >= 1, and inductive is empty or one matrix per factor with
// num_states[f] columns and inductive_epsilon lies in (0, 1].
PolicyPosterior InferPoliciesSophisticated(const GenerativeModel& model, const Belief& qs,
                                           const PlannerOptions& options);

// The reference search, written as the recursion above: dense joint beliefs, the general A and
// B, every joint outcome enumerated and tested, no memo. Same contract and result as
// InferPoliciesSophisticated (within 1e-9); nodes_evaluated counts its nodes, memo_hits is 0.
PolicyPosterior InferPoliciesSophisticatedReference(const GenerativeModel& model, const Belief& qs,
                                                    const PlannerOptions& options);

}  // namespace ecaif::core
