#include "core/generative_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/component_layout.h"

namespace ecaif::core {
namespace {

// Throws std::invalid_argument with the pieces of `parts` streamed together.
template <typename... Parts>
[[noreturn]] void Fail(const Parts&... parts) {
  std::ostringstream message;
  (message << ... << parts);
  throw std::invalid_argument(message.str());
}

// Checks that every column of `m` is a finite, non-negative distribution.
void ValidateColumns(const SparseMatrix& m, const std::string& name, double tolerance) {
  for (int col = 0; col < m.outerSize(); ++col) {
    double total = 0.0;
    for (SparseMatrix::InnerIterator it(m, col); it; ++it) {
      if (!std::isfinite(it.value()) || it.value() < 0.0) {
        Fail(name, ": entry (", it.row(), ", ", col, ") is ", it.value(),
             ", expected a finite probability >= 0");
      }
      total += it.value();
    }
    if (std::abs(total - 1.0) > tolerance) {
      Fail(name, ": column ", col, " sums to ", total, ", expected 1 (within ", tolerance, ")");
    }
  }
}

// Checks that `v` is a finite, non-negative distribution of `size` entries.
void ValidateDistribution(const Eigen::VectorXd& v, Eigen::Index size, const std::string& name,
                          double tolerance) {
  if (v.size() != size) Fail(name, ": has ", v.size(), " entries, expected ", size);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] < 0.0) {
      Fail(name, ": entry ", i, " is ", v[i], ", expected a finite probability >= 0");
    }
  }
  if (std::abs(v.sum() - 1.0) > tolerance) {
    Fail(name, ": sums to ", v.sum(), ", expected 1 (within ", tolerance, ")");
  }
}

// Checks that `p` holds the concentrations of `array` (GenerativeModel::pA, pB): the same
// stored pattern, entries finite and >= 0, positive exactly where `array`'s are, and `array`
// equal to `p` with every column divided by its sum, within `tolerance`.
void ValidateConcentrations(const SparseMatrix& array, const SparseMatrix& p,
                            const std::string& name, const std::string& array_name,
                            double tolerance) {
  if (p.rows() != array.rows() || p.cols() != array.cols()) {
    Fail(name, ": is ", p.rows(), " x ", p.cols(), ", expected ", array.rows(), " x ", array.cols(),
         " (as ", array_name, ")");
  }
  for (Eigen::Index col = 0; col < p.outerSize(); ++col) {
    double total = 0.0;
    SparseMatrix::InnerIterator a(array, col);
    for (SparseMatrix::InnerIterator it(p, col); it; ++it, ++a) {
      if (!a || a.row() != it.row()) {
        Fail(name, ": column ", col, " stores entries other than ", array_name,
             "'s, expected the pattern of ", array_name);
      }
      if (!std::isfinite(it.value()) || it.value() < 0.0) {
        Fail(name, ": entry (", it.row(), ", ", col, ") is ", it.value(),
             ", expected a finite concentration >= 0");
      }
      if ((it.value() > 0.0) != (a.value() > 0.0)) {
        Fail(name, ": entry (", it.row(), ", ", col, ") is ", it.value(), " where ", array_name,
             " is ", a.value(), ", expected both positive or both 0");
      }
      total += it.value();
    }
    if (a) {
      Fail(name, ": column ", col, " stores entries other than ", array_name,
           "'s, expected the pattern of ", array_name);
    }
    for (SparseMatrix::InnerIterator it(p, col), x(array, col); it; ++it, ++x) {
      const double normalised = it.value() / total;
      if (std::abs(normalised - x.value()) > tolerance) {
        Fail(array_name, ": entry (", it.row(), ", ", col, ") is ", x.value(), ", expected ",
             normalised, " (", name, " normalised, within ", tolerance, ")");
      }
    }
  }
}

// Checks that the vector `p` holds the concentrations of the distribution `d` (pD).
void ValidateVectorConcentrations(const Eigen::VectorXd& d, const Eigen::VectorXd& p,
                                  const std::string& name, const std::string& array_name,
                                  double tolerance) {
  if (p.size() != d.size()) Fail(name, ": has ", p.size(), " entries, expected ", d.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i]) || p[i] < 0.0) {
      Fail(name, ": entry ", i, " is ", p[i], ", expected a finite concentration >= 0");
    }
    if ((p[i] > 0.0) != (d[i] > 0.0)) {
      Fail(name, ": entry ", i, " is ", p[i], " where ", array_name, " is ", d[i],
           ", expected both positive or both 0");
    }
  }
  const double total = p.sum();
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (std::abs(p[i] / total - d[i]) > tolerance) {
      Fail(array_name, ": entry ", i, " is ", d[i], ", expected ", p[i] / total, " (", name,
           " normalised, within ", tolerance, ")");
    }
  }
}

