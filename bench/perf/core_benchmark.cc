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
//    with every observation dropped when dropped = 1; counters: the slowest decision (and
//    BM_PaperEpisodeRepeated: the same episode 20 times, each decision's best time).
//  - BM_MergedBeliefs/L/memo_exp: the first decision of S1b at a_noise 0.05 with beliefs merged
//    on a grid of 10^-memo_exp: the distinct beliefs scored, and the first-action error.
//  - BM_FailedMove/L: the model at rest given the same observation five times while it chooses a
//    move each time (each prior predicts a move the observation then contradicts); per decision.
//  - BM_TwoObjectCell/L: an S1b episode in the paper's cell with a second object at P12
//    (15^4 states).
//  - BM_Grid60FirstDecision/L/tail_e10: two robots and one object on a 60-point grid (216,000
//    states), PlannerOptions::tail_tolerance = tail_e10 * 1e-10.
//  - BM_ApproxAgreement/L/prune_index/seeds/obs_noise_pct/noise: the approximate mode
//    (prune_mass {1e-6, 1e-3, 1e-2, 0.05, 0.1, 0.2}[prune_index]) against the exact planner on
//    every decision of the paper's six cases with agent.a_noise = {0, 0.01, 0.05, 0.2}[noise],
//    `seeds` seeds each, observation noise obs_noise_pct %: shares of the same action (and of
//    the same action or an exact tie), the largest errors, and the time of both planners
//    (in core_agreement_benchmark.cc).
//  - BM_SIFirstDecision/noise/H/in_depth/cut: the first decision of S1b by sophisticated
//    inference (policy_len 1, si_horizon H) with agent.a_noise = {0, 0.01, 0.05, 0.2}[noise]:
//    pymdp's search (in_depth 0, planner si_pymdp) or the search in depth (1, planner si,
//    window 16), its node beliefs cut to mass 1 - {0, 1e-3, 1e-2, 0.05}[cut]
//    (PlannerOptions::prune_mass); counters: nodes searched, memo hits, and the chosen action's
//    marginal.
//  - BM_SIReference/noise/H/reference: the same decision by the search in depth, fast
//    (reference 0) or by the reference recursion (1), which the tests check the fast one
//    against.
//  - BM_LearnUpdateA/objects/dense, BM_LearnUpdateB/objects/dense: one UpdateA (one UpdateB
//    under the first control) on the EC-AIF model of S1b at a_noise 0.05 with concentrations
//    4 * A (4 * B), objects 1 the paper's cell (15^3 states), 2 with a second object (15^4);
//    dense 0 a one-hot belief (the paper's near-certain posteriors), 1 a uniform one (every
//    column learns). Counters: states, the stored entries of the learned arrays, peak memory.
//  - BM_LearnDecisions/objects/L/learn_A/learn_B/param_gain: five learning decisions
//    (core::LearnAndDecide with pA when learn_A = 1 and pB when learn_B = 1; neither: the
//    decisions of core::Decide; with the parameter information gain when param_gain = 1) of S1b
//    given its first observation five times, tree planner, per decision, with peak memory.
//    Learning the noisy A changes its columns, so the model loses its component layout and the
//    planner's fast path with it.

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/perf/core_benchmark_support.h"
#include "core/agent.h"
#include "core/learning_agent.h"
#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "worlds/symbolic_world.h"

