// The component layout (core/component_layout.h): making and checking it, the observation,
// likelihood and utility shortcuts, and LayoutStatesInfoGain, which picks the cheapest of the
// three paths of core/layout/info_gain_paths.h (per state, dense contraction, outcome classes)
// by a cost model.
#include "core/component_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "core/layout/info_gain_paths.h"
#include "core/maths.h"

namespace ecaif::core {
namespace {

// Throws std::invalid_argument with `message`.
[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

// Returns the nonzero values of column `col` of `m`, sorted increasingly.
std::vector<double> SortedColumnValues(const SparseMatrix& m, Eigen::Index col) {
  std::vector<double> values;
  for (SparseMatrix::InnerIterator it(m, col); it; ++it) {
    if (it.value() != 0.0) values.push_back(it.value());
  }
  std::sort(values.begin(), values.end());
  return values;
}

// Returns sum_o p(o) log(p(o) + exp(-16)) over the joint outcomes whose probability is the
// product of one entry of each list (modality order), the per-state term of spm_MDP_G.
double NegativeOutcomeEntropy(const std::vector<const std::vector<double>*>& lists) {
  std::vector<double> products(1, 1.0);
  std::vector<double> next;
  for (const std::vector<double>* list : lists) {
    next.clear();
    next.reserve(products.size() * list->size());
    for (double p : products) {
      for (double v : *list) next.push_back(p * v);
    }
    products.swap(next);
  }
  const double threshold = InfoGainThreshold();
  double total = 0.0;
  for (double p : products) total += p * std::log(p + threshold);
  return total;
}

// Returns the component value of flat joint state `s` in component m, from the strides.
int ComponentValue(const ComponentLayout& layout, std::size_t m, std::size_t s) {
  return static_cast<int>((s / layout.strides[m]) % static_cast<std::size_t>(layout.sizes[m]));
}

// Returns the diagonal of `remainder` when it is square and zero off the diagonal, else empty.
Eigen::VectorXd RemainderDiagonal(const SparseMatrix& remainder) {
  if (remainder.rows() != remainder.cols()) return {};
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(remainder.rows());
  for (Eigen::Index k = 0; k < remainder.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(remainder, k); it; ++it) {
      if (it.value() == 0.0) continue;
      if (it.row() != k) return {};
      diagonal[k] = it.value();
    }
  }
  return diagonal;
}

// Throws std::invalid_argument unless `sizes` has one entry >= 1 per modality of `model` and
// their product is the number of flat joint states; returns that product.
std::size_t CheckSizes(const GenerativeModel& model, const std::vector<int>& sizes) {
  const std::size_t num_modalities = model.num_obs.size();
  if (sizes.size() != num_modalities) {
    Fail("layout: has " + std::to_string(sizes.size()) + " components, expected " +
         std::to_string(num_modalities) + " (one per modality)");
  }
  std::size_t product = 1;
  for (std::size_t m = 0; m < num_modalities; ++m) {
    if (sizes[m] < 1) {
      Fail("layout: component " + std::to_string(m) + " has size " + std::to_string(sizes[m]) +
           ", expected >= 1");
    }
    product *= static_cast<std::size_t>(sizes[m]);
    if (product > NumJointStates(model.num_states)) break;
  }
  if (product != NumJointStates(model.num_states)) {
    Fail("layout: the components' sizes multiply to " + std::to_string(product) +
         ", expected the " + std::to_string(NumJointStates(model.num_states)) + " joint states");
  }
  return product;
}

// Reads a_m off A[m] (the columns of the states whose other components are all 0) into
// layout.likelihood[m] and its derived tables (dense copy, row constant and remainder,
// remainder diagonal, nonzero counts); throws std::invalid_argument when A[m] is not
// num_obs x joint states or a column differs from its component value's column.
void MakeModality(const GenerativeModel& model, std::size_t m, ComponentLayout& layout) {
  const std::vector<int>& sizes = layout.sizes;
  const auto num_states = static_cast<std::size_t>(layout.expected_log_likelihood.size());
  const SparseMatrix& a = model.A[m];
  if (a.rows() != model.num_obs[m] || static_cast<std::size_t>(a.cols()) != num_states) {
    Fail("layout: A[" + std::to_string(m) + "] is not num_obs x joint states");
  }
  // a_m from the states whose other components are all 0
  std::vector<Eigen::Triplet<double>> triplets;
  for (int k = 0; k < sizes[m]; ++k) {
    const auto col = static_cast<Eigen::Index>(static_cast<std::size_t>(k) * layout.strides[m]);
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
      if (it.value() != 0.0) triplets.emplace_back(static_cast<int>(it.row()), k, it.value());
    }
  }
  SparseMatrix compact(model.num_obs[m], sizes[m]);
  compact.setFromTriplets(triplets.begin(), triplets.end());
  compact.makeCompressed();
  for (std::size_t s = 0; s < num_states; ++s) {
    const int k = ComponentValue(layout, m, s);
    if (!SameNonzeroColumns(a, static_cast<Eigen::Index>(s), compact, k)) {
      Fail("layout: A[" + std::to_string(m) + "] column " + std::to_string(s) +
           " differs from the column of its component value " + std::to_string(k) + " (state " +
           std::to_string(static_cast<std::size_t>(k) * layout.strides[m]) + "), so modality " +
           std::to_string(m) + " does not read component " + std::to_string(m) + " only");
    }
  }
  for (int k = 0; k < sizes[m]; ++k) {
    layout.max_nonzeros[m] =
        std::max(layout.max_nonzeros[m], static_cast<int>(compact.col(k).nonZeros()));
  }
  layout.dense_likelihood[m] = Eigen::MatrixXd(compact);
  const Eigen::MatrixXd& dense = layout.dense_likelihood[m];
  Eigen::VectorXd constant = Eigen::VectorXd::Zero(dense.rows());
  for (Eigen::Index o = 0; o < dense.rows(); ++o) {
    std::map<double, int> counts;
    for (Eigen::Index k = 0; k < dense.cols(); ++k) ++counts[dense(o, k)];
    int best = counts.count(0.0) ? counts[0.0] : 0;
    for (const auto& [value, count] : counts) {
      if (count > best) {
        best = count;
        constant[o] = value;
      }
    }
  }
  layout.remainder[m] = ToSparse(dense - constant * Eigen::RowVectorXd::Ones(dense.cols()));
  for (int k = 0; k < sizes[m]; ++k) {
    layout.max_remainder_nonzeros[m] = std::max(
        layout.max_remainder_nonzeros[m], static_cast<int>(layout.remainder[m].col(k).nonZeros()));
  }
  layout.remainder_diagonal[m] = RemainderDiagonal(layout.remainder[m]);
  layout.row_constant[m] = std::move(constant);
  layout.likelihood[m].swap(compact);
}

// Fills layout.expected_log_likelihood (sized to the joint states) from layout.likelihood: the
// per-state term depends only on the multiset of each modality's column values, so columns
// with equal sorted values share one class and each class tuple is expanded once.
void FillExpectedLogLikelihood(ComponentLayout& layout) {
  const std::vector<int>& sizes = layout.sizes;
  const std::size_t num_modalities = sizes.size();
  const auto num_states = static_cast<std::size_t>(layout.expected_log_likelihood.size());
  std::vector<std::vector<std::vector<double>>> class_values(num_modalities);
  std::vector<std::vector<std::size_t>> class_of(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    std::map<std::vector<double>, std::size_t> classes;
    for (int k = 0; k < sizes[m]; ++k) {
      std::vector<double> values = SortedColumnValues(layout.likelihood[m], k);
      auto [it, added] = classes.emplace(values, class_values[m].size());
      if (added) class_values[m].push_back(std::move(values));
      class_of[m].push_back(it->second);
    }
  }
  std::unordered_map<std::uint64_t, double> by_tuple;
  std::vector<const std::vector<double>*> lists(num_modalities);
  for (std::size_t s = 0; s < num_states; ++s) {
    std::uint64_t key = 0;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      const std::size_t cls = class_of[m][static_cast<std::size_t>(ComponentValue(layout, m, s))];
      key = key * class_values[m].size() + cls;
      lists[m] = &class_values[m][cls];
    }
    auto it = by_tuple.find(key);
    if (it == by_tuple.end()) it = by_tuple.emplace(key, NegativeOutcomeEntropy(lists)).first;
    layout.expected_log_likelihood[static_cast<Eigen::Index>(s)] = it->second;
  }
}

