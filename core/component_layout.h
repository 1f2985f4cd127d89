#pragma once

// The optional product structure of a model's joint state, and the exact fast path of the
// expected free energy it allows.
//
// A component layout says that the flat joint state (over all factors, C order) is itself the
// C-order product of M components of sizes sizes[0..M-1] (the first slowest), one per modality,
// and that modality m reads component m only: A[m](o, s) = a_m(o, k_m(s)), with k_m(s) the value
// of component m in joint state s. The EC-AIF models of scenarios/model_builder.h have this
// shape (one component per `what`, identity or noisy-identity A).
//
// With it, the predicted joint outcome distribution of a belief is the belief contracted with
// each a_m one axis at a time (about S x sum_m num_obs[m] operations instead of S x
// prod_m num_obs[m]), and the per-state term sum_o p(o|s) log(p(o|s) + exp(-16)) of pymdp's
// spm_MDP_G, which depends on A only, is computed once when the layout is made.

#include <cstddef>
#include <memory>
#include <vector>

#include "core/expected_free_energy.h"
#include "core/generative_model.h"

namespace ecaif::core {

struct ComponentLayout {
  // Component sizes, one per modality, the first slowest; their product is the number of flat
  // joint states.
  std::vector<int> sizes;
  // strides[m]: the flat-index step of component m (product of the later components' sizes).
  std::vector<std::size_t> strides;
  // likelihood[m]: num_obs[m] x sizes[m], column k = p(o_m | component m has value k).
  std::vector<SparseMatrix> likelihood;
  // The same matrices dense, for the contraction of dense beliefs.
  std::vector<Eigen::MatrixXd> dense_likelihood;
  // max_nonzeros[m]: the largest number of nonzero entries in a column of likelihood[m].
  std::vector<int> max_nonzeros;
  // values[s * M + m]: the value of component m in flat joint state s (M = sizes.size()).
  std::vector<int> values;
  // likelihood[m] split as row_constant[m] 1^T + remainder[m]: row_constant[m][o] is the most
  // frequent value of row o (0 on ties with 0), remainder[m] the sparse rest. A noisy identity
  // has one remainder entry per column, so contracting with it costs a few passes over the
  // tensor instead of num_obs[m].
  std::vector<Eigen::VectorXd> row_constant;
  std::vector<SparseMatrix> remainder;
  // max_remainder_nonzeros[m]: the largest number of nonzero entries in a column of
  // remainder[m].
  std::vector<int> max_remainder_nonzeros;
  // remainder_diagonal[m]: the diagonal of remainder[m] when remainder[m] is square and zero
  // off its diagonal (an identity or noisy identity a_m), so that contracting with a_m is
  // y = row_constant * (sum over the axis) + remainder_diagonal .* x; empty otherwise.
  std::vector<Eigen::VectorXd> remainder_diagonal;
  // Per flat joint state s: sum over joint outcomes o (all modalities) with p(o|s) > 0 of
  // p(o|s) log(p(o|s) + exp(-16)), where p(o|s) = prod_m a_m(o_m, k_m(s)). At most 0.
  Eigen::VectorXd expected_log_likelihood;
};

// Returns the layout of `model` with component sizes `sizes` (one per modality, product equal
// to the number of flat joint states), reading a_m off A[m] and checking that every column of
// A[m] equals the column of its state's component value exactly. Throws std::invalid_argument
// naming the modality and the first column that does not fit. The result is immutable and may
// be shared by copies of the model; A must not change afterwards (make a new layout if it does).
std::shared_ptr<const ComponentLayout> MakeComponentLayout(const GenerativeModel& model,
                                                           const std::vector<int>& sizes);

// Throws std::invalid_argument unless `layout` has one component per modality of `model`,
// sizes whose product is the number of flat joint states, and matrices of matching shapes.
void ValidateLayout(const GenerativeModel& model, const ComponentLayout& layout);

// Returns qo[m] = A[m] q for a sparse joint belief through the layout: the marginal of
// component m times a_m. Equal to the general PredictObservations up to rounding.
std::vector<Eigen::VectorXd> LayoutPredictObservations(const ComponentLayout& layout,
                                                       const JointSupport& joint);

// Returns JointLikelihood (core/inference.h) through the layout: per flat joint state s the
// product over the observed modalities, in modality order, of a_m(obs[m], k_m(s)) (a missing
// modality contributes 1). Bitwise equal to the general path, which multiplies the same
// entries of A in the same order. Precondition: obs has one entry per modality, each missing
// or in [0, num_obs[m]).
Eigen::VectorXd LayoutJointLikelihood(const ComponentLayout& layout, const Observation& obs);

// Returns StatesInfoGain (pymdp spm_MDP_G, see expected_free_energy.h) of a sparse joint belief
// through the layout: the states with q(s) > exp(-16) enter both terms, as in pymdp; the
// expected log-likelihood is their q-weighted precomputed per-state term, and the predicted
// joint outcome is expanded per state, contracted axis by axis, or (when every a_m is square
// with one constant in every row and a diagonal remainder: an identity, or a noisy identity
// with the rest spread evenly) contracted over outcome classes, whichever is cheapest: per
// component, the support's distinct values and one class for all other outcome values, which
// share one probability. Equal to the general path within rounding (about 1e-15 relative).
double LayoutStatesInfoGain(const ComponentLayout& layout, const JointSupport& joint);

// Returns per flat joint state s the expected utility of being in s,
// u[s] = sum_m log_preferences[m] . a_m(:, k_m(s)), so that the expected utility
// sum_m log_preferences[m] . qo[m] of a joint belief q is the dot product q . u (equal to
// ExpectedUtility(LayoutPredictObservations(...)) up to rounding). `log_preferences` has one
// vector of num_obs[m] entries per modality (LogPreferences).
Eigen::VectorXd LayoutStateUtility(const ComponentLayout& layout,
                                   const std::vector<Eigen::VectorXd>& log_preferences);

// Buffers that LayoutDenseStatesInfoGain reuses from call to call (their contents on entry do
// not matter), so that scoring many dense beliefs allocates nothing.
struct LayoutScratch {
  Eigen::VectorXd tensor;
  Eigen::VectorXd next;
  Eigen::VectorXd sum;
  Eigen::VectorXd padded_constant;
  Eigen::VectorXd padded_diagonal;
};

// Returns LayoutStatesInfoGain of the dense joint belief `q` (one entry per flat joint state,
// zeros allowed): the states with q(s) > exp(-16) enter both terms, and the predicted joint
// outcome is always contracted axis by axis. Equal to LayoutStatesInfoGain of q's nonzero
// entries within rounding. Precondition: q.size() is the number of flat joint states.
double LayoutDenseStatesInfoGain(const ComponentLayout& layout, const Eigen::VectorXd& q,
                                 LayoutScratch& scratch);

}  // namespace ecaif::core
