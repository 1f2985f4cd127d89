#pragma once

// Pieces shared by the planner implementations (not part of the public API).

#include <vector>

#include "core/planner.h"

namespace ecaif::core::planners {

// Returns ln E per policy: log(E + 1e-16), or log(1/n + 1e-16) for every policy when E is empty
// (pymdp update_posterior_policies). Throws std::invalid_argument when E has the wrong length.
Eigen::VectorXd LogPolicyPrior(const GenerativeModel& model, std::size_t num_policies);

// Fills q_pi = softmax(gamma G + ln E) and, from it, first_action_log_q, first_action_best_G
// and the normalised action marginals of `posterior`, whose G must be filled, one entry per
// policy in construct order (its policies list is not read and may be empty).
void FinishFromPolicies(const GenerativeModel& model, const PlannerOptions& options,
                        PolicyPosterior& posterior);

// Returns the normalised action marginals per factor from the log q of each first joint action.
std::vector<Eigen::VectorXd> MarginalsFromFirstActions(const std::vector<int>& num_controls,
                                                       const Eigen::VectorXd& first_action_log_q);

}  // namespace ecaif::core::planners
