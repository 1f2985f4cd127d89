#pragma once

// `ecaif run SCENARIO`: runs scenario cases with EC-AIF and/or the agent-centric baseline on a
// world backend (Algorithm 1, scenarios/episode_runner.h), prints the action traces and the
// object's routes, and writes decisions.csv, episodes.csv and the resolved scenario.yaml.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/episode_runner.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {

// Options of one `ecaif run`.
struct RunRequest {
  // The scenario file (YAML, docs/scenarios.md).
  std::string scenario_path;
  // KEY=VALUE overrides applied after the file (scenarios::LoadScenario), in order.
  std::vector<std::string> overrides;
  // Case names to run, in this order; empty runs every case of the scenario.
  std::vector<std::string> cases;
  // "ecaif", "aif" or "both" (EC-AIF first).
  std::string agent = "both";
  // World backend: "symbolic" (scenarios/symbolic_world.h) or "mujoco" (scenarios/mujoco_world.h).
  std::string backend = "symbolic";
  // First seed; unset takes the scenario's `seed`.
  std::optional<std::uint64_t> seed;
  // Number of seeds per case and agent, >= 1: seeds seed .. seed + seeds - 1.
  int seeds = 1;
  // Output folder (created if missing); empty writes no files.
  std::string out_dir;
  // Print every decision of every episode (default: only when seeds == 1).
  bool verbose = false;
};

// Receives a run's episodes (benchmark's Reporter shape: begin, one call per run, end).
class RunReporter {
 public:
  virtual ~RunReporter() = default;
  // Called once before the first episode.
  virtual void Begin(const scenarios::Scenario& scenario) = 0;
  // Called once per episode, in run order. `error` is empty unless the episode threw, in which
  // case `result` holds only the episode's case, agent and seed.
  virtual void Episode(const scenarios::EpisodeResult& result, const std::string& error) = 0;
  // Called once after the last episode; may throw std::runtime_error (e.g. a file not written).
  virtual void End() = 0;
};

// The CSV header of decisions.csv (SPEC.md section 4), without the newline.
extern const char kDecisionsCsvHeader[];
// The CSV header of episodes.csv, ending with failed,error_message (STYLE.md), no newline.
extern const char kEpisodesCsvHeader[];

// Returns one decisions.csv row per decision of `result`, each ending in '\n'. Actions are
// written Move(UR5e,P7) / Stop(COBOTTA) with point labels (aliases where defined).
std::string DecisionRows(const scenarios::Scenario& scenario,
                         const scenarios::EpisodeResult& result);

// Returns the episodes.csv row of `result` ending in '\n'; failed is 1 and error_message
// `error` (CSV-quoted) when `error` is not empty.
std::string EpisodeRow(const scenarios::Scenario& scenario,
                       const scenarios::EpisodeResult& result, const std::string& error);

// Runs `request`, printing traces to `out` and problems to `err`. Returns the exit code: 0 when
// every episode ran (successful or not), 1 when some episode threw (its row has failed=1), 2 on
// bad input (scenario file, override, case name, backend), with one line on `err`.
int RunScenarios(const RunRequest& request, std::ostream& out, std::ostream& err);

// Registers the `run` subcommand on `app`.
void AddRunCommand(CLI::App& app);

}  // namespace ecaif::bench
