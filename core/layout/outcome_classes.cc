// The outcome-class path of the component layout (core/layout/info_gain_paths.h): when every
// a_m is an identity or a noisy identity with its rest spread evenly, the outcome values no
// support state names share one probability per modality, so the predicted joint outcome is
// scored over prod_m (distinct values + 1) classes instead of prod_m num_obs[m] outcomes.
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/layout/info_gain_paths.h"
#include "core/maths.h"

namespace ecaif::core::layout_internal {

bool HasUniformOffDiagonal(const ComponentLayout& layout, std::size_t m) {
  const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
  const Eigen::VectorXd& constant = layout.row_constant[m];
  return diagonal.size() == layout.sizes[m] && constant.size() == diagonal.size() &&
         (constant.array() == constant[0]).all();
}

double CountOutcomeClasses(const ComponentLayout& layout, const JointSupport& joint,
                           double threshold, OutcomeClasses& classes) {
  const std::size_t num_modalities = layout.sizes.size();
  classes.values.resize(num_modalities);
  classes.slot.resize(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    classes.values[m].clear();
    classes.slot[m].assign(static_cast<std::size_t>(layout.sizes[m]), -1);
  }
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      const int k = layout.values[static_cast<std::size_t>(s) * num_modalities + m];
      int& slot = classes.slot[m][static_cast<std::size_t>(k)];
      if (slot < 0) {
        slot = static_cast<int>(classes.values[m].size());
        classes.values[m].push_back(k);
      }
    }
  }
  double count = 1.0;
  for (const std::vector<int>& values : classes.values) {
    count *= static_cast<double>(values.size() + 1);
  }
  return count;
}

namespace {

// Returns the belief above `threshold` as a C-order tensor over the classes of `classes` (no
// other class yet) in ZeroScratch buffer 0; `dims` gets each axis' number of classes.
Eigen::VectorXd& FillClassTensor(const ComponentLayout& layout, const JointSupport& joint,
                                 double threshold, const OutcomeClasses& classes,
                                 std::vector<Eigen::Index>& dims) {
  const std::size_t num_modalities = layout.sizes.size();
  dims.resize(num_modalities);
  Eigen::Index size = 1;
  for (std::size_t m = 0; m < num_modalities; ++m) {
    dims[m] = static_cast<Eigen::Index>(classes.values[m].size());
    size *= dims[m];
  }
  Eigen::VectorXd& tensor = ZeroScratch(0, size);
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
    Eigen::Index index = 0;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      index = index * dims[m] + classes.slot[m][static_cast<std::size_t>(values[m])];
    }
    tensor[index] = q;
  }
  return tensor;
}

// Writes y = constant * sum(x) + diagonal .* x and y[c] = constant * sum(x) for one run x of
// the last axis (c entries), the sum in class order.
inline void ContractRun(const double* x, double sum, Eigen::Index c, double constant,
                        const double* diagonal, double* y) {
  for (Eigen::Index o = 0; o < c; ++o) y[o] = constant * sum + diagonal[o] * x[o];
  y[c] = constant * sum;
}

// ContractClassAxis for the last axis (post = 1): runs of c entries, four runs' sums at a time
// (each run's own additions in class order) so that their latencies overlap.
void ContractLastClassAxis(const double* in, double* out, Eigen::Index pre, Eigen::Index c,
                           double constant, const double* diagonal) {
  Eigen::Index p = 0;
  for (; p + 4 <= pre; p += 4) {
    const double* x = in + p * c;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (Eigen::Index k = 0; k < c; ++k) {
      s0 += x[k];
      s1 += x[c + k];
      s2 += x[2 * c + k];
      s3 += x[3 * c + k];
    }
    double* y = out + p * (c + 1);
    ContractRun(x, s0, c, constant, diagonal, y);
    ContractRun(x + c, s1, c, constant, diagonal, y + (c + 1));
    ContractRun(x + 2 * c, s2, c, constant, diagonal, y + 2 * (c + 1));
    ContractRun(x + 3 * c, s3, c, constant, diagonal, y + 3 * (c + 1));
  }
  for (; p < pre; ++p) {
    const double* x = in + p * c;
    double sum = 0.0;
    for (Eigen::Index k = 0; k < c; ++k) sum += x[k];
    ContractRun(x, sum, c, constant, diagonal, out + p * (c + 1));
  }
}