// The three ways LayoutStatesInfoGain may compute the predicted outcome's negative entropy
// (core/layout/info_gain_paths.h).
enum class InfoGainPath { kPerState, kContraction, kOutcomeClasses };

// Returns the cheapest path for the `support` states of `joint` above `threshold` by counted
// operations; fills `classes` (CountOutcomeClasses) when it returns kOutcomeClasses.
InfoGainPath ChooseInfoGainPath(const ComponentLayout& layout, const JointSupport& joint,
                                double threshold, std::size_t support,
                                layout_internal::OutcomeClasses& classes) {
  const std::size_t num_modalities = layout.sizes.size();
  const auto num_states = static_cast<std::size_t>(layout.expected_log_likelihood.size());
  // the cost of expanding each state's outcomes against that of contracting a dense tensor
  double per_state = 1.0;
  for (int nonzeros : layout.max_nonzeros) per_state *= static_cast<double>(nonzeros);
  const double direct = static_cast<double>(support) * (per_state + 1.0) *
                        std::log2(static_cast<double>(support) * per_state + 2.0);
  std::vector<int> dims = layout.sizes;
  double contract = static_cast<double>(num_states);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    double size = 1.0;
    for (int d : dims) size *= static_cast<double>(d);
    contract += size * layout_internal::AxisCost(layout, m);
    dims[m] = static_cast<int>(layout.likelihood[m].rows());
  }

  // the same work counting a logarithm as 8 operations, against the outcome classes' (when
  // every a_m has a uniform off-diagonal and some state has more than one outcome: with one
  // outcome per state, expanding the states is the cheapest already): a few supports' values
  // name few classes
  double outcomes = 1.0;
  for (std::size_t m = 0; m < num_modalities; ++m) {
    outcomes *= static_cast<double>(layout.likelihood[m].rows());
  }
  const double direct_work = direct + 8.0 * static_cast<double>(support) * per_state;
  const double contract_work = contract + 8.0 * outcomes;
  bool uniform = per_state > 1.0;
  for (std::size_t m = 0; m < num_modalities && uniform; ++m) {
    uniform = layout_internal::HasUniformOffDiagonal(layout, m);
  }
  if (uniform) {
    const double count = layout_internal::CountOutcomeClasses(layout, joint, threshold, classes);
    const double class_work = static_cast<double>(support * num_modalities) + 10.0 * count;
    if (class_work < std::min(direct_work, contract_work)) {
      return InfoGainPath::kOutcomeClasses;
    }
  }
  return direct <= contract ? InfoGainPath::kPerState : InfoGainPath::kContraction;
}

