#pragma once

// Action selection from the action marginals (pymdp sample_action, marginal mode).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/generative_model.h"

namespace ecaif::core {

enum class SelectionMode { kDeterministic, kStochastic };

// Returns "deterministic" or "stochastic".
const char* SelectionModeName(SelectionMode mode);

// Parses "deterministic" or "stochastic"; throws std::invalid_argument otherwise.
SelectionMode ParseSelectionMode(const std::string& name);

// The random number generator of a decision. The caller owns and seeds it; ecaif draws from
// it only through UniformUnit, so a seed gives the same draws on every platform.
using Rng = std::mt19937_64;

// Returns a uniform double in [0, 1) from the top 53 bits of one draw.
double UniformUnit(Rng& rng);

// Returns softmax(alpha * log(marginal + 1e-16)) per factor: the distribution stochastic
// selection samples from (pymdp sample_action).
std::vector<Eigen::VectorXd> ActionProbabilities(const std::vector<Eigen::VectorXd>& marginals,
                                                 double alpha);

// Returns the index of the largest entry, the first one on ties (numpy argmax). Entries within
// `tie_tolerance` of the maximum count as ties, so that rounding noise in sums cannot break a
// tie that is exact in real arithmetic. Precondition: non-empty.
int ArgMaxFirst(const Eigen::VectorXd& values, double tie_tolerance = 0.0);

// Returns an index drawn from `probabilities` (non-negative, summing to 1) by inverting the
// cumulative sum at UniformUnit(rng).
int SampleIndex(const Eigen::VectorXd& probabilities, Rng& rng);

// Returns one control per factor: the argmax of each marginal (deterministic, first index
// among those within `tie_tolerance` of the maximum), or a sample from ActionProbabilities
// (stochastic, one draw per factor in factor order).
Action SelectAction(const std::vector<Eigen::VectorXd>& marginals, SelectionMode mode, double alpha,
                    Rng& rng, double tie_tolerance = 0.0);

}  // namespace ecaif::core