// Contracts axis m of the class tensor `in` (shape `dims`) with a_m restricted to the named
// values plus one row for the others into `out` (axis m one class longer): per position r of
// the later axes, total = sum_k x[k] in class order, y[o] = constant * total + diagonal[o] *
// x[o], y[other] = constant * total. The loops run over r innermost, so they vectorise, and
// every entry is computed by the same operations in the same order as one r at a time.
void ContractClassAxis(const ComponentLayout& layout, const OutcomeClasses& classes, std::size_t m,
                       const std::vector<Eigen::Index>& dims, const Eigen::VectorXd& in,
                       Eigen::VectorXd& out) {
  Eigen::Index pre = 1;
  for (std::size_t j = 0; j < m; ++j) pre *= dims[j];
  Eigen::Index post = 1;
  for (std::size_t j = m + 1; j < dims.size(); ++j) post *= dims[j];
  const Eigen::Index c = dims[m];
  const double constant = layout.row_constant[m][0];
  const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
  const std::vector<int>& values = classes.values[m];
  out.resize(pre * (c + 1) * post);
  // the diagonal entries of the named values, in class order
  thread_local std::vector<double> class_diagonal;
  class_diagonal.resize(static_cast<std::size_t>(c));
  for (Eigen::Index o = 0; o < c; ++o) {
    class_diagonal[static_cast<std::size_t>(o)] = diagonal[values[static_cast<std::size_t>(o)]];
  }
  if (post == 1) {
    ContractLastClassAxis(in.data(), out.data(), pre, c, constant, class_diagonal.data());
    return;
  }
  thread_local std::vector<double> totals;
  totals.resize(static_cast<std::size_t>(post));
  double* __restrict total = totals.data();
  for (Eigen::Index p = 0; p < pre; ++p) {
    const double* __restrict x = in.data() + p * c * post;
    double* __restrict y = out.data() + p * (c + 1) * post;
    for (Eigen::Index r = 0; r < post; ++r) total[r] = 0.0;
    for (Eigen::Index k = 0; k < c; ++k) {
      for (Eigen::Index r = 0; r < post; ++r) total[r] += x[k * post + r];
    }
    for (Eigen::Index o = 0; o < c; ++o) {
      const double d = class_diagonal[static_cast<std::size_t>(o)];
      for (Eigen::Index r = 0; r < post; ++r) {
        y[o * post + r] = constant * total[r] + d * x[o * post + r];
      }
    }
    for (Eigen::Index r = 0; r < post; ++r) y[c * post + r] = constant * total[r];
  }
}

// Visits the classes of a C-order class tensor of shape `dims` (each axis' last class the other
// values) in index order, one run of the last axis at a time: calls visit(start, base, outer)
// per run, with `start` its first index, `base` the sum of offset[m][digit m] over the earlier
// axes m and `outer` the product of their other classes' multiplicities other[m] (integers, so
// the product is exact in any order).
template <typename Visit>
void ForEachRun(const std::vector<Eigen::Index>& dims, const std::vector<double>& other,
                const std::vector<std::vector<Eigen::Index>>& offset, Visit visit) {
  const std::size_t last = dims.size() - 1;
  Eigen::Index size = 1;
  for (Eigen::Index d : dims) size *= d;
  std::vector<Eigen::Index> digit(dims.size(), 0);
  for (Eigen::Index start = 0; start < size; start += dims[last]) {
    double outer = 1.0;
    Eigen::Index base = 0;
    for (std::size_t m = 0; m < last; ++m) {
      if (digit[m] + 1 == dims[m]) outer *= other[m];
      base += offset[m][static_cast<std::size_t>(digit[m])];
    }
    visit(start, base, outer);
    for (std::size_t m = last; m-- > 0;) {
      if (++digit[m] < dims[m]) break;
      digit[m] = 0;
    }
  }
}