// Returns ClassOutcomeNegativeEntropy of `joint` (`classes` from CountOutcomeClasses), with
// the classes' representatives when there are many classes: the same number, fewer logarithms.
double OutcomeClassNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                                   double threshold,
                                   const layout_internal::OutcomeClasses& classes) {
  double count = 1.0;
  for (const std::vector<int>& values : classes.values) {
    count *= static_cast<double>(values.size() + 1);
  }
  if (count < 64.0) {
    return layout_internal::ClassOutcomeNegativeEntropy(layout, joint, threshold, classes);
  }
  thread_local layout_internal::ClassRepresentatives representatives;
  layout_internal::FindClassRepresentatives(layout, joint, threshold, classes, representatives);
  return layout_internal::ClassOutcomeNegativeEntropy(layout, joint, threshold, classes,
                                                      &representatives);
}

// Adds every state's probability of `joint` to marginal[k_m(s)], in the order of `joint`, with
// each value's sum in a register while consecutive states share it (the same additions in the
// same order as one store per state).
void SumMarginal(const ComponentLayout& layout, const JointSupport& joint, std::size_t m,
                 Eigen::VectorXd& marginal) {
  const std::size_t num_modalities = layout.sizes.size();
  const int* values = layout.values.data() + m;
  int current = -1;
  double sum = 0.0;
  for (const auto& [s, q] : joint) {
    const int k = values[static_cast<std::size_t>(s) * num_modalities];
    if (k != current) {
      if (current >= 0) marginal[current] = sum;
      current = k;
      sum = marginal[k];
    }
    sum += q;
  }
  if (current >= 0) marginal[current] = sum;
}

