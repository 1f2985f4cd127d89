// Benchmarks of agents from outside (agents/process_agent.h) on the paper's cell:
//  - BM_ProcessAgentDecision: one timestep of a process agent that answers at once (the C++
//    example, examples/agents/random_agent.cc): the step message built and written, the
//    agent's read, parse and answer, the answer read and parsed. It is what the protocol costs
//    per decision beyond the agent's thinking (goal: under 1 ms).
//  - BM_BuiltinOptimalDecision: the same timestep of the built-in optimal agent, in process,
//    for scale.
// Run from the repository root (the scenario path and the agent's path are relative), e.g.
//   build/bin/ecaif_agents_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only

#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "agents/process_agent.h"
#include "scenarios/optimal_agent.h"
#include "scenarios/scenario.h"
#include "worlds/symbolic_world.h"

namespace ecaif::agents {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";
constexpr char kInstantAgent[] = "build/bin/ecaif_example_random_agent";

const scenarios::Scenario& Paper() {
  static const scenarios::Scenario scenario = scenarios::LoadScenario(kPaper);
  return scenario;
}

// A cell that shows the case's first observation and applies nothing, so that every timestep
// costs the same.
class StillCell final : public scenarios::AgentCell {
 public:
  explicit StillCell(scenarios::WorldObservation observation)
      : observation_(std::move(observation)) {}
  scenarios::WorldObservation Observe() override { return observation_; }
  scenarios::ActionResult Send(scenarios::DecisionRecord decision) override {
    static_cast<void>(decision);
    ++sent;
    return {scenarios::Outcome::kMoved, "nothing to grasp", -1};
  }
  void Record(scenarios::DecisionRecord decision) override { static_cast<void>(decision); }
  bool episode_over() const override { return false; }
  int sent = 0;

 private:
  scenarios::WorldObservation observation_;
};

// times one timestep of `agent` on S1b's first observation
void TimeTimesteps(benchmark::State& state, scenarios::Agent& agent) {
  const scenarios::Scenario& s = Paper();
  const scenarios::Case& c = scenarios::FindCase(s, "S1b");
  worlds::SymbolicWorld world(s);
  world.Reset(c, 0);
  StillCell cell(world.Observe());
  agent.Reset(c, 0);
  scenarios::TimestepStart start;
  start.targets = c.targets;
  for (auto _ : state) {
    agent.Act(start, cell);
    ++start.timestep;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ProcessAgentDecision(benchmark::State& state) {
  ProcessAgent agent(Paper(), "random", kInstantAgent, ProcessAgentOptions{});
  TimeTimesteps(state, agent);
}
BENCHMARK(BM_ProcessAgentDecision)->Unit(benchmark::kMicrosecond);

void BM_BuiltinOptimalDecision(benchmark::State& state) {
  scenarios::OptimalAgent agent(Paper());
  TimeTimesteps(state, agent);
}
BENCHMARK(BM_BuiltinOptimalDecision)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ecaif::agents

BENCHMARK_MAIN();
