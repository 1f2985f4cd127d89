// One agent decision (state inference + policy inference + selection) on the paper's EC-AIF
// joint model (3375 states, 20 controls), built from the fixture world_ecaif_P5_L1, at
// planning horizons 1 to 8 with the tree planner, and at 1 to 2 with enumeration (pymdp's
// algorithm) for the ratio. Peak resident memory is reported as a counter.

#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include "core/agent.h"
#include "io/model_file.h"

namespace {

const ecaif::io::ModelFile& PaperModel() {
  static const ecaif::io::ModelFile file = ecaif::io::LoadModelFile(
      std::string(ECAIF_SOURCE_DIR) + "/tests/testdata/pymdp/world_ecaif_P5_L1.json");
  return file;
}

double PeakResidentMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void Decision(benchmark::State& state, ecaif::core::PlannerKind kind) {
  const ecaif::io::ModelFile& file = PaperModel();
  ecaif::core::AgentOptions options = file.options;
  options.planner.kind = kind;
  options.planner.policy_len = static_cast<int>(state.range(0));
  ecaif::core::Rng rng(0);
  const ecaif::core::AgentBeliefs start;
  std::size_t nodes = 0;
  for (auto _ : state) {
    const ecaif::core::Decision decision =
        ecaif::core::Decide(file.model, options, start, file.steps.front().obs, rng);
    nodes = decision.policies.nodes_evaluated;
    benchmark::DoNotOptimize(decision.action);
  }
  state.counters["policies"] = static_cast<double>(
      ecaif::core::NumPolicies(ecaif::core::NumControls(file.model), options.planner.policy_len));
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["peak_MB"] = PeakResidentMegabytes();
}

void BM_DecisionTree(benchmark::State& state) { Decision(state, ecaif::core::PlannerKind::kTree); }
void BM_DecisionEnumerate(benchmark::State& state) {
  Decision(state, ecaif::core::PlannerKind::kEnumerate);
}

}  // namespace

BENCHMARK(BM_DecisionTree)->DenseRange(1, 8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecisionEnumerate)->DenseRange(1, 2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
