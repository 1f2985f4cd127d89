// Benchmarks of the scenario layer on the paper's cell (scenarios/data/paper.yaml):
//  - BM_EcaifDecision/H: one EC-AIF decision (infer states, infer policies with the tree
//    planner, select) at the first timestep of S1b, on the model the builder makes, horizon H.
//    Targets (issue 3): H = 4 <= 1 ms median, H = 8 <= 20 ms on the 2-core machine.
//  - BM_FaultDecision/case/landing/exact: the second EC-AIF decision of S1b (case 0) or S2c
//    (1, where COBOTTA's posture changes), UR5e holding the object at P7, horizon 4, with the
//    models' displaced-object values on (as grasp slips or pushes turn them on): a carry may drop
//    its object near its path (landing 0, agent.drop_landing near_path) or anywhere (1, the
//    default); the planners cut the unintended changes' mass (exact 0: agent.prune_mass auto, the
//    default) or plan exactly (1). Target (issue 24): a median decision <= 5 ms under faults.
//  - BM_SymbolicEpisode/case/agent: whole Algorithm-1 episodes on the symbolic world, default
//    settings; items_per_second is episodes per second.
// Run from the repository root (the scenario path is relative), e.g.
//   build/bin/ecaif_scenario_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only

#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/agent.h"
#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/rules.h"
#include "scenarios/scenario.h"
#include "worlds/symbolic_world.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";

const Scenario& Paper() {
  static const Scenario scenario = LoadScenario(kPaper);
  return scenario;
}

// Times the decision of `cm`'s model from `beliefs` on `obs` and counts the beliefs it evaluated.
void TimeDecisions(benchmark::State& state, const ControllerModel& cm,
                   const core::AgentOptions& options, const core::AgentBeliefs& beliefs,
                   const core::Observation& obs, core::Rng& rng) {
  std::size_t nodes = 0;
  for (auto _ : state) {
    const core::Decision d = core::Decide(cm.model, options, beliefs, obs, rng);
    nodes = d.policies.nodes_evaluated;
    benchmark::DoNotOptimize(d.action);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}

void BM_EcaifDecision(benchmark::State& state) {
  const Scenario& s = Paper();
  const Case& c = FindCase(s, "S1b");
  const ControllerModel cm = BuildEcaifModel(s, c, 0);
  core::AgentOptions options = MakeAgentOptions(s.agent);
  options.planner.policy_len = static_cast<int>(state.range(0));
  worlds::SymbolicWorld world(s);
  world.Reset(c, 0);
  const core::Observation obs = ToModelObservation(cm, world.Observe());
  const core::AgentBeliefs beliefs;
  core::Rng rng(0);
  TimeDecisions(state, cm, options, beliefs, obs, rng);
}
BENCHMARK(BM_EcaifDecision)->DenseRange(1, 8)->Unit(benchmark::kMicrosecond);

void BM_FaultDecision(benchmark::State& state) {
  const char* case_name = state.range(0) == 0 ? "S1b" : "S2c";
  const bool anywhere = state.range(1) == 1;
  const bool exact = state.range(2) == 1;
  const Scenario s = LoadScenario(
      kPaper, {"agent.displaced_objects=true",
               std::string("agent.drop_landing=") + (anywhere ? "anywhere" : "near_path"),
               exact ? "agent.prune_mass=0" : "agent.prune_mass=auto"});
  const Case& c = FindCase(s, case_name);
  const ControllerModel cm = BuildEcaifModel(s, c, 0);
  const core::AgentOptions options = MakeAgentOptions(s);
  worlds::SymbolicWorld world(s);
  world.Reset(c, 0);
  core::Rng rng(0);
  // the first decision grasps the object at P7; the benchmark is the second, UR5e's decision
  // with the object in its hand, whose every Move is a carry that may drop it
  const core::Decision first =
      core::Decide(cm.model, options, {}, ToModelObservation(cm, world.Observe()), rng);
  world.Apply(cm.controls[static_cast<std::size_t>(first.action[0])]);
  const core::AgentBeliefs beliefs = core::Remember(first, first.action);
  const core::Observation obs = ToModelObservation(cm, world.Observe());
  TimeDecisions(state, cm, options, beliefs, obs, rng);
}
// {S1b, S2c} x {near_path, anywhere} x {prune_mass auto, exact}
BENCHMARK(BM_FaultDecision)->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_SymbolicEpisode(benchmark::State& state, const char* case_name, AgentKind kind) {
  const Scenario& s = Paper();
  const Case& c = FindCase(s, case_name);
  const CaseModels models = BuildCaseModels(s, c, kind);
  worlds::SymbolicWorld world(s);
  std::uint64_t seed = 0;
  int successes = 0;
  for (auto _ : state) {
    const EpisodeResult r = RunEpisode(s, c, models, seed++, world);
    successes += r.episode.success;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["success_rate"] =
      static_cast<double>(successes) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_SymbolicEpisode, S1a_ecaif, "S1a", AgentKind::kEcaif)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SymbolicEpisode, S1b_ecaif, "S1b", AgentKind::kEcaif)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SymbolicEpisode, S2c_ecaif, "S2c", AgentKind::kEcaif)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SymbolicEpisode, S1a_aif, "S1a", AgentKind::kBaseline)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SymbolicEpisode, S1b_aif, "S1b", AgentKind::kBaseline)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ecaif::scenarios

BENCHMARK_MAIN();
