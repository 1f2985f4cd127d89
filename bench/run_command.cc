#include "bench/run_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "bench/reporters.h"

namespace ecaif::bench {
namespace {

// the agents of --agent ecaif|aif|both
std::vector<scenarios::AgentKind> AgentsOf(const std::string& agent) {
  if (agent == "ecaif") return {scenarios::AgentKind::kEcaif};
  if (agent == "aif") return {scenarios::AgentKind::kBaseline};
  return {scenarios::AgentKind::kEcaif, scenarios::AgentKind::kBaseline};
}

// the paper's scenario: relative to the working directory, else in the source tree
std::string PaperScenarioPath() {
  const std::filesystem::path relative = "scenarios/data/paper.yaml";
  if (std::filesystem::exists(relative)) return relative.string();
  return (std::filesystem::path(ECAIF_SOURCE_DIR) / relative).string();
}

// the progress line goes to a terminal stderr, and only when stdout does not share the terminal
// with per-episode lines
std::ostream* ProgressStream(ConsoleDetail detail) {
  if (isatty(STDERR_FILENO) == 0) return nullptr;
  if (detail != ConsoleDetail::kTotals && isatty(STDOUT_FILENO) != 0) return nullptr;
  return &std::cerr;
}

}  // namespace

int RunScenarios(const RunRequest& request, std::ostream& out, std::ostream& err,
                 std::ostream* progress) {
  const std::string prefix = "ecaif " + request.command + ": ";
  // inputs, then the output folder: every problem here is the user's, on one line
  try {
    ResolveBatch(request.batch);
  } catch (const BatchInputError& e) {
    err << prefix << e.what() << "\n";
    return 2;
  }
  if (!request.batch.out_dir.empty()) {
    try {
      PrepareOutputDir(request.batch.out_dir);
    } catch (const std::exception& e) {
      err << prefix << "--out: " << e.what() << "\n";
      return 2;
    }
  }

  // the batch: a failing episode is a failed row, and the batch goes on
  ConsoleReporter console(out, request.detail);
  std::vector<Reporter*> reporters = {&console};
  std::unique_ptr<FilesReporter> files;
  if (!request.batch.out_dir.empty()) {
    files = std::make_unique<FilesReporter>(request.batch.out_dir);
    reporters.push_back(files.get());
  }
  try {
    const BatchTotals totals = RunBatch(request.batch, reporters, progress);
    return totals.failed > 0 ? 1 : 0;
  } catch (const BatchInputError& e) {
    err << prefix << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << prefix << e.what() << "\n";
    return 1;
  }
}

void AddRunCommand(CLI::App& app) {
  auto request = std::make_shared<RunRequest>();
  auto agent = std::make_shared<std::string>("both");
  auto seed = std::make_shared<std::uint64_t>(0);
  auto verbose = std::make_shared<bool>(false);
  BatchRequest& batch = request->batch;
  CLI::App* command = app.add_subcommand(
      "run", "Run scenario cases with EC-AIF and/or the agent-centric baseline (Algorithm 1)");
  command->add_option("SCENARIO", batch.scenario_path, "Scenario file (YAML)")->required();
  command->add_option("--case", batch.cases, "Case(s) to run, in this order (default: all)");
  command->add_option("--agent", *agent, "ecaif, aif or both (default; EC-AIF first)")
      ->check(CLI::IsMember({"ecaif", "aif", "both"}));
  command->add_option("--backend", batch.backend, "World backend: symbolic (default) or mujoco");
  CLI::Option* seed_option =
      command->add_option("--seed", *seed, "First seed (default: the scenario's seed)");
  command->add_option("--seeds", batch.seeds,
                      "Seeds per case and agent: seed .. seed+N-1 (default 1)");
  command->add_option("--threads", batch.threads,
                      "Worker threads, >= 1 (default 1); results do not depend on it");
  command->add_option("--out", batch.out_dir,
                      "Output folder: episodes.csv, decisions.csv, placements.csv, summary.csv, "
                      "scenario.yaml, manifest.json, figures/ (default: no files)");
  command->add_option("--set", batch.overrides,
                      "Scenario override KEY=VALUE, e.g. agent.policy_len=3 (repeatable)");
  command->add_flag("--verbose", *verbose,
                    "Print every decision of every episode (default: only with one seed)");
  command->add_flag(
      "--frames", batch.frames,
      "With --backend mujoco: render the first seed of each case x agent as a motion sequence, "
      "figures/frames_<case>_<agent>.png");
  command->callback([request, agent, seed, seed_option, verbose]() {
    request->batch.agents = AgentsOf(*agent);
    if (seed_option->count() > 0) request->batch.first_seed = *seed;
    request->batch.arguments = ProcessArguments();
    request->detail = *verbose || request->batch.seeds == 1 ? ConsoleDetail::kDecisions
                                                            : ConsoleDetail::kEpisodes;
    request->command = "run";
    const int code = RunScenarios(*request, std::cout, std::cerr, ProgressStream(request->detail));
    if (code != 0) std::exit(code);
  });
}

void AddBenchCommand(CLI::App& app) {
  auto request = std::make_shared<RunRequest>();
  auto seed = std::make_shared<std::uint64_t>(0);
  BatchRequest& batch = request->batch;
  batch.scenario_path = PaperScenarioPath();
  batch.backend = "mujoco";
  batch.seeds = 100;
  batch.threads = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  batch.out_dir = "runs/bench";
  CLI::App* command = app.add_subcommand(
      "bench",
      "The default matrix: every case of the paper's scenario x EC-AIF and the baseline x N seeds");
  command->add_option("--out", batch.out_dir, "Output folder (default runs/bench)");
  command->add_option("--seeds", batch.seeds, "Seeds per case and agent (default 100)");
  command->add_option("--threads", batch.threads,
                      "Worker threads, >= 1 (default: the hardware threads, " +
                          std::to_string(batch.threads) + " here)");
  command->add_option("--backend", batch.backend, "World backend: mujoco (default) or symbolic");
  command->add_flag("--frames", batch.frames,
                    "Render the first seed of each case x agent as a motion sequence, "
                    "figures/frames_<case>_<agent>.png");
  CLI::Option* seed_option =
      command->add_option("--seed", *seed, "First seed (default: the scenario's seed)");
  command->add_option("--set", batch.overrides,
                      "Scenario override KEY=VALUE, e.g. agent.policy_len=3 (repeatable)");
  command->add_option("--scenario", batch.scenario_path,
                      "Scenario file (default: scenarios/data/paper.yaml)");
  command->callback([request, seed, seed_option]() {
    if (seed_option->count() > 0) request->batch.first_seed = *seed;
    request->batch.arguments = ProcessArguments();
    request->detail = ConsoleDetail::kTotals;
    request->command = "bench";
    const int code = RunScenarios(*request, std::cout, std::cerr, ProgressStream(request->detail));
    if (code != 0) std::exit(code);
  });
}

}  // namespace ecaif::bench
