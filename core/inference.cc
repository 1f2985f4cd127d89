#include "core/inference.h"

#include <cmath>

#include "core/check.h"
#include "core/component_layout.h"
#include "core/maths.h"

namespace ecaif::core {
namespace {

// Returns sum_f [q_f . log(q_f + 1e-16) - q_f . log_prior_f] - E_q[log_likelihood]
// (pymdp calc_free_energy; the accuracy term only when `log_likelihood` is given).
double FreeEnergy(const Belief& qs, const Belief& log_prior,
                  const Eigen::VectorXd* log_likelihood) {
  double free_energy = 0.0;
  for (std::size_t f = 0; f < qs.size(); ++f) {
    free_energy += qs[f].dot(LogStable(qs[f])) - qs[f].dot(log_prior[f]);
  }
  if (log_likelihood != nullptr) free_energy -= log_likelihood->dot(JointBelief(qs));
  return free_energy;
}

// Returns, for every factor f, E_{q without f}[log_likelihood] as a function of s_f: the
// expected log-likelihood with every other factor averaged out under the current marginals.
std::vector<Eigen::VectorXd> ExpectedLogLikelihoods(const std::vector<int>& num_states,
                                                    const Belief& qs,
                                                    const Eigen::VectorXd& log_likelihood) {
  const std::size_t num_factors = num_states.size();
  std::vector<Eigen::VectorXd> expected(num_factors);
  for (std::size_t f = 0; f < num_factors; ++f) expected[f] = Eigen::VectorXd::Zero(num_states[f]);
  std::vector<int> tuple(num_factors, 0);
  std::vector<double> prefix(num_factors + 1), suffix(num_factors + 1);
  for (Eigen::Index flat = 0; flat < log_likelihood.size(); ++flat) {
    // leave-one-out products of the marginals, without dividing by q_f
    prefix[0] = 1.0;
    for (std::size_t f = 0; f < num_factors; ++f) prefix[f + 1] = prefix[f] * qs[f][tuple[f]];
    suffix[num_factors] = 1.0;
    for (std::size_t f = num_factors; f-- > 0;) suffix[f] = suffix[f + 1] * qs[f][tuple[f]];
    for (std::size_t f = 0; f < num_factors; ++f) {
      expected[f][tuple[f]] += log_likelihood[flat] * prefix[f] * suffix[f + 1];
    }
    // advance the C-order tuple
    for (std::size_t f = num_factors; f-- > 0;) {
      if (++tuple[f] < num_states[f]) break;
      tuple[f] = 0;
    }
  }
  return expected;
}

}  // namespace

Eigen::VectorXd JointLikelihood(const GenerativeModel& model, const Observation& obs) {
  if (model.layout) return LayoutJointLikelihood(*model.layout, obs);
  const auto joint = static_cast<Eigen::Index>(NumJointStates(model.num_states));
  Eigen::VectorXd likelihood = Eigen::VectorXd::Ones(joint);
  Eigen::VectorXd row(joint);
  for (std::size_t m = 0; m < model.A.size(); ++m) {
    if (obs[m] == kMissingObservation) continue;
    row.setZero();
    const SparseMatrix& a = model.A[m];
    for (Eigen::Index col = 0; col < a.outerSize(); ++col) {
      for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
        if (it.row() == obs[m]) row[col] = it.value();
      }
    }
    likelihood.array() *= row.array();
  }
  return likelihood;
}

Belief InferStates(const GenerativeModel& model, const Observation& obs, const Belief& prior,
                   const InferenceOptions& options) {
  ECAIF_DEMAND(prior.size() == model.num_states.size());
  const Eigen::VectorXd log_likelihood = LogStable(JointLikelihood(model, obs));
  Belief log_prior(prior.size());
  for (std::size_t f = 0; f < prior.size(); ++f) log_prior[f] = LogStable(prior[f]);

  // one factor: the posterior is exact in one step
  if (model.num_states.size() == 1) return {Softmax(log_likelihood + log_prior[0])};

  // several factors: mean-field fixed-point iteration from a uniform start
  Belief qs(prior.size());
  for (std::size_t f = 0; f < qs.size(); ++f) {
    qs[f] = Eigen::VectorXd::Constant(model.num_states[f], 1.0 / model.num_states[f]);
  }
  double previous_free_energy = FreeEnergy(qs, log_prior, nullptr);
  double change = 1.0;
  for (int iteration = 0; iteration < options.num_iter && change >= options.dF_tol; ++iteration) {
    const std::vector<Eigen::VectorXd> expected =
        ExpectedLogLikelihoods(model.num_states, qs, log_likelihood);
    for (std::size_t f = 0; f < qs.size(); ++f) qs[f] = Softmax(expected[f] + log_prior[f]);
    const double free_energy = FreeEnergy(qs, log_prior, &log_likelihood);
    change = std::abs(previous_free_energy - free_energy);
    previous_free_energy = free_energy;
  }
  return qs;
}

Belief PredictStates(const GenerativeModel& model, const Belief& qs, const Action& action) {
  ECAIF_DEMAND(qs.size() == model.B.size() && action.size() == model.B.size());
  Belief next(qs.size());
  for (std::size_t f = 0; f < qs.size(); ++f) {
    next[f] = model.B[f][static_cast<std::size_t>(action[f])] * qs[f];
  }
  return next;
}

}  // namespace ecaif::core
