// The component layout's fast paths (core/component_layout.h). Longer than this project's
// ~500-line guide on purpose: the general and the dense scoring share the private contraction
// and threshold kernels below, and splitting the file would make those kernels a header of
// their own for no second user.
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

// Returns true when column `col` of `a` and column `k` of `compact` hold the same nonzero
// entries at the same rows, bit for bit.
bool SameColumn(const SparseMatrix& a, Eigen::Index col, const SparseMatrix& compact,
                Eigen::Index k) {
  SparseMatrix::InnerIterator x(a, col);
  SparseMatrix::InnerIterator y(compact, k);
  while (true) {
    while (x && x.value() == 0.0) ++x;
    while (y && y.value() == 0.0) ++y;
    if (!x || !y) return !x && !y;
    if (x.row() != y.row() || x.value() != y.value()) return false;
    ++x;
    ++y;
  }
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

// Returns sum_i x_i log(x_i + 1e-16) over all of `x` (zeros add exactly 0), vectorised.
double NegativeEntropyDense(const Eigen::VectorXd& x) { return SumXLogX(x.data(), x.size()); }

// Returns a per-thread buffer of `size` doubles, all zero.
Eigen::VectorXd& ZeroScratch(int which, Eigen::Index size) {
  thread_local Eigen::VectorXd buffers[3];
  Eigen::VectorXd& buffer = buffers[which];
  buffer.setZero(size);
  return buffer;
}

// Returns true when contracting along axis m is cheaper through the split of a_m into a
// row-constant part and a sparse remainder than as a dense product.
bool UseSplit(const ComponentLayout& layout, std::size_t m) {
  return 2 * (2 + layout.max_remainder_nonzeros[m]) < layout.likelihood[m].rows() ||
         layout.max_remainder_nonzeros[m] == 0;
}

// Returns the operations per input entry of contracting along axis m.
double AxisCost(const ComponentLayout& layout, std::size_t m) {
  return UseSplit(layout, m) ? 2.0 + layout.max_remainder_nonzeros[m]
                             : static_cast<double>(layout.likelihood[m].rows());
}

// Contracts axis m of a C-order tensor, viewed as blocks (pre, c, post), with a_m = constant
// 1^T + diag(diagonal) (square): y = constant * (sum over the axis) + diagonal .* x. `total`
// holds post entries. Loops over the post entries of a block, which the caller pads to a
// multiple of 4.
ECAIF_VECTOR_CLONES
void ContractDiagonalBlocks(const double* __restrict in, double* __restrict out,
                            double* __restrict total, Eigen::Index pre, Eigen::Index c,
                            Eigen::Index post, const double* constant, const double* diagonal) {
  for (Eigen::Index p = 0; p < pre; ++p) {
    const double* x = in + p * c * post;
    double* y = out + p * c * post;
    for (Eigen::Index r = 0; r < post; ++r) total[r] = x[r];
    for (Eigen::Index k = 1; k < c; ++k) {
      const double* xk = x + k * post;
      for (Eigen::Index r = 0; r < post; ++r) total[r] += xk[r];
    }
    for (Eigen::Index o = 0; o < c; ++o) {
      const double a = constant[o];
      const double d = diagonal[o];
      const double* xo = x + o * post;
      double* yo = y + o * post;
      for (Eigen::Index r = 0; r < post; ++r) yo[r] = a * total[r] + d * xo[r];
    }
  }
}

// Contracts axis m of the C-order tensor `in` of shape `dims` with a_m (num_obs x dims[m]) into
// `out` (shape dims with dims[m] replaced by num_obs), dense or sparse by a_m's density; `sum`
// is a buffer.
void ContractAxis(const ComponentLayout& layout, std::size_t m, const std::vector<int>& dims,
                  const Eigen::VectorXd& in, Eigen::VectorXd& out, Eigen::VectorXd& sum) {
  Eigen::Index pre = 1;
  for (std::size_t j = 0; j < m; ++j) pre *= dims[j];
  Eigen::Index post = 1;
  for (std::size_t j = m + 1; j < dims.size(); ++j) post *= dims[j];
  const Eigen::Index c = dims[m];
  const Eigen::Index n = layout.likelihood[m].rows();
  out.setZero(pre * n * post);
  if (!UseSplit(layout, m)) {
    const Eigen::MatrixXd& a = layout.dense_likelihood[m];
    if (post == 1) {
      Eigen::Map<const Eigen::MatrixXd> x(in.data(), c, pre);
      Eigen::Map<Eigen::MatrixXd> y(out.data(), n, pre);
      y.noalias() = a * x;
      return;
    }
    for (Eigen::Index p = 0; p < pre; ++p) {
      Eigen::Map<const Eigen::MatrixXd> x(in.data() + p * c * post, post, c);
      Eigen::Map<Eigen::MatrixXd> y(out.data() + p * n * post, post, n);
      y.noalias() = x * a.transpose();
    }
    return;
  }
  // a_m = row_constant 1^T + remainder: the constant part needs the sum over the axis only
  const Eigen::VectorXd& constant = layout.row_constant[m];
  const bool has_constant = constant.cwiseAbs().maxCoeff() > 0.0;
  const SparseMatrix& remainder = layout.remainder[m];
  if (post == 1) {
    // the last axis: plain loops over each run of c entries
    for (Eigen::Index p = 0; p < pre; ++p) {
      const double* x = in.data() + p * c;
      double* y = out.data() + p * n;
      if (has_constant) {
        double total = 0.0;
        for (Eigen::Index k = 0; k < c; ++k) total += x[k];
        for (Eigen::Index o = 0; o < n; ++o) y[o] = constant[o] * total;
      }
      for (Eigen::Index k = 0; k < c; ++k) {
        for (SparseMatrix::InnerIterator it(remainder, k); it; ++it)
          y[it.row()] += it.value() * x[k];
      }
    }
    return;
  }
  sum.resize(post);
  for (Eigen::Index p = 0; p < pre; ++p) {
    const double* x_block = in.data() + p * c * post;
    double* y_block = out.data() + p * n * post;
    if (has_constant) {
      Eigen::Map<const Eigen::MatrixXd> x(x_block, post, c);
      sum.noalias() = x.rowwise().sum();
      for (Eigen::Index o = 0; o < n; ++o) {
        if (constant[o] != 0.0) {
          Eigen::Map<Eigen::VectorXd>(y_block + o * post, post) = constant[o] * sum;
        }
      }
    }
    for (Eigen::Index k = 0; k < c; ++k) {
      const double* x = x_block + k * post;
      for (SparseMatrix::InnerIterator it(remainder, k); it; ++it) {
        double* y = y_block + it.row() * post;
        const double v = it.value();
        for (Eigen::Index r = 0; r < post; ++r) y[r] += v * x[r];
      }
    }
  }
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

// Contracts axis m of the C-order tensor `in` of shape `dims` with a_m = row_constant 1^T +
// diag(remainder_diagonal[m]) (non-empty) into `out`: y = row_constant * (sum over the axis)
// + diagonal .* x, a few vectorised passes; `sum` is a buffer.
ECAIF_VECTOR_CLONES
void ContractDiagonalAxis(const ComponentLayout& layout, std::size_t m,
                          const std::vector<int>& dims, const Eigen::VectorXd& in,
                          Eigen::VectorXd& out, Eigen::VectorXd& sum) {
  Eigen::Index pre = 1;
  for (std::size_t j = 0; j < m; ++j) pre *= dims[j];
  Eigen::Index post = 1;
  for (std::size_t j = m + 1; j < dims.size(); ++j) post *= dims[j];
  const Eigen::Index c = dims[m];
  const double* constant = layout.row_constant[m].data();
  const double* diagonal = layout.remainder_diagonal[m].data();
  out.resize(in.size());
  if (post == 1) {
    // the last axis: runs of c entries
    for (Eigen::Index p = 0; p < pre; ++p) {
      const double* x = in.data() + p * c;
      double* y = out.data() + p * c;
      double partial[4] = {0.0, 0.0, 0.0, 0.0};
      Eigen::Index k = 0;
      for (; k + 4 <= c; k += 4) {
        for (int j = 0; j < 4; ++j) partial[j] += x[k + j];
      }
      for (int j = 0; k < c; ++k, ++j) partial[j] += x[k];
      const double total = (partial[0] + partial[1]) + (partial[2] + partial[3]);
      for (Eigen::Index o = 0; o < c; ++o) y[o] = constant[o] * total + diagonal[o] * x[o];
    }
    return;
  }
  sum.resize(post);
  ContractDiagonalBlocks(in.data(), out.data(), sum.data(), pre, c, post, constant, diagonal);
}

// Writes into kept[s] the entries of in[s] above `threshold` (0 elsewhere), sets `any` when
// one is kept, and returns sum_s kept[s] * ell[s], in four running sums of a fixed pattern.
ECAIF_VECTOR_CLONES
double KeepAboveThreshold(const double* in, const double* ell, Eigen::Index n, double threshold,
                          double* kept, bool& any) {
  // per lane: the running sum and the largest entry kept (> 0 exactly when one was kept)
  double sums[4] = {0.0, 0.0, 0.0, 0.0};
  double tops[4] = {0.0, 0.0, 0.0, 0.0};
  Eigen::Index s = 0;
  for (; s + 4 <= n; s += 4) {
    for (int j = 0; j < 4; ++j) {
      const double v = in[s + j] > threshold ? in[s + j] : 0.0;
      kept[s + j] = v;
      sums[j] += v * ell[s + j];
      tops[j] = tops[j] > v ? tops[j] : v;
    }
  }
  for (int j = 0; s < n; ++s, ++j) {
    const double v = in[s] > threshold ? in[s] : 0.0;
    kept[s] = v;
    sums[j] += v * ell[s];
    tops[j] = tops[j] > v ? tops[j] : v;
  }
  any = (tops[0] > 0.0) || (tops[1] > 0.0) || (tops[2] > 0.0) || (tops[3] > 0.0);
  return (sums[0] + sums[1]) + (sums[2] + sums[3]);
}

// Contracts the last axis of a tensor stored as `runs` runs of `stride` entries (a multiple of
// 4; the entries past the axis size are 0, and so are `constant` and `diagonal` there):
// y = constant * (sum of the run) + diagonal .* x, run by run.
ECAIF_VECTOR_CLONES
void ContractDiagonalRuns(const double* __restrict in, double* __restrict out, Eigen::Index runs,
                          Eigen::Index stride, const double* __restrict constant,
                          const double* __restrict diagonal) {
  for (Eigen::Index p = 0; p < runs; ++p) {
    const double* x = in + p * stride;
    double* y = out + p * stride;
    double partial[4] = {0.0, 0.0, 0.0, 0.0};
    for (Eigen::Index k = 0; k < stride; k += 4) {
      for (int j = 0; j < 4; ++j) partial[j] += x[k + j];
    }
    const double total = (partial[0] + partial[1]) + (partial[2] + partial[3]);
    for (Eigen::Index o = 0; o < stride; ++o) y[o] = constant[o] * total + diagonal[o] * x[o];
  }
}

// Returns sum_o qo log(qo + 1e-16) of the predicted joint outcome qo of the flat tensor `kept`
// (the belief above the threshold) when every a_m is a diagonal split (remainder_diagonal
// non-empty): the tensor is copied with its last axis padded to a multiple of 4 and contracted
// axis by axis in vectorised passes.
double DiagonalOutcomeNegativeEntropy(const ComponentLayout& layout, const double* kept,
                                      LayoutScratch& scratch) {
  const std::size_t num_modalities = layout.sizes.size();
  const Eigen::Index last = layout.sizes.back();
  const Eigen::Index stride = (last + 3) / 4 * 4;
  const Eigen::Index runs = layout.expected_log_likelihood.size() / last;
  // `kept` may be scratch.next's data: copy it before resizing that buffer
  scratch.tensor.setZero(runs * stride);
  for (Eigen::Index p = 0; p < runs; ++p) {
    std::copy(kept + p * last, kept + (p + 1) * last, scratch.tensor.data() + p * stride);
  }
  scratch.next.resize(runs * stride);
  double* tensor = scratch.tensor.data();
  double* next = scratch.next.data();
  Eigen::Index pre = 1;
  for (std::size_t m = 0; m + 1 < num_modalities; ++m) {
    const Eigen::Index c = layout.sizes[m];
    const Eigen::Index post = runs * stride / (pre * c);
    scratch.sum.resize(post);
    ContractDiagonalBlocks(tensor, next, scratch.sum.data(), pre, c, post,
                           layout.row_constant[m].data(), layout.remainder_diagonal[m].data());
    std::swap(tensor, next);
    pre *= c;
  }
  scratch.padded_constant.setZero(stride);
  scratch.padded_diagonal.setZero(stride);
  scratch.padded_constant.head(last) = layout.row_constant.back();
  scratch.padded_diagonal.head(last) = layout.remainder_diagonal.back();
  ContractDiagonalRuns(tensor, next, runs, stride, scratch.padded_constant.data(),
                       scratch.padded_diagonal.data());
  return SumXLogX(next, runs * stride);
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

  for (std::size_t m = 0; m < num_modalities; ++m) {
    const SparseMatrix& a = model.A[m];
    if (a.rows() != model.num_obs[m] || static_cast<std::size_t>(a.cols()) != num_states) {
      Fail("layout: A[" + std::to_string(m) + "] is not num_obs x joint states");
    }
    // a_m from the states whose other components are all 0
    std::vector<Eigen::Triplet<double>> triplets;
    for (int k = 0; k < sizes[m]; ++k) {
      const auto col = static_cast<Eigen::Index>(static_cast<std::size_t>(k) * layout->strides[m]);
      for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
        if (it.value() != 0.0) triplets.emplace_back(static_cast<int>(it.row()), k, it.value());
      }
    }
    SparseMatrix compact(model.num_obs[m], sizes[m]);
    compact.setFromTriplets(triplets.begin(), triplets.end());
    compact.makeCompressed();
    for (std::size_t s = 0; s < num_states; ++s) {
      const int k = ComponentValue(*layout, m, s);
      if (!SameColumn(a, static_cast<Eigen::Index>(s), compact, k)) {
        Fail("layout: A[" + std::to_string(m) + "] column " + std::to_string(s) +
             " differs from the column of its component value " + std::to_string(k) + " (state " +
             std::to_string(static_cast<std::size_t>(k) * layout->strides[m]) + "), so modality " +
             std::to_string(m) + " does not read component " + std::to_string(m) + " only");
      }
    }
    for (int k = 0; k < sizes[m]; ++k) {
      layout->max_nonzeros[m] =
          std::max(layout->max_nonzeros[m], static_cast<int>(compact.col(k).nonZeros()));
    }
    layout->dense_likelihood[m] = Eigen::MatrixXd(compact);
    const Eigen::MatrixXd& dense = layout->dense_likelihood[m];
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
    layout->remainder[m] = ToSparse(dense - constant * Eigen::RowVectorXd::Ones(dense.cols()));
    for (int k = 0; k < sizes[m]; ++k) {
      layout->max_remainder_nonzeros[m] =
          std::max(layout->max_remainder_nonzeros[m],
                   static_cast<int>(layout->remainder[m].col(k).nonZeros()));
    }
    layout->remainder_diagonal[m] = RemainderDiagonal(layout->remainder[m]);
    layout->row_constant[m] = std::move(constant);
    layout->likelihood[m] = std::move(compact);
  }

  // the per-state term depends only on the multiset of each modality's column values, so
  // columns with equal sorted values share one class and each class tuple is expanded once
  std::vector<std::vector<std::vector<double>>> class_values(num_modalities);
  std::vector<std::vector<std::size_t>> class_of(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    std::map<std::vector<double>, std::size_t> classes;
    for (int k = 0; k < sizes[m]; ++k) {
      std::vector<double> values = SortedColumnValues(layout->likelihood[m], k);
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
      const std::size_t cls = class_of[m][static_cast<std::size_t>(ComponentValue(*layout, m, s))];
      key = key * class_values[m].size() + cls;
      lists[m] = &class_values[m][cls];
    }
    auto it = by_tuple.find(key);
    if (it == by_tuple.end()) it = by_tuple.emplace(key, NegativeOutcomeEntropy(lists)).first;
    layout->expected_log_likelihood[static_cast<Eigen::Index>(s)] = it->second;
  }
  ValidateLayout(model, *layout);
  return layout;
}

std::vector<Eigen::VectorXd> LayoutPredictObservations(const ComponentLayout& layout,
                                                       const JointSupport& joint) {
  const std::size_t num_modalities = layout.sizes.size();
  std::vector<Eigen::VectorXd> marginals;
  for (int size : layout.sizes) marginals.push_back(Eigen::VectorXd::Zero(size));
  for (const auto& [s, q] : joint) {
    const int* values = layout.values.data() + static_cast<std::size_t>(s) * num_modalities;
    for (std::size_t m = 0; m < num_modalities; ++m) marginals[m][values[m]] += q;
  }
  std::vector<Eigen::VectorXd> qo;
  qo.reserve(num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m)
    qo.emplace_back(layout.likelihood[m] * marginals[m]);
  return qo;
}

// Returns true when a_m is square with one constant in every row and a diagonal remainder (an
// identity, or a noisy identity with the rest spread evenly over the other values): then every
// outcome value that no state of a support has in component m has one probability.
bool HasUniformOffDiagonal(const ComponentLayout& layout, std::size_t m) {
  const Eigen::VectorXd& diagonal = layout.remainder_diagonal[m];
  const Eigen::VectorXd& constant = layout.row_constant[m];
  return diagonal.size() == layout.sizes[m] && constant.size() == diagonal.size() &&
         (constant.array() == constant[0]).all();
}

// The outcome classes of a sparse belief when every a_m has a uniform off-diagonal: per
// modality m, the distinct values of component m among the support states (class 0 ..
// values[m].size() - 1, in order of first appearance) and one class more for every other
// outcome value, which all have the same predicted probability. There are
// prod_m (values[m].size() + 1) classes instead of prod_m num_obs[m] outcomes.
struct OutcomeClasses {
  std::vector<std::vector<int>> values;  // [m]: the support's distinct values of component m
  std::vector<std::vector<int>> slot;    // [m][value]: its class, or -1
};

// Fills `classes` from the states of `joint` above `threshold`; returns the number of classes.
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

// Returns sum_o q(o) log(q(o) + 1e-16) of the predicted joint outcome of the states of `joint`
// above `threshold`, over the outcome classes of `classes` (CountOutcomeClasses; every a_m
// HasUniformOffDiagonal): the belief as a tensor over the support's values, contracted along
// each axis m with a_m restricted to those values plus one row for all the other outcome
// values, each class's term counted as many times as it has outcomes.
double ClassNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                            double threshold, const OutcomeClasses& classes) {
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

double LayoutStatesInfoGain(const ComponentLayout& layout, const JointSupport& joint) {
  const double threshold = InfoGainThreshold();
  const std::size_t num_modalities = layout.sizes.size();
  const auto num_states = static_cast<std::size_t>(layout.expected_log_likelihood.size());

  double expected_log_likelihood = 0.0;
  std::size_t support = 0;
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    expected_log_likelihood += q * layout.expected_log_likelihood[s];
    ++support;
  }
  if (support == 0) return 0.0;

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
    contract += size * AxisCost(layout, m);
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
    uniform = HasUniformOffDiagonal(layout, m);
  }
  if (uniform) {
    thread_local OutcomeClasses classes;
    const double count = CountOutcomeClasses(layout, joint, threshold, classes);
    const double class_work = static_cast<double>(support * num_modalities) + 10.0 * count;
    if (class_work < std::min(direct_work, contract_work)) {
      return expected_log_likelihood - ClassNegativeEntropy(layout, joint, threshold, classes);
    }
  }

  double outcome_negative_entropy = 0.0;
  if (direct <= contract) {
    // every state's joint outcomes as (C-order index over modalities, probability)
    std::vector<std::pair<std::size_t, double>> predicted;
    std::vector<std::pair<std::size_t, double>> outcomes;
    std::vector<std::pair<std::size_t, double>> next;
    for (const auto& [s, q] : joint) {
      if (!(q > threshold)) continue;
      outcomes.assign(1, {0, q});
      for (std::size_t m = 0; m < num_modalities; ++m) {
        const SparseMatrix& a = layout.likelihood[m];
        const int k = layout.values[static_cast<std::size_t>(s) * num_modalities + m];
        next.clear();
        for (const auto& [index, p] : outcomes) {
          for (SparseMatrix::InnerIterator it(a, k); it; ++it) {
            next.emplace_back(
                index * static_cast<std::size_t>(a.rows()) + static_cast<std::size_t>(it.row()),
                p * it.value());
          }
        }
        outcomes.swap(next);
      }
      predicted.insert(predicted.end(), outcomes.begin(), outcomes.end());
    }
    std::sort(predicted.begin(), predicted.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < predicted.size();) {
      double total = 0.0;
      const std::size_t index = predicted[i].first;
      for (; i < predicted.size() && predicted[i].first == index; ++i) total += predicted[i].second;
      if (total > 0.0) outcome_negative_entropy += total * std::log(total + kLogEpsilon);
    }
  } else {
    // the belief above the threshold as a dense tensor, contracted with a_m along axis m
    Eigen::VectorXd* tensor = &ZeroScratch(0, static_cast<Eigen::Index>(num_states));
    for (const auto& [s, q] : joint) {
      if (q > threshold) (*tensor)[s] = q;
    }
    Eigen::VectorXd* next = &ZeroScratch(1, 0);
    thread_local Eigen::VectorXd sum;
    dims = layout.sizes;
    for (std::size_t m = 0; m < num_modalities; ++m) {
      ContractAxis(layout, m, dims, *tensor, *next, sum);
      dims[m] = static_cast<int>(layout.likelihood[m].rows());
      std::swap(tensor, next);
    }
    outcome_negative_entropy = NegativeEntropyDense(*tensor);
  }
  return expected_log_likelihood - outcome_negative_entropy;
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

