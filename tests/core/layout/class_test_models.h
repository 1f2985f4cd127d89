#pragma once

// Models and beliefs for the tests of the outcome-class path (tests/core/layout/): one-factor
// models with noisy-identity A, and beliefs symmetric in random groups of values or not.

#include <random>
#include <string>
#include <vector>

#include "core/component_layout.h"
#include "core/expected_free_energy.h"
#include "core/generative_model.h"
#include "core/maths.h"

namespace ecaif::core::layout_internal::test {

// A one-factor model over the product of `sizes` whose modality m reads component m through a
// noisy identity: 1 - noise[m] on the true value, the rest spread evenly (the builders' A).
inline GenerativeModel NoisyModel(const std::vector<int>& sizes, const std::vector<double>& noise) {
  GenerativeModel model;
  const std::size_t joint = NumJointStates(sizes);
  model.num_states = {static_cast<int>(joint)};
  model.num_obs = sizes;
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    const int n = sizes[m];
    Eigen::MatrixXd a(n, static_cast<Eigen::Index>(joint));
    for (std::size_t s = 0; s < joint; ++s) {
      const int k = StateTuple(sizes, s)[m];
      for (int o = 0; o < n; ++o) {
        a(o, static_cast<Eigen::Index>(s)) = o == k ? 1.0 - noise[m] : noise[m] / (n - 1);
      }
    }
    model.A.push_back(ToSparse(a));
    model.C.push_back(Eigen::VectorXd::Zero(n));
  }
  model.B = {{ToSparse(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(joint),
                                                 static_cast<Eigen::Index>(joint)))}};
  model.D = {Eigen::VectorXd::Constant(static_cast<Eigen::Index>(joint), 1.0 / joint)};
  ValidateModel(model);
  return model;
}

// Returns a random belief over the product of `sizes` that is symmetric within random groups of
// values of each component (every state's probability depends on its values' groups only), with
// each product of groups left out with probability `holes` and some products put under exp(-16).
inline JointSupport SymmetricBelief(const std::vector<int>& sizes, double holes,
                                    std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<int>> group(sizes.size());
  std::vector<int> num_groups;
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    const int count = std::uniform_int_distribution<int>(1, sizes[m])(rng);
    for (int k = 0; k < sizes[m]; ++k) {
      group[m].push_back(std::uniform_int_distribution<int>(0, count - 1)(rng));
    }
    num_groups.push_back(count);
  }
  std::vector<double> weight(NumJointStates(num_groups));
  for (double& w : weight) {
    const double draw = uniform(rng);
    w = draw < holes ? 0.0 : (draw < holes + 0.1 ? InfoGainThreshold() * 0.5 : uniform(rng));
  }
  const std::size_t joint = NumJointStates(sizes);
  std::vector<double> q(joint);
  double total = 0.0;
  for (std::size_t s = 0; s < joint; ++s) {
    const std::vector<int> tuple = StateTuple(sizes, s);
    std::size_t index = 0;
    for (std::size_t m = 0; m < sizes.size(); ++m) {
      index = index * static_cast<std::size_t>(num_groups[m]) +
              static_cast<std::size_t>(group[m][static_cast<std::size_t>(tuple[m])]);
    }
    q[s] = weight[index];
    if (q[s] > InfoGainThreshold()) total += q[s];
  }
  JointSupport support;
  for (std::size_t s = 0; s < joint; ++s) {
    // the tail stays under the threshold; the rest is normalised
    const double value = q[s] > InfoGainThreshold() ? q[s] / total : q[s];
    if (value != 0.0) support.emplace_back(static_cast<Eigen::Index>(s), value);
  }
  return support;
}

// Returns a random belief with independent entries (almost surely no two values exchangeable).
inline JointSupport RandomBelief(std::size_t joint, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  JointSupport support;
  for (std::size_t s = 0; s < joint; ++s) {
    if (uniform(rng) < 0.5) support.emplace_back(static_cast<Eigen::Index>(s), uniform(rng));
  }
  if (support.empty()) support.emplace_back(0, 1.0);
  double total = 0.0;
  for (const auto& entry : support) total += entry.second;
  for (auto& entry : support) entry.second /= total;
  return support;
}

// Returns sum_s q(s) * expected_log_likelihood[s] over the states above the threshold.
inline double ExpectedLogLikelihood(const ComponentLayout& layout, const JointSupport& joint) {
  double total = 0.0;
  for (const auto& [s, q] : joint) {
    if (q > InfoGainThreshold()) total += q * layout.expected_log_likelihood[s];
  }
  return total;
}

}  // namespace ecaif::core::layout_internal::test
