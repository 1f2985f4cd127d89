#pragma once

// State inference: pymdp numpy's VANILLA fixed-point iteration (run_vanilla_fpi).

#include "core/generative_model.h"

namespace ecaif::core {

struct InferenceOptions {
  // Maximum number of fixed-point iterations (pymdp num_iter); several factors only.
  int num_iter = 10;
  // Stop when the variational free energy changes by less than this (pymdp dF_tol).
  double dF_tol = 0.001;
};

// Returns the joint likelihood p(obs | s) over flat joint states, the product over observed
// modalities of A[m](obs[m], s); a missing modality contributes 1 (flat).
Eigen::VectorXd JointLikelihood(const GenerativeModel& model, const Observation& obs);

// Returns the posterior over hidden states given `obs` and the empirical `prior`.
// One factor: exact, softmax(log(lik + 1e-16) + log(prior + 1e-16)). Several factors:
// mean-field fixed-point iteration from a uniform start, each sweep updating every factor
// from the previous sweep's marginals, stopping after num_iter sweeps or when the free
// energy changes by less than dF_tol (pymdp run_vanilla_fpi).
Belief InferStates(const GenerativeModel& model, const Observation& obs, const Belief& prior,
                   const InferenceOptions& options = {});

// Returns the belief one step ahead under `action`: qs'[f] = B[f][action[f]] qs[f]
// (pymdp get_expected_states for one step). It is the next step's empirical prior.
Belief PredictStates(const GenerativeModel& model, const Belief& qs, const Action& action);

}  // namespace ecaif::core