double LayoutDenseStatesInfoGain(const ComponentLayout& layout, const Eigen::VectorXd& q,
                                 LayoutScratch& scratch) {
  const double threshold = InfoGainThreshold();
  const Eigen::Index num_states = q.size();
  // the belief above the threshold, and its expected log-likelihood, in one pass
  scratch.tensor.resize(num_states);
  const double* in = q.data();
  const double* ell = layout.expected_log_likelihood.data();
  double* kept = scratch.tensor.data();
  bool any = false;
  const double expected_log_likelihood =
      KeepAboveThreshold(in, ell, num_states, threshold, kept, any);
  if (!any) return 0.0;
  bool all_diagonal = true;
  for (const Eigen::VectorXd& diagonal : layout.remainder_diagonal) {
    all_diagonal = all_diagonal && diagonal.size() != 0;
  }
  if (all_diagonal) {
    // the kept belief moves to `next`, as the padded tensor is built in `tensor`
    scratch.tensor.swap(scratch.next);
    return expected_log_likelihood -
           DiagonalOutcomeNegativeEntropy(layout, scratch.next.data(), scratch);
  }
  Eigen::VectorXd* tensor = &scratch.tensor;
  Eigen::VectorXd* next = &scratch.next;
  std::vector<int> dims = layout.sizes;
  for (std::size_t m = 0; m < layout.sizes.size(); ++m) {
    if (layout.remainder_diagonal[m].size() != 0) {
      ContractDiagonalAxis(layout, m, dims, *tensor, *next, scratch.sum);
    } else {
      ContractAxis(layout, m, dims, *tensor, *next, scratch.sum);
    }
    dims[m] = static_cast<int>(layout.likelihood[m].rows());
    std::swap(tensor, next);
  }
  return expected_log_likelihood - NegativeEntropyDense(*tensor);
}

}  // namespace ecaif::core