// SumMarginal of all M modalities in one pass (M the number of modalities, known at compile
// time so that the M running sums stay in registers and their additions overlap).
template <std::size_t M>
void SumMarginals(const ComponentLayout& layout, const JointSupport& joint,
                  std::vector<Eigen::VectorXd>& marginals) {
  double* marginal[M];
  int current[M];
  double sum[M];
  for (std::size_t m = 0; m < M; ++m) {
    marginal[m] = marginals[m].data();
    current[m] = -1;
    sum[m] = 0.0;
  }
  for (const auto& [s, q] : joint) {
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * M;
    for (std::size_t m = 0; m < M; ++m) {
      if (values[m] != current[m]) {
        if (current[m] >= 0) marginal[m][current[m]] = sum[m];
        current[m] = values[m];
        sum[m] = marginal[m][current[m]];
      }
      sum[m] += q;
    }
  }
  for (std::size_t m = 0; m < M; ++m) {
    if (current[m] >= 0) marginal[m][current[m]] = sum[m];
  }
}

}  // namespace

void ValidateLayout(const GenerativeModel& model, const ComponentLayout& layout) {
  const std::size_t num_modalities = model.num_obs.size();
  const std::size_t product = CheckSizes(model, layout.sizes);
  if (layout.likelihood.size() != num_modalities ||
      layout.dense_likelihood.size() != num_modalities || layout.strides.size() != num_modalities ||
      layout.max_nonzeros.size() != num_modalities ||
      layout.row_constant.size() != num_modalities || layout.remainder.size() != num_modalities ||
      layout.max_remainder_nonzeros.size() != num_modalities ||
      layout.remainder_diagonal.size() != num_modalities ||
      static_cast<std::size_t>(layout.expected_log_likelihood.size()) != product ||
      layout.values.size() != product * num_modalities) {
    Fail("layout: its tables do not match its components (make it with MakeComponentLayout)");
  }
  for (std::size_t m = 0; m < num_modalities; ++m) {
    if (layout.likelihood[m].rows() != model.num_obs[m] ||
        layout.likelihood[m].cols() != layout.sizes[m]) {
      Fail("layout: likelihood[" + std::to_string(m) + "] is " +
           std::to_string(layout.likelihood[m].rows()) + " x " +
           std::to_string(layout.likelihood[m].cols()) + ", expected " +
           std::to_string(model.num_obs[m]) + " x " + std::to_string(layout.sizes[m]));
    }
  }
}

std::shared_ptr<const ComponentLayout> MakeComponentLayout(const GenerativeModel& model,
                                                           const std::vector<int>& sizes) {
  const std::size_t num_modalities = model.num_obs.size();
  if (model.A.size() != num_modalities) {
    Fail("layout: the model has " + std::to_string(model.A.size()) + " A matrices for " +
         std::to_string(num_modalities) + " modalities");
  }
  const std::size_t num_states = CheckSizes(model, sizes);
  auto layout = std::make_shared<ComponentLayout>();
  layout->sizes = sizes;
  layout->strides.assign(sizes.size(), 1);
  for (std::size_t m = sizes.size(); m-- > 1;) {
    layout->strides[m - 1] = layout->strides[m] * static_cast<std::size_t>(sizes[m]);
  }
  layout->likelihood.resize(num_modalities);
  layout->dense_likelihood.resize(num_modalities);
  layout->max_nonzeros.assign(num_modalities, 0);
  layout->row_constant.resize(num_modalities);
  layout->remainder.resize(num_modalities);
  layout->max_remainder_nonzeros.assign(num_modalities, 0);
  layout->remainder_diagonal.resize(num_modalities);
  layout->expected_log_likelihood.resize(static_cast<Eigen::Index>(num_states));
  layout->values.resize(num_states * num_modalities);
  for (std::size_t s = 0; s < num_states; ++s) {
    for (std::size_t m = 0; m < num_modalities; ++m) {
      layout->values[s * num_modalities + m] = ComponentValue(*layout, m, s);
    }
  }

  for (std::size_t m = 0; m < num_modalities; ++m) MakeModality(model, m, *layout);
  FillExpectedLogLikelihood(*layout);
  ValidateLayout(model, *layout);
  return layout;
}

