// The pieces both sophisticated-inference searches share (core/planners/sophisticated_common.h)
// and the public helpers of core/sophisticated.h that are not a search: the per-modality
// information gain and pymdp.legacy's inductive planning.

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/maths.h"
#include "core/planners/common.h"
#include "core/planners/sophisticated_common.h"
#include "core/sophisticated.h"

namespace ecaif::core {

double ModalityInfoGain(const GenerativeModel& model, const Eigen::VectorXd& joint, std::size_t m) {
  const double threshold = InfoGainThreshold();
  const SparseMatrix& a = model.A[m];
  Eigen::VectorXd predicted = Eigen::VectorXd::Zero(model.num_obs[m]);
  double expected_log_likelihood = 0.0;
  bool any = false;
  for (Eigen::Index s = 0; s < joint.size(); ++s) {
    const double q = joint[s];
    if (!(q > threshold)) continue;
    any = true;
    double negative_entropy = 0.0;
    for (SparseMatrix::InnerIterator it(a, s); it; ++it) {
      negative_entropy += it.value() * std::log(it.value() + threshold);
      predicted[it.row()] += q * it.value();
    }
    expected_log_likelihood += q * negative_entropy;
  }
  if (!any) return 0.0;
  return expected_log_likelihood - predicted.dot(LogStable(predicted));
}

std::vector<Eigen::MatrixXd> BackwardsInduction(const GenerativeModel& model, const Belief& H,
                                                double threshold, int depth) {
  if (H.size() != model.num_states.size()) {
    throw std::invalid_argument("inductive planning: H has " + std::to_string(H.size()) +
                                " factors, expected " + std::to_string(model.num_states.size()));
  }
  if (depth < 1) {
    throw std::invalid_argument("inductive planning: ii_depth is " + std::to_string(depth) +
                                ", expected >= 1");
  }
  if (!(threshold >= 0.0 && threshold <= 1.0)) {
    throw std::invalid_argument("inductive planning: ii_threshold is " + std::to_string(threshold) +
                                ", expected a value in [0, 1]");
  }
  std::vector<Eigen::MatrixXd> I;
  for (std::size_t f = 0; f < H.size(); ++f) {
    const int n = model.num_states[f];
    if (H[f].size() != n) {
      throw std::invalid_argument("inductive planning: H[" + std::to_string(f) + "] has " +
                                  std::to_string(H[f].size()) + " entries, expected " +
                                  std::to_string(n));
    }
    // b(s', s) = 1 when some control takes s to s' with probability above the threshold
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
    for (const SparseMatrix& transition : model.B[f]) {
      for (Eigen::Index col = 0; col < transition.outerSize(); ++col) {
        for (SparseMatrix::InnerIterator it(transition, col); it; ++it) {
          if (it.value() > threshold) b(it.row(), col) = 1.0;
        }
      }
    }
    Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(depth, n);
    rows.row(0) = H[f].transpose();
    for (int i = 1; i < depth; ++i) {
      const Eigen::VectorXd reached = b * rows.row(i - 1).transpose();
      for (int s = 0; s < n; ++s) rows(i, s) = reached[s] > 0.1 ? 1.0 : 0.0;
    }
    I.push_back(std::move(rows));
  }
  return I;
}

double InductiveCost(const Belief& qs, const Belief& predicted,
                     const std::vector<Eigen::MatrixXd>& I, double epsilon) {
  double cost = 0.0;
  for (std::size_t f = 0; f < I.size(); ++f) {
    Eigen::Index best = 0;
    qs[f].maxCoeff(&best);  // the first index of the maximum, as numpy's argmax
    for (Eigen::Index i = 0; i < I[f].rows(); ++i) {
      if (I[f](i, best) != 1.0) continue;
      const Eigen::Index row = std::max<Eigen::Index>(i - 1, 0);
      cost += ((1.0 - I[f].row(row).array()) * std::log(epsilon)).matrix().dot(predicted[f]);
      break;
    }
  }
  return cost;
}

namespace planners {

namespace {

// A state whose probability is within this relative distance of the least probable kept one is
// kept with it, so that states of equal probability (up to rounding) are kept or cut together.
constexpr double kTieTolerance = 1e-6;

// Returns `q` cut to its most probable states holding at least 1 - mass of its total (and the
// states tied with the least of them), rescaled to that total; `q` itself when that keeps
// every nonzero state.
Eigen::VectorXd CutTail(const Eigen::VectorXd& q, double mass) {
  std::vector<double> values;
  double total = 0.0;
  for (Eigen::Index s = 0; s < q.size(); ++s) {
    if (q[s] == 0.0) continue;
    values.push_back(q[s]);
    total += q[s];
  }
  if (values.size() <= 1) return q;
  // the largest values in decreasing order until their running sum reaches 1 - mass of the total
  const std::size_t count =
      ShortestPrefixReaching(values, (1.0 - mass) * total, std::greater<>(), [](double v) {
        return v;
      }).first;
  const double floor = values[count - 1] * (1.0 - kTieTolerance);
  Eigen::VectorXd cut = Eigen::VectorXd::Zero(q.size());
  double cut_total = 0.0;
  std::size_t cut_count = 0;
  for (Eigen::Index s = 0; s < q.size(); ++s) {
    if (!(q[s] >= floor)) continue;
    cut[s] = q[s];
    cut_total += q[s];
    ++cut_count;
  }
  if (cut_count == values.size()) return q;
  return cut * (total / cut_total);
}

}  // namespace

void ValidateSophisticated(const GenerativeModel& model, const PlannerOptions& options) {
  const SophisticatedOptions& si = options.si;
  const auto fail = [](const std::string& message) {
    throw std::invalid_argument("sophisticated inference: " + message);
  };
  if (!IsSophisticated(options.kind)) fail("planner is '" + PlannerName(options.kind) + "'");
  if (options.policy_len != 1) {
    fail("policy_len is " + std::to_string(options.policy_len) +
         ", expected 1 (the search plans one action per step; its depth is si_horizon)");
  }
  if (si.horizon < 1) fail("si_horizon is " + std::to_string(si.horizon) + ", expected >= 1");
  if (!(si.policy_prune_threshold >= 0.0 && si.policy_prune_threshold <= 1.0)) {
    fail("si_policy_prune_threshold is " + std::to_string(si.policy_prune_threshold) +
         ", expected a value in [0, 1]");
  }
  if (!(si.state_prune_threshold >= 0.0 && si.state_prune_threshold <= 1.0)) {
    fail("si_state_prune_threshold is " + std::to_string(si.state_prune_threshold) +
         ", expected a value in [0, 1]");
  }
  if (!(si.prune_penalty >= 0.0 && std::isfinite(si.prune_penalty))) {
    fail("si_prune_penalty is " + std::to_string(si.prune_penalty) +
         ", expected a finite value >= 0");
  }
  if (!(options.prune_mass >= 0.0 && options.prune_mass < 1.0)) {
    fail("prune_mass is " + std::to_string(options.prune_mass) + ", expected a value in [0, 1)");
  }
  if (!(si.window >= 1.0)) {
    fail("si_window is " + std::to_string(si.window) + ", expected >= 1");
  }
  if (model.A.size() != model.num_obs.size() || model.B.size() != model.num_states.size()) {
    fail("the model's A or B does not match its sizes");
  }
  if (!si.inductive.empty()) {
    if (si.inductive.size() != model.num_states.size()) {
      fail("inductive planning has " + std::to_string(si.inductive.size()) +
           " matrices, expected one per factor (" + std::to_string(model.num_states.size()) + ")");
    }
    for (std::size_t f = 0; f < si.inductive.size(); ++f) {
      if (si.inductive[f].cols() != model.num_states[f] || si.inductive[f].rows() < 1) {
        fail("inductive planning: I[" + std::to_string(f) + "] has " +
             std::to_string(si.inductive[f].cols()) + " columns, expected " +
             std::to_string(model.num_states[f]));
      }
    }
    if (!(si.inductive_epsilon > 0.0 && si.inductive_epsilon <= 1.0)) {
      fail("the inductive epsilon is " + std::to_string(si.inductive_epsilon) +
           ", expected a value in (0, 1]");
    }
  }
}

double SearchGamma(const PlannerOptions& options) {
  return options.kind == PlannerKind::kSophisticatedPymdp ? 1.0 : options.gamma;
}

Belief NodeBelief(const Belief& qs, const PlannerOptions& options) {
  if (options.kind != PlannerKind::kSophisticated || options.prune_mass == 0.0) return qs;
  Belief cut;
  cut.reserve(qs.size());
  for (const Eigen::VectorXd& factor : qs) cut.push_back(CutTail(factor, options.prune_mass));
  return cut;
}

double SearchThreshold(const Eigen::VectorXd& q, const PlannerOptions& options) {
  if (options.kind == PlannerKind::kSophisticatedPymdp) return options.si.policy_prune_threshold;
  return q.maxCoeff() / options.si.window;
}

std::vector<Action> StepActions(const GenerativeModel& model) {
  const std::vector<int> num_controls = NumControls(model);
  std::vector<Action> actions;
  for (std::size_t a = 0; a < NumJointActions(num_controls); ++a) {
    actions.push_back(JointAction(num_controls, a));
  }
  return actions;
}

PolicyPosterior FinishSophisticated(const GenerativeModel& model, Eigen::VectorXd G,
                                    Eigen::VectorXd q, Eigen::VectorXd utility,
                                    Eigen::VectorXd info_gain) {
  const std::vector<int> num_controls = NumControls(model);
  PolicyPosterior posterior;
  posterior.policies = ConstructPolicies(num_controls, 1);
  posterior.num_policies = posterior.policies.size();
  posterior.first_action_best_G = G;
  posterior.first_action_log_q = q.array().log().matrix();
  posterior.action_marginals.clear();
  for (int n : num_controls) posterior.action_marginals.push_back(Eigen::VectorXd::Zero(n));
  for (std::size_t p = 0; p < posterior.num_policies; ++p) {
    for (std::size_t f = 0; f < num_controls.size(); ++f) {
      posterior.action_marginals[f][posterior.policies[p].at(0, static_cast<int>(f))] +=
          q[static_cast<Eigen::Index>(p)];
    }
  }
  for (auto& marginal : posterior.action_marginals) marginal /= marginal.sum();
  posterior.G = std::move(G);
  posterior.q_pi = std::move(q);
  posterior.utility = std::move(utility);
  posterior.info_gain = std::move(info_gain);
  return posterior;
}

}  // namespace planners

}  // namespace ecaif::core
