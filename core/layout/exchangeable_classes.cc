// The exchangeable-class path of the component layout (core/layout/info_gain_paths.h): when
// every a_m has a uniform off-diagonal, two values of component m whose slices of the belief
// are equal (the same probability at every value of the other components) can be swapped
// without changing the belief or its predicted joint outcome distribution. The values of each
// component fall into groups of such values; the belief and the predicted outcome are constant
// on every product of groups, so the outcome's negative entropy is a sum over the products of
// groups, each term counted as many times as the product has outcomes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "core/layout/info_gain_paths.h"
#include "core/maths.h"

namespace ecaif::core::layout_internal {
namespace {

// Returns a well-mixed 64-bit word of an entry of a slice: the index of the state with
// component m zeroed (`rest`) and the bits of its probability.
std::uint64_t MixEntry(std::uint64_t rest, double q) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &q, sizeof bits);
  std::uint64_t z = bits ^ (rest * 0xc2b2ae3d27d4eb4fULL) ^ 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Per modality m and value k of component m: the order-independent sum of MixEntry over the
// slice's support states, and their number. `signature` and `count` are filled, sized sizes[m].
void SliceSignatures(const ComponentLayout& layout, const JointSupport& joint, double threshold,
                     std::vector<std::vector<std::uint64_t>>& signature,
                     std::vector<std::vector<int>>& count) {
  const std::size_t num_modalities = layout.sizes.size();
  signature.resize(num_modalities);
  count.resize(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    signature[m].assign(static_cast<std::size_t>(layout.sizes[m]), 0);
    count[m].assign(static_cast<std::size_t>(layout.sizes[m]), 0);
  }
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      const auto k = static_cast<std::size_t>(values[m]);
      const std::uint64_t rest = static_cast<std::uint64_t>(s) - k * layout.strides[m];
      signature[m][k] += MixEntry(rest, q);
      ++count[m][k];
    }
  }
}

// Returns, per value k of component m, the first value with the same signature, count and (for
// a non-empty slice) diagonal entry: k's candidate representative (itself when none is earlier).
std::vector<int> CandidateRepresentatives(const ComponentLayout& layout, std::size_t m,
                                          const std::vector<std::uint64_t>& signature,
                                          const std::vector<int>& count) {
  const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
  std::vector<int> representative(signature.size());
  std::vector<int> firsts;
  for (std::size_t k = 0; k < signature.size(); ++k) {
    representative[k] = static_cast<int>(k);
    for (int r : firsts) {
      const auto j = static_cast<std::size_t>(r);
      if (signature[j] == signature[k] && count[j] == count[k] &&
          (count[k] == 0 || diagonal[r] == diagonal[static_cast<Eigen::Index>(k)])) {
        representative[k] = r;
        break;
      }
    }
    if (representative[k] == static_cast<int>(k)) firsts.push_back(static_cast<int>(k));
  }
  return representative;
}

// Clears `is_exact[m][k]` for every value k whose slice does not equal its candidate
// representative's entry by entry (a signature collision); `dense` holds the belief above the
// threshold at every joint state (0 elsewhere).
void VerifyRepresentatives(const ComponentLayout& layout, const JointSupport& joint,
                           double threshold, const std::vector<double>& dense,
                           const std::vector<std::vector<int>>& representative,
                           std::vector<std::vector<char>>& is_exact) {
  const std::size_t num_modalities = layout.sizes.size();
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      const int k = values[m];
      const int r = representative[m][static_cast<std::size_t>(k)];
      if (r == k) continue;
      const auto image = static_cast<std::size_t>(
          static_cast<std::ptrdiff_t>(s) +
          static_cast<std::ptrdiff_t>(r - k) * static_cast<std::ptrdiff_t>(layout.strides[m]));
      if (dense[image] != q) is_exact[m][static_cast<std::size_t>(k)] = 0;
    }
  }
}

// Fills classes.group[m], size[m] and diagonal[m] from the checked representatives: a value
// joins its representative's group when its slice matched, else it has a group of its own.
void AssignGroups(const ComponentLayout& layout, std::size_t m,
                  const std::vector<int>& representative, const std::vector<char>& is_exact,
                  ExchangeableClasses& classes) {
  const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
  std::vector<int>& group = classes.group[m];
  group.assign(representative.size(), -1);
  classes.size[m].clear();
  classes.diagonal[m].clear();
  for (std::size_t k = 0; k < representative.size(); ++k) {
    const auto r = static_cast<std::size_t>(representative[k]);
    if (r != k && is_exact[k] != 0) {
      group[k] = group[r];
    } else {
      group[k] = static_cast<int>(classes.size[m].size());
      classes.size[m].push_back(0.0);
      classes.diagonal[m].push_back(diagonal[static_cast<Eigen::Index>(k)]);
    }
    classes.size[m][static_cast<std::size_t>(group[k])] += 1.0;
  }
}

}  // namespace

