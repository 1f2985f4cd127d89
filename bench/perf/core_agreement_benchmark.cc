// The core's benchmark of the approximate planner against the exact one (BM_ApproxAgreement;
// see bench/perf/core_benchmark.cc for what it measures), in the same ecaif_core_benchmark.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/perf/core_benchmark_support.h"
#include "core/agent.h"
#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "worlds/symbolic_world.h"

namespace {

using namespace ecaif::bench::perf;  // the helpers all the core's benchmarks share
namespace worlds = ecaif::worlds;

// The prune masses of BM_ApproxAgreement, by index.
constexpr double kPruneMass[] = {1e-6, 1e-3, 1e-2, 0.05, 0.1, 0.2};

// A decision's choice counts as the exact planner's when it is the same action, or when the
// exact planner's marginal of it is within this of the largest (an exact tie, such as S1b's
// handover at Int or at P9, which deterministic argmax breaks by the last bits).
constexpr double kTieTolerance = 1e-9;

// Seconds since `start`.
double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What BM_ApproxAgreement measures over its decisions: how often the approximate mode chooses
// as the exact planner does (or an exact tie), how far its choices and probabilities stray, and
// both planners' times.
struct Agreement {
  double q_error = 0.0;
  double q_pi_error = 0.0;
  double g_error = 0.0;
  double choice_gap = 0.0;
  double exact_seconds = 0.0;
  double approx_seconds = 0.0;
  double slowest_exact = 0.0;
  double slowest_approx = 0.0;
  int same = 0;
  int same_or_tied = 0;
  int decisions = 0;
  int successes = 0;
  int episodes = 0;

  // Adds one decision: the exact planner's `d` (in `exact_time` s) and the approximate one's
  // `a` (in `approx_time` s) on the same beliefs and observation.
  void Add(const core::Decision& d, const core::Decision& a, double exact_time,
           double approx_time) {
    exact_seconds += exact_time;
    approx_seconds += approx_time;
    slowest_exact = std::max(slowest_exact, exact_time);
    slowest_approx = std::max(slowest_approx, approx_time);
    ++decisions;
    same += d.action == a.action ? 1 : 0;
    // how much worse the approximate choice is under the exact marginals (0 on ties)
    double gap = 0.0;
    for (std::size_t f = 0; f < d.action.size(); ++f) {
      const Eigen::VectorXd& m = d.policies.action_marginals[f];
      gap = std::max(gap, m.maxCoeff() - m[a.action[f]]);
    }
    choice_gap = std::max(choice_gap, gap);
    same_or_tied += gap <= kTieTolerance ? 1 : 0;
    q_error = std::max(q_error, (d.policies.first_action_log_q.array().exp() -
                                 a.policies.first_action_log_q.array().exp())
                                    .abs()
                                    .maxCoeff());
    if (d.policies.q_pi.size() > 0) {
      q_pi_error = std::max(q_pi_error, (d.policies.q_pi - a.policies.q_pi).cwiseAbs().maxCoeff());
      g_error = std::max(g_error, (d.policies.G - a.policies.G).cwiseAbs().maxCoeff());
    }
  }

