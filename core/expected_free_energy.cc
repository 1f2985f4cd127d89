#include "core/expected_free_energy.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/component_layout.h"
#include "core/maths.h"

namespace ecaif::core {

std::vector<Eigen::VectorXd> LogPreferences(const GenerativeModel& model) {
  std::vector<Eigen::VectorXd> log_preferences;
  log_preferences.reserve(model.C.size());
  for (const auto& c : model.C) log_preferences.push_back(LogStable(Softmax(c)));
  return log_preferences;
}

std::vector<Eigen::VectorXd> PredictObservations(const GenerativeModel& model, const Belief& qs) {
  const Eigen::VectorXd joint = JointBelief(qs);
  if (model.layout) {
    JointSupport support;
    support.reserve(static_cast<std::size_t>(joint.size()));
    for (Eigen::Index s = 0; s < joint.size(); ++s) {
      if (joint[s] != 0.0) support.emplace_back(s, joint[s]);
    }
    return LayoutPredictObservations(*model.layout, support);
  }
  std::vector<Eigen::VectorXd> qo;
  qo.reserve(model.A.size());
  for (const auto& a : model.A) qo.emplace_back(a * joint);
  return qo;
}

double ExpectedUtility(const std::vector<Eigen::VectorXd>& qo,
                       const std::vector<Eigen::VectorXd>& log_preferences) {
  double utility = 0.0;
  for (std::size_t m = 0; m < qo.size(); ++m) utility += qo[m].dot(log_preferences[m]);
  return utility;
}

namespace {

// Joint outcome counts up to this sum q(o) in a dense table (512 KB) rather than by sorting.
constexpr std::size_t kDenseOutcomeTable = std::size_t{1} << 16;

// Returns the entries of a dense joint belief above `threshold`, in state order.
JointSupport SupportAbove(const Eigen::VectorXd& joint, double threshold) {
  JointSupport support;
  for (Eigen::Index s = 0; s < joint.size(); ++s) {
    if (joint[s] > threshold) support.emplace_back(s, joint[s]);
  }
  return support;
}

}  // namespace

std::vector<Eigen::VectorXd> PredictObservations(const GenerativeModel& model,
                                                 const JointSupport& joint) {
  if (model.layout) return LayoutPredictObservations(*model.layout, joint);
  std::vector<Eigen::VectorXd> qo;
  qo.reserve(model.A.size());
  for (std::size_t m = 0; m < model.A.size(); ++m) {
    Eigen::VectorXd predicted = Eigen::VectorXd::Zero(model.num_obs[m]);
    for (const auto& [s, q] : joint) {
      for (SparseMatrix::InnerIterator it(model.A[m], s); it; ++it)
        predicted[it.row()] += q * it.value();
    }
    qo.push_back(std::move(predicted));
  }
  return qo;
}

double StatesInfoGain(const GenerativeModel& model, const Belief& qs) {
  // entries at or below exp(-16) contribute nothing, so the sparse form is exact
  return StatesInfoGain(model, SupportAbove(JointBelief(qs), InfoGainThreshold()));
}

double StatesInfoGain(const GenerativeModel& model, const JointSupport& joint) {
  if (model.layout) return LayoutStatesInfoGain(*model.layout, joint);
  const double threshold = InfoGainThreshold();
  const std::size_t num_modalities = model.A.size();

  // the number of joint outcomes (saturating far above any table size)
  std::size_t num_outcomes = 1;
  for (int n : model.num_obs) {
    if (num_outcomes <= (std::size_t{1} << 40)) num_outcomes *= static_cast<std::size_t>(n);
  }
  // with few joint outcomes q(o) is summed in a dense table, else from (index, q p) pairs
  const bool table = num_outcomes <= kDenseOutcomeTable;
  std::vector<double> totals(table ? num_outcomes : 0, 0.0);
  std::vector<char> seen(table ? num_outcomes : 0, 0);

  // joint outcomes as (C-order index over modalities, probability); exact zeros skipped
  std::vector<std::pair<std::size_t, double>> outcomes;
  std::vector<std::pair<std::size_t, double>> next;
  std::vector<std::pair<std::size_t, double>> predicted;  // q(o), accumulated unsorted
  double expected_log_likelihood = 0.0;
  for (const auto& [s, q] : joint) {
    if (!(q > threshold)) continue;
    outcomes.assign(1, {0, 1.0});
    for (std::size_t m = 0; m < num_modalities; ++m) {
      const SparseMatrix& a = model.A[m];
      next.clear();
      for (const auto& [index, p] : outcomes) {
        for (SparseMatrix::InnerIterator it(a, s); it; ++it) {
          next.emplace_back(index * static_cast<std::size_t>(model.num_obs[m]) +
                                static_cast<std::size_t>(it.row()),
                            p * it.value());
        }
      }
      outcomes.swap(next);
    }
    double negative_entropy = 0.0;
    for (const auto& [index, p] : outcomes) {
      negative_entropy += p * std::log(p + threshold);
      if (table) {
        totals[index] += q * p;
        seen[index] = 1;
      } else {
        predicted.emplace_back(index, q * p);
      }
    }
    expected_log_likelihood += q * negative_entropy;
  }

  // subtract the negative entropy of the predicted joint outcome: each outcome's contributions
  // summed in the order they were produced, the outcomes in increasing index order (a table
  // sums them in the same order as the stable sort groups them: the same result bit for bit)
  double outcome_negative_entropy = 0.0;
  if (!table && num_outcomes <= 4 * predicted.size()) {
    // many pairs for the outcomes: a table beats sorting them
    totals.assign(num_outcomes, 0.0);
    seen.assign(num_outcomes, 0);
    for (const auto& [index, p] : predicted) {
      totals[index] += p;
      seen[index] = 1;
    }
  }
  if (!totals.empty()) {
    for (std::size_t index = 0; index < num_outcomes; ++index) {
      if (seen[index] != 0) {
        outcome_negative_entropy += totals[index] * std::log(totals[index] + kLogEpsilon);
      }
    }
    return expected_log_likelihood - outcome_negative_entropy;
  }
  std::stable_sort(predicted.begin(), predicted.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t i = 0; i < predicted.size();) {
    double total = 0.0;
    const std::size_t index = predicted[i].first;
    for (; i < predicted.size() && predicted[i].first == index; ++i) total += predicted[i].second;
    outcome_negative_entropy += total * std::log(total + kLogEpsilon);
  }
  return expected_log_likelihood - outcome_negative_entropy;
}

}  // namespace ecaif::core
