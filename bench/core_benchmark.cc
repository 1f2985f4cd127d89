// Decisions of the EC-AIF agent (state inference + policy inference + selection) on the paper's
// cell and on bigger ones, with the tree planner and, where it finishes, enumeration (pymdp's
// algorithm). Every model is built by the scenario builder (scenarios/model_builder.h), so it
// carries its component layout. Peak resident memory of the process is reported as a counter
// (run one benchmark per process, --benchmark_filter, for a per-benchmark figure).
//
//  - BM_PaperFirstDecision/noise/L/planner/prune: the first decision of an S1b episode with
//    agent.a_noise = {0, 0.01, 0.05, 0.2}[noise] at policy_len L; planner 0 tree, 1 enumerate;
//    prune 0 exact, k > 0 PlannerOptions::prune_mass = 10^-k.
//  - BM_PaperEpisode/L/noise/dropped/prune: a whole S1b episode (T = 10) on the symbolic world,
//    with every observation dropped when dropped = 1; counters: the slowest decision.
//  - BM_FailedMove/L: the model at rest given the same observation five times while it chooses a
//    move each time (each prior predicts a move the observation then contradicts); per decision.
//  - BM_TwoObjectCell/L: an S1b episode in the paper's cell with a second object (15^4 states).
//  - BM_Grid60FirstDecision/L: two robots and one object on a 60-point grid (216,000 states).

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/agent.h"
#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "scenarios/symbolic_world.h"

