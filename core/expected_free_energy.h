#pragma once

// The terms of the expected free energy, one named function each (pymdp control.py).
// pymdp scores a policy by G = expected utility + state information gain, which is the
// NEGATIVE expected free energy; q(pi) = softmax(gamma * G + ln E). ecaif keeps that sign.
// When the model has a component layout (GenerativeModel::layout), PredictObservations and
// StatesInfoGain take its exact fast path (core/component_layout.h); the values agree with the
// general path to rounding.

#include <utility>
#include <vector>

#include "core/generative_model.h"

namespace ecaif::core {

// Returns the log-preferences that expected utility weighs: log(softmax(C[m]) + 1e-16) per
// modality (pymdp calc_expected_utility).
std::vector<Eigen::VectorXd> LogPreferences(const GenerativeModel& model);

// Returns the predicted observation distribution per modality, qo[m] = A[m] * (qs_0 x ... x
// qs_{F-1}) (pymdp get_expected_obs for one step).
std::vector<Eigen::VectorXd> PredictObservations(const GenerativeModel& model, const Belief& qs);

// Returns sum_m qo[m] . log_preferences[m] for one future step: the expected utility
// (pymdp calc_expected_utility, one step). Finite whenever qo is.
double ExpectedUtility(const std::vector<Eigen::VectorXd>& qo,
                       const std::vector<Eigen::VectorXd>& log_preferences);

// Returns the state information gain of one predicted belief, the mutual information between
// hidden states and the joint outcome over all modalities, computed as pymdp's spm_MDP_G:
//   sum_{s: q(s) > exp(-16)} q(s) sum_o p(o|s) log(p(o|s) + exp(-16))
//   - sum_o q(o) log(q(o) + 1e-16),   q(o) = sum_{s: q(s) > exp(-16)} q(s) p(o|s),
// with p(o|s) the product of the modalities' likelihoods. Exact zeros of p(o|s) are skipped,
// which changes nothing (they contribute 0). Always >= -1e-12 for normalised inputs.
double StatesInfoGain(const GenerativeModel& model, const Belief& qs);

// A sparse joint belief: (flat joint state, probability) pairs in increasing state order.
using JointSupport = std::vector<std::pair<Eigen::Index, double>>;

// Returns the predicted observations A[m] * q for a sparse joint belief.
std::vector<Eigen::VectorXd> PredictObservations(const GenerativeModel& model,
                                                 const JointSupport& joint);

// StatesInfoGain of a sparse joint belief; entries not listed are 0.
double StatesInfoGain(const GenerativeModel& model, const JointSupport& joint);

}  // namespace ecaif::core