std::vector<Eigen::VectorXd> LayoutPredictObservations(const ComponentLayout& layout,
                                                       const JointSupport& joint) {
  const std::size_t num_modalities = layout.sizes.size();
  std::vector<Eigen::VectorXd> marginals;
  for (int size : layout.sizes) marginals.push_back(Eigen::VectorXd::Zero(size));
  switch (num_modalities) {
    case 1:
      SumMarginals<1>(layout, joint, marginals);
      break;
    case 2:
      SumMarginals<2>(layout, joint, marginals);
      break;
    case 3:
      SumMarginals<3>(layout, joint, marginals);
      break;
    case 4:
      SumMarginals<4>(layout, joint, marginals);
      break;
    default:
      for (std::size_t m = 0; m < num_modalities; ++m) SumMarginal(layout, joint, m, marginals[m]);
  }
  std::vector<Eigen::VectorXd> qo;
  qo.reserve(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m)
    qo.emplace_back(layout.likelihood[m] * marginals[m]);
  return qo;
}

Eigen::VectorXd LayoutJointLikelihood(const ComponentLayout& layout, const Observation& obs) {
  const std::size_t num_modalities = layout.sizes.size();
  const Eigen::Index num_states = layout.expected_log_likelihood.size();
  Eigen::VectorXd likelihood = Eigen::VectorXd::Ones(num_states);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    if (obs[m] == kMissingObservation) continue;
    // the row of a_m for the observed outcome, one entry per value of component m
    const Eigen::VectorXd row = layout.dense_likelihood[m].row(obs[m]).transpose();
    const int* values = layout.values.data() + m;
    for (Eigen::Index s = 0; s < num_states; ++s) {
      likelihood[s] *= row[values[static_cast<std::size_t>(s) * num_modalities]];
    }
  }
  return likelihood;
}

double LayoutStatesInfoGain(const ComponentLayout& layout, const JointSupport& all) {
  const double threshold = InfoGainThreshold();
  double expected_log_likelihood = 0.0;
  // the states above the threshold, once: every path reads only these
  thread_local JointSupport joint;
  joint.clear();
  for (const auto& [s, q] : all) {
    if (!(q > threshold)) continue;
    expected_log_likelihood += q * layout.expected_log_likelihood[s];
    joint.emplace_back(s, q);
  }
  const std::size_t support = joint.size();
  if (support == 0) return 0.0;
  thread_local layout_internal::OutcomeClasses classes;
  switch (ChooseInfoGainPath(layout, joint, threshold, support, classes)) {
    case InfoGainPath::kOutcomeClasses:
      return expected_log_likelihood -
             OutcomeClassNegativeEntropy(layout, joint, threshold, classes);
    case InfoGainPath::kPerState:
      return expected_log_likelihood -
             layout_internal::PerStateOutcomeNegativeEntropy(layout, joint, threshold);
    case InfoGainPath::kContraction:
      break;
  }
  return expected_log_likelihood -
         layout_internal::ContractedOutcomeNegativeEntropy(layout, joint, threshold);
}

Eigen::VectorXd LayoutStateUtility(const ComponentLayout& layout,
                                   const std::vector<Eigen::VectorXd>& log_preferences) {
  const std::size_t num_modalities = layout.sizes.size();
  // per component value: the expected log-preference of modality m's outcome
  std::vector<Eigen::VectorXd> per_value(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    per_value[m] = layout.dense_likelihood[m].transpose() * log_preferences[m];
  }
  const Eigen::Index num_states = layout.expected_log_likelihood.size();
  Eigen::VectorXd utility(num_states);
  for (Eigen::Index s = 0; s < num_states; ++s) {
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
    double total = 0.0;
    for (std::size_t m = 0; m < num_modalities; ++m) total += per_value[m][values[m]];
    utility[s] = total;
  }
  return utility;
}

}  // namespace ecaif::core
