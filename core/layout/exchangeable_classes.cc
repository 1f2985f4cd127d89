// The representatives of the outcome classes (core/layout/info_gain_paths.h): when every a_m
// has a uniform off-diagonal, two values of component m whose slices of the belief are equal
// (the same probability at every value of the other components) can be swapped without
// changing the belief, and so without changing its predicted joint outcome distribution: the
// classes of such values hold equal probabilities, whose logarithms the outcome-class path
// computes once. Slices are compared by an order-independent hash; the outcome-class path
// checks every reuse bit for bit, so a collision only costs a logarithm.
#include <cstddef>
#include <cstdint>
#include <cstring>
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
  std::uint64_t z = (bits ^ (rest * 0xc2b2ae3d27d4eb4fULL)) * 0x9e3779b97f4a7c15ULL;
  return z ^ (z >> 29);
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

}  // namespace

void FindClassRepresentatives(const ComponentLayout& layout, const JointSupport& joint,
                              double threshold, const OutcomeClasses& classes,
                              ClassRepresentatives& representatives) {
  const std::size_t num_modalities = layout.sizes.size();
  thread_local std::vector<std::vector<std::uint64_t>> signature;
  thread_local std::vector<std::vector<int>> count;
  SliceSignatures(layout, joint, threshold, signature, count);
  representatives.of.resize(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    const std::vector<int>& values = classes.values[m];
    const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
    std::vector<int>& of = representatives.of[m];
    // the named values' classes, then the class of all the other values (its own)
    of.resize(values.size() + 1);
    for (std::size_t c = 0; c < values.size(); ++c) {
      const auto v = static_cast<std::size_t>(values[c]);
      of[c] = static_cast<int>(c);
      for (std::size_t e = 0; e < c; ++e) {
        const auto w = static_cast<std::size_t>(values[e]);
        if (of[e] == static_cast<int>(e) && signature[m][w] == signature[m][v] &&
            count[m][w] == count[m][v] &&
            diagonal[static_cast<Eigen::Index>(w)] == diagonal[static_cast<Eigen::Index>(v)]) {
          of[c] = static_cast<int>(e);
          break;
        }
      }
    }
    of[values.size()] = static_cast<int>(values.size());
  }
}

}  // namespace ecaif::core::layout_internal