// Checks the optional concentrations pA, pB and pD of a model whose A, B and D are valid.
void ValidateAllConcentrations(const GenerativeModel& model, double tolerance) {
  if (!model.pA.empty()) {
    if (model.pA.size() != model.A.size()) {
      Fail("pA: has ", model.pA.size(), " modalities, expected ", model.A.size(), " (or none)");
    }
    for (std::size_t m = 0; m < model.pA.size(); ++m) {
      const std::string index = "[" + std::to_string(m) + "]";
      ValidateConcentrations(model.A[m], model.pA[m], "pA" + index, "A" + index, tolerance);
    }
  }
  if (!model.pB.empty()) {
    if (model.pB.size() != model.B.size()) {
      Fail("pB: has ", model.pB.size(), " factors, expected ", model.B.size(), " (or none)");
    }
    for (std::size_t f = 0; f < model.pB.size(); ++f) {
      if (model.pB[f].size() != model.B[f].size()) {
        Fail("pB[", f, "]: has ", model.pB[f].size(), " controls, expected ", model.B[f].size());
      }
      for (std::size_t u = 0; u < model.pB[f].size(); ++u) {
        const std::string index = "[" + std::to_string(f) + "][" + std::to_string(u) + "]";
        ValidateConcentrations(model.B[f][u], model.pB[f][u], "pB" + index, "B" + index, tolerance);
      }
    }
  }
  if (!model.pD.empty()) {
    if (model.pD.size() != model.D.size()) {
      Fail("pD: has ", model.pD.size(), " factors, expected ", model.D.size(), " (or none)");
    }
    for (std::size_t f = 0; f < model.pD.size(); ++f) {
      const std::string index = "[" + std::to_string(f) + "]";
      ValidateVectorConcentrations(model.D[f], model.pD[f], "pD" + index, "D" + index, tolerance);
    }
  }
}

}  // namespace

int NumControls(const GenerativeModel& model, int f) {
  return static_cast<int>(model.B[static_cast<std::size_t>(f)].size());
}

std::vector<int> NumControls(const GenerativeModel& model) {
  std::vector<int> counts;
  counts.reserve(model.B.size());
  for (const auto& b : model.B) counts.push_back(static_cast<int>(b.size()));
  return counts;
}

std::size_t NumJointStates(const std::vector<int>& num_states) {
  std::size_t total = 1;
  for (int n : num_states) total *= static_cast<std::size_t>(n);
  return total;
}

std::size_t FlatIndex(const std::vector<int>& num_states, const std::vector<int>& tuple) {
  std::size_t flat = 0;
  for (std::size_t f = 0; f < num_states.size(); ++f) {
    flat = flat * static_cast<std::size_t>(num_states[f]) + static_cast<std::size_t>(tuple[f]);
  }
  return flat;
}

std::vector<int> StateTuple(const std::vector<int>& num_states, std::size_t flat) {
  std::vector<int> tuple(num_states.size());
  for (std::size_t f = num_states.size(); f-- > 0;) {
    const auto n = static_cast<std::size_t>(num_states[f]);
    tuple[f] = static_cast<int>(flat % n);
    flat /= n;
  }
  return tuple;
}

Eigen::VectorXd JointBelief(const Belief& qs) {
  Eigen::VectorXd joint = qs.at(0);
  for (std::size_t f = 1; f < qs.size(); ++f) {
    Eigen::VectorXd next(joint.size() * qs[f].size());
    for (Eigen::Index i = 0; i < joint.size(); ++i) {
      next.segment(i * qs[f].size(), qs[f].size()) = joint[i] * qs[f];
    }
    joint = std::move(next);
  }
  return joint;
}