// Returns sum_i multiplicity_i q_i log(q_i + 1e-16) over the contracted class tensor `q`
// (shape `dims`, each axis' last class the other values), in index order. With
// `representatives`, the logarithm of a class whose representative class (its every axis'
// class mapped by representatives->of) holds a bitwise equal q is the one computed there;
// `logs` (when given) gets the number of logarithms computed. Per run of the last axis the
// logarithms are taken first and the terms summed after, so that the sum stays in a register.
double SumClassTerms(const ComponentLayout& layout, const Eigen::VectorXd& q,
                     const std::vector<Eigen::Index>& dims,
                     const ClassRepresentatives* representatives, std::size_t* logs) {
  const std::size_t num_modalities = dims.size();
  thread_local std::vector<double> log_of;
  log_of.resize(static_cast<std::size_t>(q.size()));
  // per axis: the other class's multiplicity, and each class's representative's index offset
  std::vector<double> other(num_modalities);
  std::vector<std::vector<Eigen::Index>> offset(num_modalities);
  Eigen::Index stride = 1;
  for (std::size_t m = num_modalities; m-- > 0;) {
    other[m] = static_cast<double>(layout.sizes[m] - (dims[m] - 1));
    offset[m].resize(static_cast<std::size_t>(dims[m]));
    for (Eigen::Index k = 0; k < dims[m]; ++k) {
      const Eigen::Index r =
          representatives != nullptr ? representatives->of[m][static_cast<std::size_t>(k)] : k;
      offset[m][static_cast<std::size_t>(k)] = r * stride;
    }
    stride *= dims[m];
  }
  const Eigen::Index run = dims.back();
  const Eigen::Index* last_offset = offset.back().data();
  const double* x = q.data();
  double* log_value = log_of.data();
  const double other_last = other.back();
  std::size_t computed = 0;
  double negative_entropy = 0.0;
  ForEachRun(dims, other, offset, [&](Eigen::Index start, Eigen::Index base, double outer) {
    const Eigen::Index end = start + run;
    for (Eigen::Index i = start; i < end; ++i) {
      if (!(x[i] > 0.0)) continue;
      const Eigen::Index r = base + last_offset[i - start];
      if (r < i && x[r] == x[i]) {
        log_value[i] = log_value[r];
      } else {
        log_value[i] = std::log(x[i] + kLogEpsilon);
        ++computed;
      }
    }
    // the run's terms added in order, in a register (no call in this loop)
    double sum = negative_entropy;
    for (Eigen::Index i = start; i < end; ++i) {
      const double multiplicity = i + 1 == end ? outer * other_last : outer;
      if (x[i] > 0.0 && multiplicity > 0.0) sum += multiplicity * x[i] * log_value[i];
    }
    negative_entropy = sum;
  });
  if (logs != nullptr) *logs = computed;
  return negative_entropy;
}

}  // namespace

double ClassOutcomeNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                                   double threshold, const OutcomeClasses& classes,
                                   const ClassRepresentatives* representatives, std::size_t* logs) {
  std::vector<Eigen::Index> dims;
  Eigen::VectorXd* tensor = &FillClassTensor(layout, joint, threshold, classes, dims);
  Eigen::VectorXd* next = &ZeroScratch(1, 0);
  for (std::size_t m = 0; m < dims.size(); ++m) {
    ContractClassAxis(layout, classes, m, dims, *tensor, *next);
    dims[m] += 1;
    std::swap(tensor, next);
  }
  return SumClassTerms(layout, *tensor, dims, representatives, logs);
}

}  // namespace ecaif::core::layout_internal
