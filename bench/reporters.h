#pragma once

// The batch's reporters (benchmark include/benchmark/reporter.h, src/csv_reporter.cc): the
// console reporter prints each episode's action trace and object route; the files reporter
// writes a run folder at the end, every file atomically:
//
//   episodes.csv    one row per episode                       (kEpisodesCsvHeader)
//   decisions.csv   one row per decision of every controller  (kDecisionsCsvHeader)
//   placements.csv  the heatmap data per case x agent          (kPlacementsCsvHeader)
//   summary.csv     success rate and interval per case x agent (kSummaryCsvHeader)
//   scenario.yaml   the resolved scenario (scenarios::SaveScenario)
//   figures/        heatmap_<case>_<agent>.png, trace_<case>_<agent>.png, success.png
//   manifest.json   versions, inputs and their hash, arguments, seeds, machine, timestamps
//
// placements.csv, summary.csv and figures/ are derived from the text of episodes.csv and
// decisions.csv alone (WriteDerivedOutputs), so `ecaif report DIR` rebuilds them exactly.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "bench/batch.h"
#include "bench/csv_table.h"
#include "scenarios/episode_runner.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {

// The header of episodes.csv, without the newline; ends with failed,error_message (STYLE.md).
// success is 0/1; timesteps as scenarios::EpisodeRecord; sim_time_s and wall_time_s in
// seconds; failures counts sent actions whose outcome was "failed"; object_route the labels
// joined by " -> "; final_target a label; failed 1 when the episode threw (error_message says
// why; the route and final_target are then empty).
extern const char kEpisodesCsvHeader[];
// The header of decisions.csv, without the newline. action is Move(UR5e,P7) / Stop(COBOTTA)
// (CSV-quoted, as it holds a comma); sent 0/1; probability the action marginal; G pymdp's sign;
// latency_us the decision's wall time in microseconds; outcome as scenarios::OutcomeName or
// "not_sent".
extern const char kDecisionsCsvHeader[];
// The header of placements.csv: one row per case x agent x grid point, in grid order; count is
// the number of occurrences of the point in the object routes of that case x agent's episodes
// (consecutive repeats are already dropped from a route): the paper's heatmap data.
extern const char kPlacementsCsvHeader[];
// The header of summary.csv: one row per case x agent. runs counts every episode (failed ones
// too), successes the successful ones, success_rate = successes / runs with its 95% Wilson
// interval ci_low..ci_high; mean_timesteps is over the episodes that did not fail (0 when all
// failed), median_decision_us the median decision latency (0 when there was no decision).
extern const char kSummaryCsvHeader[];

// Returns one decisions.csv row per decision of `result`, each ending in '\n'.
std::string DecisionRows(const scenarios::Scenario& scenario,
                         const scenarios::EpisodeResult& result);

// Returns the episodes.csv row of `result` ending in '\n'; failed is 1 and error_message
// `error` (CSV-quoted when needed) when `error` is not empty.
std::string EpisodeRow(const scenarios::Scenario& scenario, const scenarios::EpisodeResult& result,
                       const std::string& error);

// How much the console reporter prints per episode.
enum class ConsoleDetail {
  kTotals,     // nothing per episode
  kEpisodes,   // one line per episode: outcome, sent actions, object route
  kDecisions,  // as kEpisodes, plus one line per decision
};

// Prints a header line at Begin; per episode what `detail` asks for (the outcome, the sent
// actions as "UR5e->P7, UR5e->P12" and the object's route as "P7 -> P12"; a failed episode as
// "FAILED: message"); at End a table with one line per case x agent (runs, successes, success
// rate and 95% Wilson interval, failed episodes) and the batch's totals.
class ConsoleReporter final : public Reporter {
 public:
  // `out` must outlive the reporter.
  ConsoleReporter(std::ostream& out, ConsoleDetail detail);
  void Begin(const BatchInfo& info) override;
  void Episode(const EpisodeReport& report) override;
  void End(const BatchTotals& totals) override;

 private:
  struct Tally {
    std::string case_name;
    std::string agent;
    int runs = 0;
    int successes = 0;
    int failed = 0;
  };

  std::ostream& out_;
  ConsoleDetail detail_;
  scenarios::Scenario scenario_;
  std::vector<Tally> tallies_;
};

// Collects the rows in memory and writes the run folder `dir` at End (see the file comment),
// creating `dir` and `dir`/figures when missing. Each file is written atomically; manifest.json
// comes last. End throws std::runtime_error naming the file that could not be written.
class FilesReporter final : public Reporter {
 public:
  explicit FilesReporter(std::filesystem::path dir);
  void Begin(const BatchInfo& info) override;
  void Episode(const EpisodeReport& report) override;
  void End(const BatchTotals& totals) override;

 private:
  std::filesystem::path dir_;
  BatchInfo info_;
  std::string episodes_;
  std::string decisions_;
};

// Writes placements.csv, summary.csv and figures/ into `dir` (atomically, creating figures/),
// from the text of episodes.csv and decisions.csv and the scenario (grid, labels, targets, T).
// Groups are the case x agent pairs in the order they first appear in `episodes`. Throws
// std::runtime_error naming the file and line for a table that lacks a column, a case that is
// not in the scenario, an unknown agent, point or action label, or a number that does not
// parse; and naming the file for one that cannot be written.
void WriteDerivedOutputs(const scenarios::Scenario& scenario, const CsvTable& episodes,
                         const CsvTable& decisions, const std::filesystem::path& dir);

// Creates `dir` when missing and checks that a file can be created in it (a probe file that is
// removed again). Throws std::runtime_error "DIR: cannot be written (reason)" otherwise.
void PrepareOutputDir(const std::filesystem::path& dir);

// Returns the manifest of a finished batch (pretty-printed JSON ending in '\n'). The hash is
// the SHA-256 (hex) of `scenario_yaml`, the resolved scenario text written beside it.
std::string ManifestJson(const BatchInfo& info, const BatchTotals& totals,
                         const std::string& scenario_yaml);

// Returns this process's command line (/proc/self/cmdline), empty when it cannot be read.
std::vector<std::string> ProcessArguments();

}  // namespace ecaif::bench
