#pragma once

// Pieces shared by the planner implementations (not part of the public API).

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/planner.h"

namespace ecaif::core::planners {

// Orders the front of `items` by `before` (a strict total order, so every prefix is the full
// sort's) until its first items, summed in that order by `value`, reach `keep`, ordering only
// as long a prefix as that needs (16 items, then four times as many each round). Returns that
// prefix's length and sum; the length is items.size() when all of them fall short. The cuts of
// PruneToMass and of the search in depth's nodes.
template <typename T, typename Before, typename Value>
std::pair<std::size_t, double> ShortestPrefixReaching(std::vector<T>& items, double keep,
                                                      Before before, Value value) {
  double kept = 0.0;
  std::size_t count = 0;
  std::size_t ordered = 0;
  std::size_t prefix = std::min<std::size_t>(16, items.size());
  while (true) {
    std::partial_sort(items.begin() + static_cast<std::ptrdiff_t>(ordered),
                      items.begin() + static_cast<std::ptrdiff_t>(prefix), items.end(), before);
    while (count < prefix && kept < keep) kept += value(items[count++]);
    if (kept >= keep || prefix == items.size()) break;
    ordered = prefix;
    prefix = std::min(items.size(), prefix * 4);
  }
  return {count, kept};
}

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
