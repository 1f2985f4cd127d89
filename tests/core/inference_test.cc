// State inference against an independent, deliberately plain transcription of pymdp 0.0.7.1's
// multi-factor fixed-point iteration on seeded random models, for several num_iter and dF_tol
// settings: every factor of a sweep is updated from the previous sweep's marginals, the free
// energy after a sweep includes the accuracy term while the starting one does not, and the
// sweeps stop after num_iter or once the change falls below dF_tol.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/inference.h"

namespace ecaif::core {
namespace {

// Returns a random column-stochastic dense matrix with entries bounded away from 0.
Eigen::MatrixXd RandomColumns(int rows, int cols, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.01, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) m(r, c) = uniform(rng);
    m.col(c) /= m.col(c).sum();
  }
  return m;
}

// Returns log(x + 1e-16) of a scalar.
double Log(double x) { return std::log(x + 1e-16); }

// The reference: returns the marginals after pymdp's sweeps, with the number of sweeps run.
std::pair<Belief, int> ReferenceFpi(const GenerativeModel& model, const Observation& obs,
                                    const Belief& prior, int num_iter, double dF_tol) {
  const std::size_t F = model.num_states.size();
  const std::size_t S = NumJointStates(model.num_states);
  std::vector<double> log_lik(S);
  for (std::size_t s = 0; s < S; ++s) {
    double lik = 1.0;
    for (std::size_t m = 0; m < model.A.size(); ++m) {
      lik *= model.A[m].coeff(obs[m], static_cast<Eigen::Index>(s));
    }
    log_lik[s] = Log(lik);
  }
  Belief qs(F);
  for (std::size_t f = 0; f < F; ++f) {
    qs[f] = Eigen::VectorXd::Constant(model.num_states[f], 1.0 / model.num_states[f]);
  }
  const auto free_energy = [&](const Belief& q, bool accuracy) {
    double total = 0.0;
    for (std::size_t f = 0; f < F; ++f) {
      for (Eigen::Index i = 0; i < q[f].size(); ++i) {
        total += q[f][i] * Log(q[f][i]) - q[f][i] * Log(prior[f][i]);
      }
    }
    if (accuracy) {
      for (std::size_t s = 0; s < S; ++s) {
        const std::vector<int> t = StateTuple(model.num_states, s);
        double p = 1.0;
        for (std::size_t f = 0; f < F; ++f) p *= q[f][t[f]];
        total -= p * log_lik[s];
      }
    }
    return total;
  };
  double previous = free_energy(qs, false);
  double dF = 1.0;
  int sweeps = 0;
  while (sweeps < num_iter && dF >= dF_tol) {
    Belief next(F);
    for (std::size_t f = 0; f < F; ++f) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(model.num_states[f]);
      for (std::size_t s = 0; s < S; ++s) {
        const std::vector<int> t = StateTuple(model.num_states, s);
        double w = 1.0;
        for (std::size_t g = 0; g < F; ++g) {
          if (g != f) w *= qs[g][t[g]];
        }
        x[t[f]] += w * log_lik[s];
      }
      for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += Log(prior[f][i]);
      const Eigen::ArrayXd e = (x.array() - x.maxCoeff()).exp();
      next[f] = (e / e.sum()).matrix();
    }
    qs = next;
    const double current = free_energy(qs, true);
    dF = std::abs(previous - current);
    previous = current;
    ++sweeps;
  }
  return {qs, sweeps};
}

TEST(FixedPointIterationTest, MatchesPymdpSweepsAndStoppingRule) {
  std::mt19937_64 rng(2024);
  const std::vector<std::vector<int>> shapes = {{3, 2}, {3, 3, 4}, {2, 4, 3}, {5, 2}};
  const std::vector<std::pair<int, double>> settings = {{1, 1e-3},  {3, 0.0},   {10, 1e-3},
                                                        {30, 1e-6}, {50, 1e-9}, {10, 0.5}};
  int distinct_stops = 0;
  int last_sweeps = -1;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    GenerativeModel model;
    model.num_states = shapes[k];
    model.num_obs = {4, 2, 3};
    const auto S = static_cast<int>(NumJointStates(model.num_states));
    for (int o : model.num_obs) model.A.push_back(ToSparse(RandomColumns(o, S, rng)));
    for (int n : model.num_states) {
      model.B.push_back({ToSparse(Eigen::MatrixXd::Identity(n, n))});
      model.D.push_back(RandomColumns(n, 1, rng).col(0));
    }
    for (int o : model.num_obs) model.C.push_back(Eigen::VectorXd::Zero(o));
    ValidateModel(model);
    for (int trial = 0; trial < 3; ++trial) {
      Observation obs;
      for (int o : model.num_obs) obs.push_back(std::uniform_int_distribution<int>(0, o - 1)(rng));
      for (const auto& [num_iter, dF_tol] : settings) {
        SCOPED_TRACE("shape " + std::to_string(k) + " trial " + std::to_string(trial) +
                     " num_iter " + std::to_string(num_iter) + " dF_tol " + std::to_string(dF_tol));
        const auto [expected, sweeps] = ReferenceFpi(model, obs, model.D, num_iter, dF_tol);
        if (sweeps != last_sweeps) ++distinct_stops;
        last_sweeps = sweeps;
        InferenceOptions options;
        options.num_iter = num_iter;
        options.dF_tol = dF_tol;
        const Belief qs = InferStates(model, obs, model.D, options);
        ASSERT_EQ(qs.size(), expected.size());
        for (std::size_t f = 0; f < qs.size(); ++f) {
          EXPECT_LT((qs[f] - expected[f]).cwiseAbs().maxCoeff(), 1e-12) << "factor " << f;
        }
      }
    }
  }
  // the settings must exercise both stopping causes, not one sweep count throughout
  EXPECT_GT(distinct_stops, 10);
}

}  // namespace
}  // namespace ecaif::core
