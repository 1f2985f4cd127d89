#include "core/learning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/check.h"
#include "core/component_layout.h"
#include "core/maths.h"

namespace ecaif::core {
namespace {

// Returns the indices `selected` names, or 0 .. count - 1 when it is nullopt ("all").
std::vector<int> Selected(const std::optional<std::vector<int>>& selected, std::size_t count) {
  if (selected) return *selected;
  std::vector<int> all(count);
  for (std::size_t i = 0; i < count; ++i) all[i] = static_cast<int>(i);
  return all;
}

// Returns the nonzero entries of q as (state, probability) pairs in increasing state order.
std::vector<std::pair<int, double>> Support(const Eigen::VectorXd& q) {
  std::vector<std::pair<int, double>> support;
  for (Eigen::Index s = 0; s < q.size(); ++s) {
    if (q[s] != 0.0) support.emplace_back(static_cast<int>(s), q[s]);
  }
  return support;
}

// Returns the nonzero entries of the joint belief prod_f qs[f] in C order, each the product of
// the factors' entries in factor order (as JointBelief computes it).
JointSupport JointNonzeros(const std::vector<int>& num_states, const Belief& qs) {
  JointSupport joint(1, {0, 1.0});
  JointSupport next;
  for (std::size_t f = 0; f < qs.size(); ++f) {
    const std::vector<std::pair<int, double>> factor = Support(qs[f]);
    next.clear();
    next.reserve(joint.size() * factor.size());
    for (const auto& [index, q] : joint) {
      for (const auto& [s, p] : factor) {
        next.emplace_back(index * num_states[f] + s, f == 0 ? p : q * p);
      }
    }
    joint.swap(next);
  }
  return joint;
}

// Sets column `col` of `array` to column `col` of `p` divided by its sum (pymdp norm_dist: the
// sum over axis 0 in row order). Both share one stored pattern.
void NormaliseColumn(const SparseMatrix& p, Eigen::Index col, SparseMatrix& array) {
  double total = 0.0;
  for (SparseMatrix::InnerIterator it(p, col); it; ++it) total += it.value();
  SparseMatrix::InnerIterator a(array, col);
  for (SparseMatrix::InnerIterator it(p, col); it; ++it, ++a) a.valueRef() = it.value() / total;
}

// Adds `count` to entry (row, col) of `p` where `array` (p's array, same pattern) stores a
// positive entry, and then sets column `col` of `array` to p's column divided by its sum (as
// NormaliseColumn); returns false and changes nothing where `array` stores no positive entry.
bool AddCountAndNormalise(SparseMatrix& p, SparseMatrix& array, Eigen::Index row, Eigen::Index col,
                          double count) {
  bool added = false;
  double total = 0.0;
  SparseMatrix::InnerIterator a(array, col);
  for (SparseMatrix::InnerIterator it(p, col); it; ++it, ++a) {
    if (it.row() == row) {
      if (!(a.value() > 0.0)) return false;
      it.valueRef() += count;
      added = true;
    }
    total += it.value();
  }
  if (!added) return false;
  SparseMatrix::InnerIterator out(array, col);
  for (SparseMatrix::InnerIterator it(p, col); it; ++it, ++out) out.valueRef() = it.value() / total;
  return true;
}

// Returns true when column `col` of A[m] equals the layout's column for its component value,
// bit for bit at the same rows (zeros aside), so that the layout still describes it.
bool FitsLayout(const ComponentLayout& layout, std::size_t m, const SparseMatrix& a,
                Eigen::Index col) {
  const std::size_t num_components = layout.sizes.size();
  const Eigen::Index k = layout.values[static_cast<std::size_t>(col) * num_components + m];
  return SameNonzeroColumns(a, col, layout.likelihood[m], k);
}

// Throws std::invalid_argument unless every index of `selected` is in 0 .. count - 1.
void CheckIndices(const std::optional<std::vector<int>>& selected, std::size_t count,
                  const char* name, const char* what) {
  if (!selected) return;
  for (int i : *selected) {
    if (i < 0 || static_cast<std::size_t>(i) >= count) {
      throw std::invalid_argument(std::string(name) + ": index " + std::to_string(i) +
                                  " is not a " + what + " (expected 0.." +
                                  std::to_string(count - 1) + ")");
    }
  }
}

// Throws std::invalid_argument unless `rate` is finite and >= 0.
void CheckRate(double rate, const char* name) {
  if (!std::isfinite(rate) || rate < 0.0) {
    throw std::invalid_argument(std::string(name) + " is " + std::to_string(rate) +
                                ", expected a finite rate >= 0");
  }
}

// Returns the masked spm_wnorm of `p` (ParameterWeights) and raises `max_abs` to its largest
// magnitude.
SparseMatrix Weights(const SparseMatrix& p, double& max_abs) {
  SparseMatrix w = p;
  w.makeCompressed();
  for (Eigen::Index col = 0; col < p.outerSize(); ++col) {
    // every row adds 1e-16 to the sum, stored or not
    double total = 0.0;
    Eigen::Index stored = 0;
    for (SparseMatrix::InnerIterator it(p, col); it; ++it, ++stored) {
      total += it.value() + kLogEpsilon;
    }
    total += static_cast<double>(p.rows() - stored) * kLogEpsilon;
    const double norm = 1.0 / total;
    SparseMatrix::InnerIterator out(w, col);
    for (SparseMatrix::InnerIterator it(p, col); it; ++it, ++out) {
      out.valueRef() = it.value() > 0.0 ? norm - 1.0 / (it.value() + kLogEpsilon) : 0.0;
      max_abs = std::max(max_abs, std::abs(out.value()));
    }
  }
  return w;
}

}  // namespace

void ValidateLearningOptions(const GenerativeModel& model, const LearningOptions& options) {
  CheckRate(options.lr_pA, "lr_pA");
  CheckRate(options.lr_pB, "lr_pB");
  CheckRate(options.lr_pD, "lr_pD");
  CheckIndices(options.modalities_to_learn, model.num_obs.size(), "modalities_to_learn",
               "modality");
  CheckIndices(options.factors_to_learn, model.num_states.size(), "factors_to_learn", "factor");
}

void UpdateA(GenerativeModel& model, const Observation& obs, const Belief& qs,
             const LearningOptions& options) {
  if (model.pA.empty()) return;
  ECAIF_DEMAND(obs.size() == model.A.size() && qs.size() == model.num_states.size());
  const JointSupport joint = JointNonzeros(model.num_states, qs);
  bool layout_fits = true;
  for (int modality : Selected(options.modalities_to_learn, model.A.size())) {
    const auto m = static_cast<std::size_t>(modality);
    ECAIF_DEMAND(m < model.pA.size());
    if (obs[m] == kMissingObservation) continue;
    SparseMatrix& p = model.pA[m];
    SparseMatrix& a = model.A[m];
    for (const auto& [s, q] : joint) {
      // the one-hot observation reaches row obs[m] only; masked where A is 0
      if (!AddCountAndNormalise(p, a, obs[m], s, options.lr_pA * q)) continue;
      if (model.layout && layout_fits) layout_fits = FitsLayout(*model.layout, m, a, s);
    }
  }
  if (!layout_fits) model.layout = nullptr;
}

void UpdateB(GenerativeModel& model, const Belief& qs, const Belief& qs_prev, const Action& action,
             const LearningOptions& options) {
  if (model.pB.empty()) return;
  ECAIF_DEMAND(qs.size() == model.B.size() && qs_prev.size() == model.B.size() &&
               action.size() == model.B.size());
  for (int factor : Selected(options.factors_to_learn, model.B.size())) {
    const auto f = static_cast<std::size_t>(factor);
    ECAIF_DEMAND(f < model.pB.size());
    const auto u = static_cast<std::size_t>(action[f]);
    ECAIF_DEMAND(u < model.pB[f].size() && qs[f].size() == model.num_states[f] &&
                 qs_prev[f].size() == model.num_states[f]);
    SparseMatrix& p = model.pB[f][u];
    SparseMatrix& b = model.B[f][u];
    const Eigen::VectorXd& next = qs[f];
    for (const auto& [s, q_prev] : Support(qs_prev[f])) {
      // the outer product qs (x) qs_prev, masked where B is 0
      bool changed = false;
      SparseMatrix::InnerIterator mask(b, s);
      for (SparseMatrix::InnerIterator it(p, s); it; ++it, ++mask) {
        if (!(mask.value() > 0.0)) continue;
        const double count = next[it.row()] * q_prev;
        if (count == 0.0) continue;
        it.valueRef() += options.lr_pB * count;
        changed = true;
      }
      if (changed) NormaliseColumn(p, s, b);
    }
  }
}

void UpdateD(GenerativeModel& model, const Belief& qs_first, const LearningOptions& options) {
  if (model.pD.empty()) return;
  ECAIF_DEMAND(qs_first.size() == model.pD.size());
  for (int factor : Selected(options.factors_to_learn, model.pD.size())) {
    const auto f = static_cast<std::size_t>(factor);
    ECAIF_DEMAND(f < model.pD.size() && qs_first[f].size() == model.pD[f].size());
    Eigen::VectorXd& p = model.pD[f];
    for (Eigen::Index s = 0; s < p.size(); ++s) {
      if (p[s] > 0.0) p[s] += options.lr_pD * qs_first[f][s];
    }
  }
  // every factor, learned or not
  for (std::size_t f = 0; f < model.pD.size(); ++f) {
    double total = 0.0;
    for (Eigen::Index s = 0; s < model.pD[f].size(); ++s) total += model.pD[f][s];
    model.D[f] = model.pD[f] / total;
  }
}

ParameterWeights MakeParameterWeights(const GenerativeModel& model) {
  ParameterWeights weights;
  for (const SparseMatrix& p : model.pA) {
    double max_abs = 0.0;
    weights.wA.push_back(Weights(p, max_abs));
    weights.max_abs_sum += max_abs;
  }
  for (const std::vector<SparseMatrix>& controls : model.pB) {
    double max_abs = 0.0;
    std::vector<SparseMatrix> per_control;
    per_control.reserve(controls.size());
    for (const SparseMatrix& p : controls) per_control.push_back(Weights(p, max_abs));
    weights.wB.push_back(std::move(per_control));
    weights.max_abs_sum += max_abs;
  }
  return weights;
}

double ParamInfoGainA(const ParameterWeights& weights, const std::vector<Eigen::VectorXd>& qo,
                      const JointSupport& joint) {
  double gain = 0.0;
  for (std::size_t m = 0; m < weights.wA.size(); ++m) {
    // wA[m] contracted with the joint belief: one value per observation
    const SparseMatrix& w = weights.wA[m];
    Eigen::VectorXd contracted = Eigen::VectorXd::Zero(w.rows());
    for (const auto& [s, q] : joint) {
      for (SparseMatrix::InnerIterator it(w, s); it; ++it) contracted[it.row()] += it.value() * q;
    }
    gain -= qo[m].dot(contracted);
  }
  return gain;
}

double ParamInfoGainB(const ParameterWeights& weights, int f, int u,
                      const std::vector<std::pair<int, double>>& prev,
                      const Eigen::VectorXd& next) {
  if (weights.wB.empty()) return 0.0;
  const SparseMatrix& w = weights.wB[static_cast<std::size_t>(f)][static_cast<std::size_t>(u)];
  double gain = 0.0;
  for (const auto& [s, q] : prev) {
    double column = 0.0;
    for (SparseMatrix::InnerIterator it(w, s); it; ++it) column += it.value() * next[it.row()];
    gain -= column * q;
  }
  return gain;
}

double ParamInfoGain(const ParameterWeights& weights, const std::vector<Eigen::VectorXd>& qo,
                     const Belief& prev, const Belief& next, const Action& action) {
  double gain = 0.0;
  if (!weights.wA.empty()) {
    std::vector<int> num_states;
    for (const Eigen::VectorXd& q : next) num_states.push_back(static_cast<int>(q.size()));
    gain += ParamInfoGainA(weights, qo, JointNonzeros(num_states, next));
  }
  for (std::size_t f = 0; f < weights.wB.size(); ++f) {
    gain += ParamInfoGainB(weights, static_cast<int>(f), action[f], Support(prev[f]), next[f]);
  }
  return gain;
}

}  // namespace ecaif::core