namespace {

namespace core = ecaif::core;
namespace sc = ecaif::scenarios;

constexpr double kNoise[] = {0.0, 0.01, 0.05, 0.2};

double PeakResidentMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

std::string PaperPath() { return std::string(ECAIF_SOURCE_DIR) + "/scenarios/data/paper.yaml"; }

// Returns a number as a YAML/override value with all its digits.
std::string Text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// Returns the paper's scenario with the given agent settings.
sc::Scenario Paper(double a_noise, int policy_len, std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {"agent.a_noise=" + Text(a_noise),
                                        "agent.policy_len=" + std::to_string(policy_len)};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return sc::LoadScenario(PaperPath(), overrides);
}

// Returns the YAML of a cell like the paper's, with `extra_objects` more objects (starting at
// P12, P13, ...) or, with `columns` > 5, a grid of `columns` x 3 points whose reach sets are
// its left and right halves (overlapping on the middle column).
std::string BiggerCell(int extra_objects, int columns) {
  std::ostringstream y;
  y << "format: ecaif-scenario/1\nname: bigger\ngrid:\n  tolerance: 0.03\n  points:\n";
  const int n = columns * 3;
  for (int i = 0; i < n; ++i) {
    y << "    - {name: P" << (i + 1) << ", xy: [" << 0.1 * (i % columns) << ", "
      << 0.1 * (i / columns) << "]}\n";
  }
  const auto reach = [&](int first, int last) {
    std::string r = "[";
    for (int row = 0; row < 3; ++row) {
      for (int c = first; c <= last; ++c) {
        r += (r.size() > 1 ? ", P" : "P") + std::to_string(row * columns + c + 1);
      }
    }
    return r + "]";
  };
  const int middle = columns / 2;
  y << "robots:\n"
    << "  - {name: A, home: P1, reach: " << reach(0, middle) << "}\n"
    << "  - {name: B, home: P" << columns << ", reach: " << reach(middle, columns - 1) << "}\n";
  y << "objects:\n  - {name: object, start: P" << (columns + 2) << "}\n";
  for (int k = 0; k < extra_objects; ++k) {
    y << "  - {name: box" << k << ", start: P" << (2 * columns + 2 + k) << "}\n";
  }
  y << "agent: {policy_len: 4}\ncases:\n  - {name: far, target: P" << columns << ", T: 10}\n";
  return y.str();
}

// The first decision of case `c` of `scenario` by controller 0, timed per iteration.
void FirstDecision(benchmark::State& state, const sc::Scenario& scenario, const sc::Case& c,
                   const core::PlannerOptions& planner) {
  const sc::ControllerModel model = sc::BuildEcaifModel(scenario, c, 0);
  sc::SymbolicWorld world(scenario);
  world.Reset(c, scenario.seed);
  const core::Observation obs = sc::ToModelObservation(model, world.Observe());
  core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  options.planner.kind = planner.kind;
  options.planner.prune_mass = planner.prune_mass;
  core::Rng rng(0);
  std::size_t nodes = 0;
  for (auto _ : state) {
    const core::Decision decision = core::Decide(model.model, options, {}, obs, rng);
    nodes = decision.policies.nodes_evaluated;
    benchmark::DoNotOptimize(decision.action);
  }
  state.counters["states"] = static_cast<double>(model.model.num_states[0]);
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["peak_MB"] = PeakResidentMegabytes();
}

core::PlannerOptions Planner(int kind, int prune) {
  core::PlannerOptions planner;
  planner.kind = kind == 0 ? core::PlannerKind::kTree : core::PlannerKind::kEnumerate;
  planner.prune_mass = prune == 0 ? 0.0 : std::pow(10.0, -prune);
  return planner;
}

void BM_PaperFirstDecision(benchmark::State& state) {
  const sc::Scenario scenario = Paper(kNoise[state.range(0)], static_cast<int>(state.range(1)));
  FirstDecision(state, scenario, sc::FindCase(scenario, "S1b"),
                Planner(static_cast<int>(state.range(2)), static_cast<int>(state.range(3))));
}

// Runs whole episodes of case `case_name` (no events) on the symbolic world with the planner
// options `planner` (kind, prune_mass), the paper's Algorithm 1 as scenarios::RunEpisode runs
// it; with `dropped` every hand and object value reaches the agents missing. Reports the
// slowest, the first and the mean decision.
void Episodes(benchmark::State& state, const sc::Scenario& scenario, const std::string& case_name,
              const core::PlannerOptions& planner, bool dropped) {
  const sc::Case& c = sc::FindCase(scenario, case_name);
  const sc::CaseModels models = sc::BuildCaseModels(scenario, c, sc::AgentKind::kEcaif);
  core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  options.planner.kind = planner.kind;
  options.planner.prune_mass = planner.prune_mass;
  sc::SymbolicWorld world(scenario);
  double slowest_ms = 0.0;
  double total_ms = 0.0;
  double first_ms = -1.0;
  std::size_t decisions = 0;
  bool success = false;
  for (auto _ : state) {
    world.Reset(c, scenario.seed);
    std::vector<core::AgentBeliefs> beliefs(models.controllers.size());
    core::Rng rng(scenario.seed);
    success = world.IsSuccess(c.target);
    for (int tau = 0; tau < c.T && !success; ++tau) {
      sc::WorldObservation seen = world.Observe();
      if (dropped) {
        for (auto& h : seen.hands) h.reset();
        for (auto& o : seen.objects) o.reset();
      }
      for (std::size_t i = 0; i < models.controllers.size(); ++i) {
        const sc::ControllerModel& cm = models.controllers[i];
        const auto t0 = std::chrono::steady_clock::now();
        const core::Decision d =
            core::Decide(cm.model, options, beliefs[i], sc::ToModelObservation(cm, seen), rng);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        if (first_ms < 0) first_ms = ms;
        slowest_ms = std::max(slowest_ms, ms);
        total_ms += ms;
        ++decisions;
        beliefs[i] = core::Remember(d, d.action);
        const sc::RobotAction action = cm.controls[static_cast<std::size_t>(d.action[0])];
        if (action.robot == cm.controller && !action.is_stop()) {
          world.Apply(action);
          break;
        }
      }
      success = world.IsSuccess(c.target);
    }
  }
  state.counters["slowest_decision_ms"] = slowest_ms;
  state.counters["first_decision_ms"] = first_ms;
  state.counters["mean_decision_ms"] = decisions == 0 ? 0.0 : total_ms / decisions;
  state.counters["decisions"] = static_cast<double>(decisions);
  state.counters["success"] = success ? 1.0 : 0.0;
  state.counters["peak_MB"] = PeakResidentMegabytes();
}

void BM_PaperEpisode(benchmark::State& state) {
  const sc::Scenario scenario =
      Paper(kNoise[state.range(1)], static_cast<int>(state.range(0)), {"cases.S1b.T=10"});
  Episodes(state, scenario, "S1b", Planner(0, static_cast<int>(state.range(3))),
           state.range(2) == 1);
}

void BM_FailedMove(benchmark::State& state) {
  const sc::Scenario scenario = Paper(0.0, static_cast<int>(state.range(0)));
  const sc::Case& c = sc::FindCase(scenario, "S1b");
  const sc::ControllerModel model = sc::BuildEcaifModel(scenario, c, 0);
  sc::SymbolicWorld world(scenario);
  world.Reset(c, scenario.seed);
  const core::Observation obs = sc::ToModelObservation(model, world.Observe());
  const core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  core::Rng rng(0);
  for (auto _ : state) {
    core::AgentBeliefs beliefs;
    for (int k = 0; k < 5; ++k) {
      const core::Decision decision = core::Decide(model.model, options, beliefs, obs, rng);
      beliefs = core::Remember(decision, decision.action);
    }
  }
  state.SetItemsProcessed(state.iterations() * 5);  // decisions
  state.counters["ms_per_decision"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 5,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["peak_MB"] = PeakResidentMegabytes();
}

void BM_TwoObjectCell(benchmark::State& state) {
  const sc::Scenario scenario =
      sc::ParseScenario(BiggerCell(1, 5), "two_objects", ECAIF_SOURCE_DIR,
                        {"agent.policy_len=" + std::to_string(state.range(0))});
  Episodes(state, scenario, "far", Planner(0, 0), false);
}

void BM_Grid60FirstDecision(benchmark::State& state) {
  const sc::Scenario scenario =
      sc::ParseScenario(BiggerCell(0, 20), "grid60", ECAIF_SOURCE_DIR,
                        {"agent.policy_len=" + std::to_string(state.range(0))});
  FirstDecision(state, scenario, scenario.cases.front(), Planner(0, 0));
}

void PaperArguments(benchmark::internal::Benchmark* b) {
  for (int noise = 0; noise < 4; ++noise) {
    for (int len : {1, 2, 4, 8}) b->Args({noise, len, 0, 0});
    for (int len : {1, 2}) b->Args({noise, len, 1, 0});
    for (int len : {4, 8}) b->Args({noise, len, 0, 6});
  }
}

}  // namespace

BENCHMARK(BM_PaperFirstDecision)
    ->Apply(PaperArguments)
    ->ArgNames({"noise", "L", "enumerate", "prune"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperEpisode)
    ->Args({4, 0, 0, 0})
    ->Args({4, 2, 0, 0})
    ->Args({4, 0, 1, 0})
    ->Args({4, 0, 1, 6})
    ->ArgNames({"L", "noise", "dropped", "prune"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_FailedMove)->Arg(4)->Arg(8)->ArgName("L")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoObjectCell)->Arg(4)->ArgName("L")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Grid60FirstDecision)
    ->Arg(4)
    ->ArgName("L")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK_MAIN();