void ValidateModel(const GenerativeModel& model, double tolerance) {
  const std::size_t num_factors = model.num_states.size();
  const std::size_t num_modalities = model.num_obs.size();
  if (num_factors == 0) Fail("model: num_states is empty, expected at least one factor");
  if (num_modalities == 0) Fail("model: num_obs is empty, expected at least one modality");
  for (std::size_t f = 0; f < num_factors; ++f) {
    if (model.num_states[f] < 1) {
      Fail("model: num_states[", f, "] is ", model.num_states[f], ", expected >= 1");
    }
  }
  for (std::size_t m = 0; m < num_modalities; ++m) {
    if (model.num_obs[m] < 1)
      Fail("model: num_obs[", m, "] is ", model.num_obs[m], ", expected >= 1");
  }
  const auto joint = static_cast<Eigen::Index>(NumJointStates(model.num_states));

  if (model.A.size() != num_modalities) {
    Fail("A: has ", model.A.size(), " modalities, expected ", num_modalities);
  }
  for (std::size_t m = 0; m < num_modalities; ++m) {
    const std::string name = "A[" + std::to_string(m) + "]";
    if (model.A[m].rows() != model.num_obs[m] || model.A[m].cols() != joint) {
      Fail(name, ": is ", model.A[m].rows(), " x ", model.A[m].cols(), ", expected ",
           model.num_obs[m], " x ", joint, " (observations x joint states)");
    }
    ValidateColumns(model.A[m], name, tolerance);
  }

  if (model.B.size() != num_factors)
    Fail("B: has ", model.B.size(), " factors, expected ", num_factors);
  for (std::size_t f = 0; f < num_factors; ++f) {
    if (model.B[f].empty()) Fail("B[", f, "]: has no controls, expected at least one");
    for (std::size_t u = 0; u < model.B[f].size(); ++u) {
      const std::string name = "B[" + std::to_string(f) + "][" + std::to_string(u) + "]";
      const int n = model.num_states[f];
      if (model.B[f][u].rows() != n || model.B[f][u].cols() != n) {
        Fail(name, ": is ", model.B[f][u].rows(), " x ", model.B[f][u].cols(), ", expected ", n,
             " x ", n);
      }
      ValidateColumns(model.B[f][u], name, tolerance);
    }
  }

  if (model.C.size() != num_modalities)
    Fail("C: has ", model.C.size(), " modalities, expected ", num_modalities);
  for (std::size_t m = 0; m < num_modalities; ++m) {
    if (model.C[m].size() != model.num_obs[m]) {
      Fail("C[", m, "]: has ", model.C[m].size(), " entries, expected ", model.num_obs[m]);
    }
    for (Eigen::Index i = 0; i < model.C[m].size(); ++i) {
      if (!std::isfinite(model.C[m][i]))
        Fail("C[", m, "]: entry ", i, " is ", model.C[m][i], ", expected a finite number");
    }
  }

  if (model.D.size() != num_factors)
    Fail("D: has ", model.D.size(), " factors, expected ", num_factors);
  for (std::size_t f = 0; f < num_factors; ++f) {
    ValidateDistribution(model.D[f], model.num_states[f], "D[" + std::to_string(f) + "]",
                         tolerance);
  }

  for (Eigen::Index i = 0; i < model.E.size(); ++i) {
    if (!std::isfinite(model.E[i]) || model.E[i] < 0.0) {
      Fail("E: entry ", i, " is ", model.E[i], ", expected a finite probability >= 0");
    }
  }
  ValidateAllConcentrations(model, tolerance);
  if (model.layout) ValidateLayout(model, *model.layout);
}

void ValidateObservation(const GenerativeModel& model, const Observation& obs) {
  if (obs.size() != model.num_obs.size()) {
    Fail("observation: has ", obs.size(), " modalities, expected ", model.num_obs.size());
  }
  for (std::size_t m = 0; m < obs.size(); ++m) {
    if (obs[m] != kMissingObservation && (obs[m] < 0 || obs[m] >= model.num_obs[m])) {
      Fail("observation: modality ", m, " is ", obs[m], ", expected 0..", model.num_obs[m] - 1,
           " or missing");
    }
  }
}

SparseMatrix ToSparse(const Eigen::MatrixXd& dense) {
  SparseMatrix sparse = dense.sparseView(1.0, 0.0);
  sparse.makeCompressed();
  return sparse;
}

SparseMatrix MakeOnPattern(const SparseMatrix& pattern, const SparseMatrix& values) {
  if (values.rows() != pattern.rows() || values.cols() != pattern.cols()) {
    Fail("concentrations: are ", values.rows(), " x ", values.cols(), ", expected ", pattern.rows(),
         " x ", pattern.cols());
  }
  SparseMatrix result = pattern;
  result.makeCompressed();
  for (Eigen::Index col = 0; col < values.outerSize(); ++col) {
    // both columns in increasing row order: a merge
    SparseMatrix::InnerIterator target(result, col);
    for (SparseMatrix::InnerIterator it(values, col); it; ++it) {
      for (; target && target.row() < it.row(); ++target) target.valueRef() = 0.0;
      if (target && target.row() == it.row()) {
        target.valueRef() = it.value();
        ++target;
      } else if (it.value() != 0.0) {
        Fail("concentrations: entry (", it.row(), ", ", col, ") is ", it.value(),
             " where the array stores no entry, expected 0");
      }
    }
    for (; target; ++target) target.valueRef() = 0.0;
  }
  return result;
}

bool SameNonzeroColumns(const SparseMatrix& a, Eigen::Index a_col, const SparseMatrix& b,
                        Eigen::Index b_col) {
  SparseMatrix::InnerIterator x(a, a_col);
  SparseMatrix::InnerIterator y(b, b_col);
  while (true) {
    while (x && x.value() == 0.0) ++x;
    while (y && y.value() == 0.0) ++y;
    if (!x || !y) return !x && !y;
    if (x.row() != y.row() || x.value() != y.value()) return false;
    ++x;
    ++y;
  }
}

}  // namespace ecaif::core
