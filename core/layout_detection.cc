#include "core/layout_detection.h"

#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "common/seed.h"

namespace ecaif::core {
namespace {

// Returns a hash of the nonzero entries (row and value bits) of column `col` of `a`.
std::uint64_t ColumnHash(const SparseMatrix& a, Eigen::Index col) {
  std::uint64_t h = common::Splitmix64(static_cast<std::uint64_t>(a.rows()));
  for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
    if (it.value() == 0.0) continue;
    std::uint64_t bits = 0;
    const double value = it.value();
    std::memcpy(&bits, &value, sizeof bits);
    h = common::Splitmix64(h ^ static_cast<std::uint64_t>(it.row()));
    h = common::Splitmix64(h ^ bits);
  }
  return h;
}

// Returns per column of `a` an id, equal for exactly the columns with equal nonzero entries
// (ids count up from 0 in order of first appearance).
std::vector<int> ColumnIds(const SparseMatrix& a) {
  std::vector<int> ids(static_cast<std::size_t>(a.cols()));
  std::vector<Eigen::Index> representative;  // [id]: the first column with that id
  std::unordered_map<std::uint64_t, std::vector<int>> ids_of_hash;
  for (Eigen::Index col = 0; col < a.cols(); ++col) {
    std::vector<int>& candidates = ids_of_hash[ColumnHash(a, col)];
    int id = -1;
    for (int candidate : candidates) {
      if (SameNonzeroColumns(a, col, a, representative[static_cast<std::size_t>(candidate)])) {
        id = candidate;
        break;
      }
    }
    if (id < 0) {
      id = static_cast<int>(representative.size());
      representative.push_back(col);
      candidates.push_back(id);
    }
    ids[static_cast<std::size_t>(col)] = id;
  }
  return ids;
}

// Returns the prime factors of n, with multiplicity, in increasing order.
std::vector<std::size_t> PrimeFactors(std::size_t n) {
  std::vector<std::size_t> factors;
  for (std::size_t p = 2; p * p <= n; ++p) {
    while (n % p == 0) {
      factors.push_back(p);
      n /= p;
    }
  }
  if (n > 1) factors.push_back(n);
  return factors;
}

// True when g[q] == g[q % period] for every q (period divides g.size()).
bool HasPeriod(const std::vector<int>& g, std::size_t period) {
  for (std::size_t q = period; q < g.size(); ++q) {
    if (g[q] != g[q % period]) return false;
  }
  return true;
}

// Returns the smallest period of g among the divisors of g.size(). The periods that divide the
// length are the multiples of the smallest one, so dividing the length by each prime factor
// while the quotient stays a period reaches it.
std::size_t SmallestPeriod(const std::vector<int>& g) {
  std::size_t period = g.size();
  for (std::size_t p : PrimeFactors(g.size())) {
    if (period % p == 0 && HasPeriod(g, period / p)) period /= p;
  }
  return period;
}

}  // namespace

std::optional<std::vector<int>> DetectComponentSizes(const GenerativeModel& model) {
  const std::size_t num_modalities = model.A.size();
  const std::size_t num_states = NumJointStates(model.num_states);
  if (num_modalities == 0 || num_states == 0) return std::nullopt;
  std::vector<int> sizes(num_modalities, 1);
  std::size_t stride = 1;  // the product of the later modalities' digit sizes
  for (std::size_t m = num_modalities; m-- > 0;) {
    const std::vector<int> ids = ColumnIds(model.A[m]);
    if (ids.size() != num_states) return std::nullopt;
    // the column must not change with the lower digits
    for (std::size_t s = 0; s < num_states; ++s) {
      if (ids[s] != ids[s - s % stride]) return std::nullopt;
    }
    // the digit: the smallest period of the columns along the rest of the joint index
    const std::size_t rest = num_states / stride;
    std::vector<int> along(rest);
    for (std::size_t q = 0; q < rest; ++q) along[q] = ids[q * stride];
    const std::size_t size = m == 0 ? rest : SmallestPeriod(along);
    sizes[m] = static_cast<int>(size);
    stride *= size;
  }
  return sizes;
}

std::shared_ptr<const ComponentLayout> DetectComponentLayout(const GenerativeModel& model,
                                                             std::size_t max_entries) {
  const std::optional<std::vector<int>> sizes = DetectComponentSizes(model);
  if (!sizes) return nullptr;
  std::size_t entries = 0;
  for (std::size_t m = 0; m < sizes->size(); ++m) {
    entries += static_cast<std::size_t>(model.num_obs[m]) * static_cast<std::size_t>((*sizes)[m]);
    if (entries > max_entries) return nullptr;
  }
  return MakeComponentLayout(model, *sizes);
}

}  // namespace ecaif::core
