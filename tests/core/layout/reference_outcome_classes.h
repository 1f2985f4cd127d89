#pragma once

// The outcome-class path's negative entropy as it was before the representatives and the
// vectorised contraction (core/layout/outcome_classes.cc, ClassOutcomeNegativeEntropy): one r
// at a time, one logarithm per class. The tests check the current path against it bit for bit.

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/layout/info_gain_paths.h"
#include "core/maths.h"

namespace ecaif::core::layout_internal::test {

// Returns sum over the classes of `classes` of multiplicity q log(q + 1e-16) of the predicted
// joint outcome, by the outcome-class path's former code.
inline double ReferenceClassNegativeEntropy(const ComponentLayout& layout,
                                            const JointSupport& joint, double threshold,
                                            const OutcomeClasses& classes) {
  const std::size_t num_modalities = layout.sizes.size();
  std::vector<Eigen::Index> dims(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    dims[m] = static_cast<Eigen::Index>(classes.values[m].size());
  }
  Eigen::Index size = 1;
  for (Eigen::Index d : dims) size *= d;
  Eigen::VectorXd* tensor = &ZeroScratch(0, size);
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    Eigen::Index index = 0;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      const int k = layout.values[static_cast<std::size_t>(s) * num_modalities + m];
      index = index * dims[m] + classes.slot[m][static_cast<std::size_t>(k)];
    }
    (*tensor)[index] = q;
  }
  Eigen::VectorXd* next = &ZeroScratch(1, 0);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    Eigen::Index pre = 1;
    for (std::size_t j = 0; j < m; ++j) pre *= dims[j];
    Eigen::Index post = 1;
    for (std::size_t j = m + 1; j < num_modalities; ++j) post *= dims[j];
    const Eigen::Index c = dims[m];
    const double constant = layout.row_constant[m][0];
    const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
    next->resize(pre * (c + 1) * post);
    for (Eigen::Index p = 0; p < pre; ++p) {
      const double* x = tensor->data() + p * c * post;
      double* y = next->data() + p * (c + 1) * post;
      for (Eigen::Index r = 0; r < post; ++r) {
        double total = 0.0;
        for (Eigen::Index k = 0; k < c; ++k) total += x[k * post + r];
        for (Eigen::Index o = 0; o < c; ++o) {
          y[o * post + r] = constant * total + diagonal[classes.values[m][o]] * x[o * post + r];
        }
        y[c * post + r] = constant * total;
      }
    }
    dims[m] = c + 1;
    std::swap(tensor, next);
  }
  // each class's multiplicity: 1 per named value, num_obs - |values| for the other class
  double negative_entropy = 0.0;
  std::vector<Eigen::Index> digit(num_modalities, 0);
  for (Eigen::Index i = 0; i < tensor->size(); ++i) {
    double multiplicity = 1.0;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      if (digit[m] + 1 == dims[m]) {
        multiplicity *= static_cast<double>(layout.sizes[m] - (dims[m] - 1));
      }
    }
    const double q = (*tensor)[i];
    if (q > 0.0 && multiplicity > 0.0) {
      negative_entropy += multiplicity * q * std::log(q + kLogEpsilon);
    }
    for (std::size_t m = num_modalities; m-- > 0;) {
      if (++digit[m] < dims[m]) break;
      digit[m] = 0;
    }
  }
  return negative_entropy;
}

}  // namespace ecaif::core::layout_internal::test
