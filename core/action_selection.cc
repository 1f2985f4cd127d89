#include "core/action_selection.h"

#include <stdexcept>

#include "core/check.h"
#include "core/maths.h"

namespace ecaif::core {

const char* SelectionModeName(SelectionMode mode) {
  return mode == SelectionMode::kDeterministic ? "deterministic" : "stochastic";
}

SelectionMode ParseSelectionMode(const std::string& name) {
  if (name == "deterministic") return SelectionMode::kDeterministic;
  if (name == "stochastic") return SelectionMode::kStochastic;
  throw std::invalid_argument("action_selection is '" + name +
                              "', expected 'deterministic' or 'stochastic'");
}

double UniformUnit(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::vector<Eigen::VectorXd> ActionProbabilities(const std::vector<Eigen::VectorXd>& marginals,
                                                 double alpha) {
  std::vector<Eigen::VectorXd> probabilities;
  probabilities.reserve(marginals.size());
  for (const auto& m : marginals) probabilities.push_back(Softmax(alpha * LogStable(m)));
  return probabilities;
}

int ArgMaxFirst(const Eigen::VectorXd& values, double tie_tolerance) {
  ECAIF_DEMAND(values.size() > 0);
  const double max = values.maxCoeff();
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (values[i] >= max - tie_tolerance) return static_cast<int>(i);
  }
  return 0;
}

int SampleIndex(const Eigen::VectorXd& probabilities, Rng& rng) {
  ECAIF_DEMAND(probabilities.size() > 0);
  const double u = UniformUnit(rng);
  double cumulative = 0.0;
  for (Eigen::Index i = 0; i < probabilities.size(); ++i) {
    cumulative += probabilities[i];
    if (u < cumulative) return static_cast<int>(i);
  }
  // rounding left u above the total: take the last entry with any mass
  for (Eigen::Index i = probabilities.size(); i-- > 0;) {
    if (probabilities[i] > 0.0) return static_cast<int>(i);
  }
  return static_cast<int>(probabilities.size() - 1);
}

Action SelectAction(const std::vector<Eigen::VectorXd>& marginals, SelectionMode mode, double alpha,
                    Rng& rng, double tie_tolerance) {
  Action action(marginals.size());
  if (mode == SelectionMode::kDeterministic) {
    for (std::size_t f = 0; f < marginals.size(); ++f)
      action[f] = ArgMaxFirst(marginals[f], tie_tolerance);
    return action;
  }
  const std::vector<Eigen::VectorXd> probabilities = ActionProbabilities(marginals, alpha);
  for (std::size_t f = 0; f < marginals.size(); ++f) action[f] = SampleIndex(probabilities[f], rng);
  return action;
}

}  // namespace ecaif::core