double FindExchangeableClasses(const ComponentLayout& layout, const JointSupport& joint,
                               double threshold, ExchangeableClasses& classes) {
  const std::size_t num_modalities = layout.sizes.size();
  thread_local std::vector<std::vector<std::uint64_t>> signature;
  thread_local std::vector<std::vector<int>> count;
  SliceSignatures(layout, joint, threshold, signature, count);
  std::vector<std::vector<int>> representative(num_modalities);
  std::vector<std::vector<char>> is_exact(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    representative[m] = CandidateRepresentatives(layout, m, signature[m], count[m]);
    is_exact[m].assign(representative[m].size(), 1);
  }
  thread_local std::vector<double> dense;
  dense.resize(static_cast<std::size_t>(layout.expected_log_likelihood.size()), 0.0);
  for (const auto& [s, q] : joint) {
    if (q > threshold) dense[static_cast<std::size_t>(s)] = q;
  }
  VerifyRepresentatives(layout, joint, threshold, dense, representative, is_exact);
  for (const auto& entry : joint) dense[static_cast<std::size_t>(entry.first)] = 0.0;
  classes.group.resize(num_modalities);
  classes.size.resize(num_modalities);
  classes.diagonal.resize(num_modalities);
  double total = 1.0;
  for (std::size_t m = 0; m < num_modalities; ++m) {
    AssignGroups(layout, m, representative[m], is_exact[m], classes);
    total *= static_cast<double>(classes.size[m].size());
  }
  return total;
}

double ExchangeableOutcomeNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                                          double threshold, const ExchangeableClasses& classes) {
  const std::size_t num_modalities = layout.sizes.size();
  std::vector<Eigen::Index> dims(num_modalities);
  Eigen::Index size = 1;
  for (std::size_t m = 0; m < num_modalities; ++m) {
    dims[m] = static_cast<Eigen::Index>(classes.size[m].size());
    size *= dims[m];
  }
  // the belief per product of groups (every state of a product has the same probability)
  Eigen::VectorXd* tensor = &ZeroScratch(0, size);
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
    Eigen::Index index = 0;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      index = index * dims[m] + classes.group[m][static_cast<std::size_t>(values[m])];
    }
    (*tensor)[index] = q;
  }
  // axis m: y(h) = constant * sum_g size(g) x(g) + diagonal(h) x(h), one outcome of group h
  Eigen::VectorXd* next = &ZeroScratch(1, size);
  Eigen::Index post = size;
  for (std::size_t m = 0; m < num_modalities; ++m) {
    const Eigen::Index c = dims[m];
    post /= c;
    const Eigen::Index pre = size / (c * post);
    const double constant = layout.row_constant[m][0];
    const double* group_size = classes.size[m].data();
    const double* diagonal = classes.diagonal[m].data();
    for (Eigen::Index p = 0; p < pre; ++p) {
      const double* x = tensor->data() + p * c * post;
      double* y = next->data() + p * c * post;
      for (Eigen::Index r = 0; r < post; ++r) {
        double total = 0.0;
        for (Eigen::Index g = 0; g < c; ++g) total += group_size[g] * x[g * post + r];
        for (Eigen::Index h = 0; h < c; ++h) {
          y[h * post + r] = constant * total + diagonal[h] * x[h * post + r];
        }
      }
    }
    std::swap(tensor, next);
  }
  // each product of groups counts once per outcome in it: the product of the groups' sizes
  double negative_entropy = 0.0;
  std::vector<Eigen::Index> digit(num_modalities, 0);
  for (Eigen::Index i = 0; i < size; ++i) {
    double multiplicity = 1.0;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      multiplicity *= classes.size[m][static_cast<std::size_t>(digit[m])];
    }
    const double q = (*tensor)[i];
    if (q > 0.0) negative_entropy += multiplicity * q * std::log(q + kLogEpsilon);
    for (std::size_t m = num_modalities; m-- > 0;) {
      if (++digit[m] < dims[m]) break;
      digit[m] = 0;
    }
  }
  return negative_entropy;
}

}  // namespace ecaif::core::layout_internal
