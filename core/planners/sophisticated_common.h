#pragma once

// Pieces the two sophisticated-inference searches share (not part of the public API).

#include <cstddef>
#include <vector>

#include "core/planner.h"

namespace ecaif::core::planners {

// Throws std::invalid_argument unless `options` describe a sophisticated search that `model`
// can run (see InferPoliciesSophisticated in core/sophisticated.h).
void ValidateSophisticated(const GenerativeModel& model, const PlannerOptions& options);

// Returns the precision of the search: 1.0 for kSophisticatedPymdp (pymdp.legacy passes 1.0,
// not the agent's gamma), options.gamma for kSophisticated.
double SearchGamma(const PlannerOptions& options);

// Returns the belief a node of the search starts from, given the root's posterior or a searched
// outcome's: `qs` cut by PruneBelief to 1 - options.prune_mass of each factor's mass in
// kSophisticated, `qs` itself in kSophisticatedPymdp (pymdp's search cuts no belief) or at
// prune_mass 0.
Belief NodeBelief(const Belief& qs, const PlannerOptions& options);

// Returns the smallest q a policy of a node whose one-step posterior is `q` needs to be
// searched: si.policy_prune_threshold (kSophisticatedPymdp), max q / si.window
// (kSophisticated; 0 for an infinite window).
double SearchThreshold(const Eigen::VectorXd& q, const PlannerOptions& options);

// Returns the joint actions of one step in construct order (JointAction of 0, 1, ...).
std::vector<Action> StepActions(const GenerativeModel& model);

// Returns the policy posterior of a search whose root returned `G` (with penalties and searched
// values) and `q` = softmax(gamma G), `utility` and `info_gain` being the root's one-step terms.
PolicyPosterior FinishSophisticated(const GenerativeModel& model, Eigen::VectorXd G,
                                    Eigen::VectorXd q, Eigen::VectorXd utility,
                                    Eigen::VectorXd info_gain);

}  // namespace ecaif::core::planners