  // Writes the counters of the benchmark.
  void Report(benchmark::State& state) const {
    state.counters["episodes"] = episodes;
    state.counters["exact_successes"] = successes;
    state.counters["decisions"] = decisions;
    state.counters["same_action_share"] =
        decisions == 0 ? 0.0 : static_cast<double>(same) / decisions;
    state.counters["same_or_tied_share"] =
        decisions == 0 ? 0.0 : static_cast<double>(same_or_tied) / decisions;
    state.counters["max_first_action_q_error"] = q_error;
    state.counters["max_q_pi_error"] = q_pi_error;
    state.counters["max_G_error"] = g_error;
    state.counters["max_choice_gap"] = choice_gap;
    state.counters["exact_s"] = exact_seconds;
    state.counters["approx_s"] = approx_seconds;
    state.counters["slowest_exact_ms"] = 1e3 * slowest_exact;
    state.counters["slowest_approx_ms"] = 1e3 * slowest_approx;
    state.counters["speedup"] = approx_seconds > 0.0 ? exact_seconds / approx_seconds : 0.0;
  }
};

// Plays case `c` with seed `seed` on the symbolic world, the exact planner's options `exact`
// deciding, and at every decision runs the approximate options `approx` on the same beliefs
// and observation, adding both to `agreement`; returns whether the exact planner succeeded.
//
// This is Algorithm 1's inner loop again (scenarios::RunEpisode) on purpose: RunEpisode has no
// hook between observing and deciding (it would need a per-decision callback in
// scenarios/episode_runner.h). It keeps RunEpisode's order (observe through the observation
// faults, the controllers in robot order until one moves, each remembering its own choice);
// what it leaves out does nothing here: the paper's cases have no events, this benchmark no
// other fault, and the symbolic world's BeginTimestep is empty.
bool PlayAgreementEpisode(const sc::Scenario& scenario, const sc::Case& c,
                          const sc::CaseModels& models, const sc::FaultSettings& faults, int seed,
                          const core::AgentOptions& exact, const core::AgentOptions& approx,
                          worlds::SymbolicWorld& world, Agreement& agreement) {
  const int num_points = static_cast<int>(scenario.grid.points.size());
  world.Reset(c, static_cast<std::uint64_t>(seed));
  sc::ObservationFaultStreams streams(static_cast<std::uint64_t>(seed));
  std::vector<core::AgentBeliefs> beliefs(models.controllers.size());
  core::Rng rng(static_cast<std::uint64_t>(seed));
  bool success = false;
  for (int tau = 0; tau < c.T && !success; ++tau) {
    const sc::WorldObservation seen =
        sc::PerturbObservation(world.Observe(), faults, num_points, &streams, nullptr);
    for (std::size_t i = 0; i < models.controllers.size(); ++i) {
      const sc::ControllerModel& cm = models.controllers[i];
      const core::Observation obs = sc::ToModelObservation(cm, seen);
      auto start = std::chrono::steady_clock::now();
      const core::Decision d = core::Decide(cm.model, exact, beliefs[i], obs, rng);
      const double exact_time = Since(start);
      start = std::chrono::steady_clock::now();
      const core::Decision a = core::Decide(cm.model, approx, beliefs[i], obs, rng);
      agreement.Add(d, a, exact_time, Since(start));
      beliefs[i] = core::Remember(d, d.action);
      const sc::RobotAction action = cm.controls[static_cast<std::size_t>(d.action[0])];
      if (action.robot == cm.controller && !action.is_stop()) {
        world.Apply(action);
        break;
      }
    }
    success = world.IsSuccess(c.targets);
  }
  return success;
}

// The approximate mode against the exact planner on every decision of the paper's six cases
// (the exact planner's episodes; both planners see the same beliefs): the share of decisions
// where both choose the same action, and where the approximate choice is the same or an
// exact tie (kTieTolerance); the largest amount by which the approximate
// choice's exact action marginal falls short of the exact maximum; the largest difference of a
// first-action probability (and, when policies are materialised, of q_pi and G); the exact
// successes; both planners' total and slowest decision times, and their ratio.
void BM_ApproxAgreement(benchmark::State& state) {
  const int policy_len = static_cast<int>(state.range(0));
  const double prune_mass = kPruneMass[state.range(1)];
  const int seeds = static_cast<int>(state.range(2));
  const double observation_noise = static_cast<double>(state.range(3)) / 100.0;
  const sc::Scenario scenario = Paper(kNoise[state.range(4)], policy_len);
  sc::FaultSettings faults;
  faults.observation_noise = observation_noise;
  const core::AgentOptions exact = sc::MakeAgentOptions(scenario.agent);
  core::AgentOptions approx = exact;
  approx.planner.prune_mass = prune_mass;
  Agreement agreement;
  for (auto _ : state) {
    for (const sc::Case& c : scenario.cases) {
      const sc::CaseModels models = sc::BuildCaseModels(scenario, c, sc::AgentKind::kEcaif);
      worlds::SymbolicWorld world(scenario);
      for (int seed = 0; seed < seeds; ++seed) {
        const bool success = PlayAgreementEpisode(scenario, c, models, faults, seed, exact, approx,
                                                  world, agreement);
        agreement.successes += success ? 1 : 0;
        ++agreement.episodes;
      }
    }
  }
  agreement.Report(state);
}

// every case of the paper at a_noise 0.05: one seed without faults (the symbolic world then
// gives every seed the same episode), 20 seeds with 5% observation noise
static void AgreementArguments(benchmark::internal::Benchmark* b) {
  for (int prune = 0; prune < 6; ++prune) b->Args({4, prune, 1, 0, 2});
  for (int prune : {2, 3, 4}) b->Args({4, prune, 20, 5, 2});
  for (int prune : {0, 2, 4}) b->Args({2, prune, 1, 0, 2});
  // a_noise 0.01, the sweep's other noisy model
  for (int seeds : {1, 20}) b->Args({4, 2, seeds, seeds == 1 ? 0 : 5, 1});
}

BENCHMARK(BM_ApproxAgreement)
    ->Apply(AgreementArguments)
    ->ArgNames({"L", "prune_index", "seeds", "obs_noise_pct", "noise"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
