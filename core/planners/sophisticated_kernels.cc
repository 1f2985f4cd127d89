// The fast sophisticated search's per-entry kernels (core/planners/sophisticated_kernels.h).
#include "core/planners/sophisticated_kernels.h"

#include <cstring>

#include "core/maths.h"

namespace ecaif::core::planners {

// Adds to sum_a and sum_b the key terms of the n entries of q (see FastSearch::Hash): each
// entry's bits, or with grid_inverse > 0 its value rounded to the grid (q * grid_inverse to the
// nearest integer, through the 2^52 offset; entries that round to 0 add nothing), mixed with the
// per-state salts and odd multipliers. Branch-free, so that it vectorises; integer sums, so the
// result is the same for every vector width.
ECAIF_VECTOR_CLONES
void KeyLanes(const double* __restrict q, Eigen::Index n, double grid_inverse,
              const std::uint64_t* __restrict salt_a, const std::uint64_t* __restrict salt_b,
              const std::uint64_t* __restrict multiplier_a,
              const std::uint64_t* __restrict multiplier_b, std::uint64_t& sum_a,
              std::uint64_t& sum_b) {
  constexpr double kOffset = 4503599627370496.0;  // 2^52: its ulp is 1
  constexpr std::uint64_t kOffsetBits = 0x4330000000000000ULL;
  const bool grid = grid_inverse > 0.0;
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  for (Eigen::Index s = 0; s < n; ++s) {
    const double value = grid ? q[s] * grid_inverse + kOffset : q[s];
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    if (grid) bits -= kOffsetBits;
    const std::uint64_t keep = grid && bits == 0 ? 0 : ~0ULL;
    a += ((bits ^ salt_a[s]) * multiplier_a[s]) & keep;
    b += (((bits * 0xc2b2ae3d27d4eb4fULL) ^ salt_b[s]) * multiplier_b[s]) & keep;
  }
  sum_a += a;
  sum_b += b;
}

// Writes out[i] = (prefix * row[i] + 1e-16) * (q[i] + 1e-16) for the n entries of a run (the
// unnormalised one-step posterior, the likelihood's earlier modalities in `prefix`) and returns
// their sum, in four running sums of a fixed pattern.
ECAIF_VECTOR_CLONES
double PosteriorRun(const double* __restrict q, const double* __restrict row, double prefix,
                    Eigen::Index n, double* __restrict out) {
  double sums[4] = {0.0, 0.0, 0.0, 0.0};
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int j = 0; j < 4; ++j) {
      const double p = (prefix * row[i + j] + kLogEpsilon) * (q[i + j] + kLogEpsilon);
      out[i + j] = p;
      sums[j] += p;
    }
  }
  for (int j = 0; i < n; ++i, ++j) {
    const double p = (prefix * row[i] + kLogEpsilon) * (q[i] + kLogEpsilon);
    out[i] = p;
    sums[j] += p;
  }
  return (sums[0] + sums[1]) + (sums[2] + sums[3]);
}

// Returns target[s], the state column s of `b` sends all its mass to, when every column of `b`
// has one nonzero entry and it is 1; empty otherwise.
std::vector<int> DeterministicTarget(const SparseMatrix& b) {
  std::vector<int> target(static_cast<std::size_t>(b.cols()), -1);
  for (Eigen::Index col = 0; col < b.outerSize(); ++col) {
    int count = 0;
    for (SparseMatrix::InnerIterator it(b, col); it; ++it) {
      if (it.value() == 0.0) continue;
      if (it.value() != 1.0 || ++count > 1) return {};
      target[static_cast<std::size_t>(col)] = static_cast<int>(it.row());
    }
    if (count != 1) return {};
  }
  return target;
}

std::vector<int> SparseSupport(const Eigen::VectorXd& q) {
  std::vector<int> support;
  const Eigen::Index most = q.size() / 4;
  for (Eigen::Index s = 0; s < q.size(); ++s) {
    if (q[s] == 0.0) continue;
    if (static_cast<Eigen::Index>(support.size()) == most) return {};
    support.push_back(static_cast<int>(s));
  }
  return support;
}

void AddMarginals(const ComponentLayout& layout, const Eigen::VectorXd& joint,
                  std::vector<Eigen::VectorXd>& full, std::vector<Eigen::VectorXd>& kept,
                  std::vector<int>& digits) {
  const double threshold = InfoGainThreshold();
  const std::size_t last = layout.sizes.size() - 1;
  const Eigen::Index run = layout.sizes[last];
  const Eigen::Index runs = joint.size() / run;
  double* full_last = full[last].data();
  double* kept_last = kept[last].data();
  digits.assign(last, 0);
  for (Eigen::Index r = 0; r < runs; ++r) {
    const double* x = joint.data() + r * run;
    double run_full = 0.0;
    double run_kept = 0.0;
    for (Eigen::Index i = 0; i < run; ++i) {
      const double v = x[i];
      const double k = v > threshold ? v : 0.0;
      full_last[i] += v;
      kept_last[i] += k;
      run_full += v;
      run_kept += k;
    }
    for (std::size_t m = last; m-- > 0;) {
      full[m][digits[m]] += run_full;
      kept[m][digits[m]] += run_kept;
    }
    for (std::size_t m = last; m-- > 0;) {
      if (++digits[m] < layout.sizes[m]) break;
      digits[m] = 0;
    }
  }
}

void AddSparseMarginals(const ComponentLayout& layout, const Eigen::VectorXd& joint,
                        const std::vector<int>& support, std::vector<Eigen::VectorXd>& full,
                        std::vector<Eigen::VectorXd>& kept) {
  const double threshold = InfoGainThreshold();
  const std::size_t num_modalities = layout.sizes.size();
  const std::size_t last = num_modalities - 1;
  const int run = layout.sizes[last];
  double* full_last = full[last].data();
  double* kept_last = kept[last].data();
  std::size_t i = 0;
  while (i < support.size()) {
    const int r = support[i] / run;
    double run_full = 0.0;
    double run_kept = 0.0;
    for (; i < support.size() && support[i] / run == r; ++i) {
      const double v = joint[support[i]];
      const double k = v > threshold ? v : 0.0;
      full_last[support[i] % run] += v;
      kept_last[support[i] % run] += k;
      run_full += v;
      run_kept += k;
    }
    // the run's first state holds the values of the components before the last
    const int* values = &layout.values[static_cast<std::size_t>(r) * run * num_modalities];
    for (std::size_t m = last; m-- > 0;) {
      full[m][values[m]] += run_full;
      kept[m][values[m]] += run_kept;
    }
  }
}

}  // namespace ecaif::core::planners