namespace {

using namespace ecaif::bench::perf;  // the helpers all the core's benchmarks share
namespace worlds = ecaif::worlds;

// Returns the YAML of a grid of `columns` x 3 points, 0.1 m apart, with two robots whose reach
// sets are its left and right halves (overlapping on the middle column) and one object.
std::string WideCell(int columns) {
  std::ostringstream y;
  y << "format: ecaif-scenario/1\nname: bigger\ngrid:\n  tolerance: 0.03\n  points:\n";
  const int n = columns * 3;
  for (int i = 0; i < n; ++i) {
    const int row = i / columns;  // integer division: point i's row, then its column
    const int column = i % columns;
    y << "    - {name: P" << (i + 1) << ", xy: [" << 0.1 * column << ", " << 0.1 * row << "]}\n";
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
    << "  - {name: A, home: P1, postures: [{name: rest}], reach: " << reach(0, middle) << "}\n"
    << "  - {name: B, home: P" << columns
    << ", postures: [{name: rest}], reach: " << reach(middle, columns - 1) << "}\n";
  y << "objects:\n  - {name: object, start: P" << (columns + 2) << "}\n";
  y << "agent: {policy_len: 4}\ncases:\n  - {name: far, target: P" << columns
    << ", T: 10, success_tolerance: 0.02}\n";
  return y.str();
}

// The first decision of case `c` of `scenario` by controller 0, timed per iteration.
void FirstDecision(benchmark::State& state, const sc::Scenario& scenario, const sc::Case& c,
                   const core::PlannerOptions& planner) {
  const auto [model, obs] = FirstStep(scenario, c);
  core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  options.planner.kind = planner.kind;
  options.planner.prune_mass = planner.prune_mass;
  options.planner.tail_tolerance = planner.tail_tolerance;
  core::Rng rng(0);
  std::size_t nodes = 0;
  bool dense_walk = false;
  for (auto _ : state) {
    const core::Decision decision = core::Decide(model.model, options, {}, obs, rng);
    nodes = decision.policies.nodes_evaluated;
    dense_walk = decision.policies.dense_walk;
    benchmark::DoNotOptimize(decision.action);
  }
  state.counters["states"] = static_cast<double>(model.model.num_states[0]);
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["dense_walk"] = dense_walk ? 1.0 : 0.0;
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

// Runs whole episodes of case `case_name` on the symbolic world through scenarios::RunEpisode,
// the paper's Algorithm 1 as `ecaif bench` runs it, with the planner options `planner` (kind,
// prune_mass); with `dropped` every hand and object value reaches the agents missing
// (faults.dropped_observations = 1, which drops every value). Reports the slowest, the first and
// the mean decision, from the runner's own timing of each core::Decide (wall-clock), and the
// slowest decision best of the iterations: per decision of the episode (the same decisions in
// every iteration: one seed) its fastest time over the iterations, the largest of those, which
// leaves out the milliseconds the other processes of a loaded machine take from a decision.
void Episodes(benchmark::State& state, sc::Scenario scenario, const std::string& case_name,
              const core::PlannerOptions& planner, bool dropped) {
  scenario.agent.planner = planner.kind;
  scenario.agent.prune_mass = planner.prune_mass;
  if (dropped) scenario.faults.dropped_observations = 1.0;
  const sc::Case& c = sc::FindCase(scenario, case_name);
  const sc::CaseModels models = sc::BuildCaseModels(scenario, c, sc::AgentKind::kEcaif);
  worlds::SymbolicWorld world(scenario);
  double slowest_ms = 0.0;
  double total_ms = 0.0;
  double first_ms = -1.0;
  std::size_t decisions = 0;
  bool success = false;
  std::vector<double> best_ms;  // [k]: decision k's fastest time over the iterations
  for (auto _ : state) {
    const sc::EpisodeResult result = sc::RunEpisode(scenario, c, models, scenario.seed, world);
    for (std::size_t k = 0; k < result.decisions.size(); ++k) {
      const double ms = result.decisions[k].latency_us / 1000.0;
      if (first_ms < 0) first_ms = ms;
      slowest_ms = std::max(slowest_ms, ms);
      total_ms += ms;
      ++decisions;
      if (k >= best_ms.size()) best_ms.push_back(ms);
      best_ms[k] = std::min(best_ms[k], ms);
    }
    success = result.episode.success;
  }
  state.counters["slowest_decision_ms"] = slowest_ms;
  state.counters["slowest_decision_best_ms"] =
      best_ms.empty() ? 0.0 : *std::max_element(best_ms.begin(), best_ms.end());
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

// BM_PaperEpisode's episode `runs` times per iteration (Iterations(runs)): its decisions' best
// times (slowest_decision_best_ms) are the planner's own, with few of another process's.
void BM_PaperEpisodeRepeated(benchmark::State& state) { BM_PaperEpisode(state); }

void BM_FailedMove(benchmark::State& state) {
  const sc::Scenario scenario = Paper(0.0, static_cast<int>(state.range(0)));
  const sc::Case& c = sc::FindCase(scenario, "S1b");
  const auto [model, obs] = FirstStep(scenario, c);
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
  sc::Scenario scenario;
  if (!TwoObjects({"agent.policy_len=" + std::to_string(state.range(0))}, &scenario)) {
    state.SkipWithError("scenarios/data/paper.yaml has no object at P7");
    return;
  }
  Episodes(state, scenario, "S1b", Planner(0, 0), false);
}

void BM_Grid60FirstDecision(benchmark::State& state) {
  const sc::Scenario scenario =
      sc::ParseScenario(WideCell(20), "grid60", ECAIF_SOURCE_DIR,
                        {"agent.policy_len=" + std::to_string(state.range(0))});
  core::PlannerOptions planner = Planner(0, 0);
  planner.tail_tolerance = 1e-10 * static_cast<double>(state.range(1));
  FirstDecision(state, scenario, scenario.cases.front(), planner);
}

// The first decision of S1b at a_noise 0.05 and policy_len L with the tree merging predicted
// beliefs whose entries agree on a grid of 10^-memo_exp (PlannerOptions::memo_tolerance; the
// default is 1e-12): how many distinct beliefs the tree must score at that accuracy, and how far
// the first-action probabilities move from the default's.
void BM_MergedBeliefs(benchmark::State& state) {
  const sc::Scenario scenario = Paper(kNoise[2], static_cast<int>(state.range(0)));
  const sc::Case& c = sc::FindCase(scenario, "S1b");
  const auto [model, obs] = FirstStep(scenario, c);
  core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  core::Rng rng(0);
  const core::Decision reference = core::Decide(model.model, options, {}, obs, rng);
  options.planner.memo_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  core::Decision decision;
  for (auto _ : state) {
    decision = core::Decide(model.model, options, {}, obs, rng);
    benchmark::DoNotOptimize(decision.action);
  }
  const Eigen::VectorXd q = decision.policies.first_action_log_q.array().exp();
  const Eigen::VectorXd q_reference = reference.policies.first_action_log_q.array().exp();
  state.counters["nodes"] = static_cast<double>(decision.policies.nodes_evaluated);
  state.counters["max_first_action_q_error"] = (q - q_reference).cwiseAbs().maxCoeff();
  state.counters["same_action"] = decision.action == reference.action ? 1.0 : 0.0;
  state.counters["peak_MB"] = PeakResidentMegabytes();
}

// The node cuts of BM_SIFirstDecision.
constexpr double kSearchCut[] = {0.0, 1e-3, 1e-2, 0.05, 1e-6, 1e-9, 1e-12};

void BM_SIFirstDecision(benchmark::State& state) {
  const sc::Scenario scenario = Paper(kNoise[state.range(0)], 1);
  const auto [model, obs] = FirstStep(scenario, sc::FindCase(scenario, "S1b"));
  core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  options.planner.kind = state.range(2) == 0 ? core::PlannerKind::kSophisticatedPymdp
                                             : core::PlannerKind::kSophisticated;
  options.planner.si.horizon = static_cast<int>(state.range(1));
  options.planner.prune_mass = kSearchCut[state.range(3)];
  core::Rng rng(0);
  core::Decision decision;
  for (auto _ : state) {
    decision = core::Decide(model.model, options, {}, obs, rng);
    benchmark::DoNotOptimize(decision.action);
  }
  state.counters["nodes"] = static_cast<double>(decision.policies.nodes_evaluated);
  state.counters["memo_hits"] = static_cast<double>(decision.policies.memo_hits);
  state.counters["action_q"] =
      decision.policies.q_pi[static_cast<Eigen::Index>(decision.joint_action)];
  state.counters["peak_MB"] = PeakResidentMegabytes();
}

void BM_SIReference(benchmark::State& state) {
  const sc::Scenario scenario = Paper(kNoise[state.range(0)], 1);
  const auto [model, obs] = FirstStep(scenario, sc::FindCase(scenario, "S1b"));
  core::AgentOptions options = sc::MakeAgentOptions(scenario.agent);
  options.planner.kind = core::PlannerKind::kSophisticated;
  options.planner.si.horizon = static_cast<int>(state.range(1));
  options.planner.si.reference = state.range(2) == 1;
  core::Rng rng(0);
  std::size_t nodes = 0;
  for (auto _ : state) {
    const core::Decision decision = core::Decide(model.model, options, {}, obs, rng);
    nodes = decision.policies.nodes_evaluated;
    benchmark::DoNotOptimize(decision.action);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}

// Exact tree at every horizon (policy_len 8 only without noise: with it the distinct beliefs
// number in the millions), enumeration at 1 and 2, the approximate mode at 4.
void PaperArguments(benchmark::internal::Benchmark* b) {
  for (int noise = 0; noise < 4; ++noise) {
    for (int len : {1, 2, 4}) b->Args({noise, len, 0, 0});
    if (noise == 0) b->Args({noise, 8, 0, 0});
    for (int len : {1, 2}) b->Args({noise, len, 1, 0});
    b->Args({noise, 4, 0, 6});
    if (noise == 0) b->Args({noise, 8, 0, 6});
    if (noise == 2) {
      for (int prune : {1, 2, 3}) b->Args({noise, 4, 0, prune});
      for (int prune : {1, 2}) b->Args({noise, 8, 0, prune});
    }
  }
}

}  // namespace

BENCHMARK(BM_PaperFirstDecision)
    ->Apply(PaperArguments)
    ->ArgNames({"noise", "L", "enumerate", "prune"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperEpisode)
    ->Args({1, 2, 0, 0})
    ->Args({4, 0, 0, 0})
    ->Args({4, 2, 0, 0})
    ->Args({4, 0, 1, 0})
    ->Args({4, 0, 1, 6})
    ->Args({4, 0, 1, 2})
    ->Args({4, 0, 1, 1})
    ->Args({4, 2, 0, 2})
    ->ArgNames({"L", "noise", "dropped", "prune"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_PaperEpisodeRepeated)
    ->Args({1, 2, 0, 0})
    ->ArgNames({"L", "noise", "dropped", "prune"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);
BENCHMARK(BM_MergedBeliefs)
    ->ArgsProduct({{4}, {12, 9, 6, 4, 3}})
    ->ArgNames({"L", "memo_exp"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_FailedMove)->Arg(4)->Arg(8)->ArgName("L")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoObjectCell)->Arg(4)->ArgName("L")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Grid60FirstDecision)
    ->Args({4, 10})
    ->Args({4, 100})
    ->ArgNames({"L", "tail_e10"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK(BM_SIFirstDecision)
    ->Args({2, 3, 0, 0})
    ->Args({0, 3, 0, 0})
    ->Args({2, 2, 1, 0})
    ->Args({2, 3, 1, 0})
    ->Args({2, 4, 1, 0})
    ->Args({2, 6, 1, 0})
    ->Args({0, 4, 1, 0})
    ->Args({0, 8, 1, 0})
    ->ArgsProduct({{0, 2}, {4, 6, 8}, {1}, {1, 2, 3}})
    ->ArgNames({"noise", "H", "in_depth", "cut"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SIReference)
    ->ArgsProduct({{2}, {2}, {0, 1}})
    ->ArgNames({"noise", "H", "reference"})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
