#pragma once

// The generative model of a discrete POMDP agent, p(o, s, pi), as pymdp writes it.
//
// Hidden states are factorised into F factors of sizes num_states[f]; a joint state is a
// tuple (s_0, ..., s_{F-1}), flattened in C order (the last factor varies fastest):
//   flat = ((s_0 * S_1 + s_1) * S_2 + s_2) ...
// Observations come in M modalities of sizes num_obs[m].

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace ecaif::core {

// A sparse matrix stored column-major; B and A are kept this way so that the paper's
// 3375-state joint model costs megabytes, not gigabytes.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor>;

// A multi-factor categorical belief over hidden states: qs[f] has num_states[f] entries,
// each non-negative and summing to 1.
using Belief = std::vector<Eigen::VectorXd>;

// One observation per modality: obs[m] in [0, num_obs[m]), or kMissingObservation when the
// modality was not observed (its likelihood is then flat, so the posterior rests on the prior).
using Observation = std::vector<int>;
inline constexpr int kMissingObservation = -1;

// One control per factor: action[f] in [0, num_controls(f)).
using Action = std::vector<int>;

// The optional product structure of the joint state (core/component_layout.h).
struct ComponentLayout;

struct GenerativeModel {
  // Sizes of the hidden-state factors, F >= 1 entries, each >= 1.
  std::vector<int> num_states;
  // Sizes of the observation modalities, M >= 1 entries, each >= 1.
  std::vector<int> num_obs;
  // A[m]: num_obs[m] x prod(num_states); A[m](o, s) = p(o_m = o | joint state s), each column
  // sums to 1. Columns are flat joint states (C order, see above).
  std::vector<SparseMatrix> A;
  // B[f][u]: num_states[f] x num_states[f]; B[f][u](s', s) = p(s'_f | s_f, u), each column sums
  // to 1. B[f].size() is the number of controls of factor f (1 for an uncontrolled factor).
  std::vector<std::vector<SparseMatrix>> B;
  // C[m]: num_obs[m] log-preferences (relative: passed through log-softmax before use).
  std::vector<Eigen::VectorXd> C;
  // D[f]: num_states[f] prior over the initial state of factor f, summing to 1.
  std::vector<Eigen::VectorXd> D;
  // E: prior over policies, one entry per policy in construct order; size 0 means uniform.
  Eigen::VectorXd E;
  // Optional names, used only in messages and output (empty: indices are shown).
  std::vector<std::string> factor_names;
  std::vector<std::string> modality_names;
  std::vector<std::vector<std::string>> control_names;  // [f][u]
  // Optional Dirichlet concentrations of A, B and D (pymdp pA, pB, pD), learned by the updates
  // of core/learning.h. Empty: that parameter is not learned (and, for pA and pB, adds no
  // parameter information gain). Each concentration array is stored on the sparsity pattern of
  // its array, entry for entry: pA[m] has exactly A[m]'s stored entries (same rows, columns
  // and order), pB[f][u] exactly B[f][u]'s, so that walking a column of both visits matching
  // entries in step. A concentration is positive exactly where its array's entry is, and
  // the array is its concentrations normalised: A[m] = pA[m] / column sums, B[f][u] likewise,
  // D[f] = pD[f] / sum (ValidateModel checks both; MakeOnPattern builds such an array).
  std::vector<SparseMatrix> pA;               // [m]: num_obs[m] x prod(num_states)
  std::vector<std::vector<SparseMatrix>> pB;  // [f][u]: num_states[f] x num_states[f]
  std::vector<Eigen::VectorXd> pD;            // [f]: num_states[f] entries, each >= 0
  // Optional: the joint state as a product of one component per modality, modality m reading
  // component m only (see core/component_layout.h; made by MakeComponentLayout from A). When
  // set, the expected free energy takes the exact fast path through it; when null, the general
  // path. Shared and immutable, so copies of a model share it; remake it if A changes.
  std::shared_ptr<const ComponentLayout> layout;
};

// Returns the number of controls of factor f (B[f].size()).
int NumControls(const GenerativeModel& model, int f);

// Returns the number of controls of every factor.
std::vector<int> NumControls(const GenerativeModel& model);

// Returns prod(num_states): the number of flat joint states.
std::size_t NumJointStates(const std::vector<int>& num_states);

// Returns the flat C-order index of a joint state tuple. Precondition: sizes match.
std::size_t FlatIndex(const std::vector<int>& num_states, const std::vector<int>& tuple);

// Returns the joint state tuple of a flat index. Precondition: flat < NumJointStates.
std::vector<int> StateTuple(const std::vector<int>& num_states, std::size_t flat);

// Returns the flat joint belief, the outer product of the factor marginals in C order (pymdp
// spm_cross). Its size is prod of the factors' sizes.
Eigen::VectorXd JointBelief(const Belief& qs);

// Throws std::invalid_argument unless the model is well formed: sizes consistent, every entry
// finite and non-negative, every column of A and B and every D summing to 1 within
// `tolerance`, C finite, E empty or positive; and, for each of pA, pB, pD that is not empty,
// one array per modality (factor, control), A's (B's) stored pattern, entries finite and
// >= 0, positive exactly where the array's are, and the array equal to its concentrations
// normalised within `tolerance`. The message names the array, the index and what
// was expected and found, e.g. "B[0][3]: column 7 sums to 0.9, expected 1 (within 1e-06)".
void ValidateModel(const GenerativeModel& model, double tolerance = 1e-6);

// Throws std::invalid_argument unless `obs` has one entry per modality, each in range or
// kMissingObservation.
void ValidateObservation(const GenerativeModel& model, const Observation& obs);

// Builds a sparse column-major matrix from a dense one, dropping exact zeros.
SparseMatrix ToSparse(const Eigen::MatrixXd& dense);

// Returns a matrix with `pattern`'s stored entries (rows, columns and order) holding the values
// of `values` at those places, for concentrations stored on their array's pattern
// (GenerativeModel::pA, pB). Throws std::invalid_argument when the shapes differ or `values`
// has a nonzero entry where `pattern` stores none.
SparseMatrix MakeOnPattern(const SparseMatrix& pattern, const SparseMatrix& values);

// True when column a_col of `a` and column b_col of `b` hold the same nonzero entries at the
// same rows, bit for bit; explicitly stored zeros count as absent. The two matrices may be the
// same one and may differ in their number of columns, not of rows.
bool SameNonzeroColumns(const SparseMatrix& a, Eigen::Index a_col, const SparseMatrix& b,
                        Eigen::Index b_col);

}  // namespace ecaif::core
