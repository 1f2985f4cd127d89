#pragma once

// The batch's reporters (benchmark include/benchmark/reporter.h, src/csv_reporter.cc): the
// console reporter prints each episode's action trace and object route; the files reporter
// streams the rows of every finished episode to disk and completes the run folder at the end:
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
//
// While the batch runs, the folder holds scenario.yaml, a manifest.json whose "status" is
// "running", and episodes.csv.partial and decisions.csv.partial, to which the rows of every
// episode are appended and flushed as it is delivered (its decisions first, then its episode
// row). At the end the derived files are written, the partial files are renamed onto
// episodes.csv and decisions.csv, and manifest.json is rewritten with "status": "complete".
// A run killed at any point can be completed with `--resume DIR` (ScanPartialRun): the rows
// of the complete episodes are kept, and the batch goes on after them.

#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "bench/batch.h"
#include "bench/csv_table.h"
#include "scenarios/episode_runner.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {

// The header of episodes.csv, without the newline; ends with failed,error_message (STYLE.md).
// condition is the batch condition's name (Condition::name: "default" without a sweep);
// success is 0/1; timesteps as scenarios::EpisodeRecord; sim_time_s and wall_time_s in
// seconds; failures counts sent actions whose outcome was "failed"; object_route the labels
// joined by " -> "; final_target a label; slips, disturbances, noisy_observations and
// dropped_observations count the faults injected into the episode (scenario `faults`; 0 when
// off; noisy and dropped count observed values); failed 1 when the episode threw
// (error_message says why, on one line; the route and final_target are then empty).
extern const char kEpisodesCsvHeader[];
// The header of decisions.csv, without the newline. condition, case, agent and seed name the
// episode; action is Move(UR5e,P7) / Stop(COBOTTA)
// (CSV-quoted, as it holds a comma); sent 0/1; probability the action marginal; G pymdp's sign;
// latency_us the decision's wall time in microseconds; outcome as scenarios::OutcomeName or
// "not_sent".
extern const char kDecisionsCsvHeader[];
// The header of placements.csv: one row per condition x case x agent x grid point, in grid
// order; count is
// the number of occurrences of the point in the object routes of that case x agent's episodes
// (consecutive repeats are already dropped from a route): the paper's heatmap data.
extern const char kPlacementsCsvHeader[];
// The header of summary.csv: one row per condition x case x agent. runs counts every episode
// (failed ones too), successes the successful ones, success_rate = successes / runs with its 95%
// Wilson interval ci_low..ci_high; mean_timesteps is over the episodes that did not fail (0 when
// all failed), median_decision_us the median decision latency (0 when there was no decision).
extern const char kSummaryCsvHeader[];

// Returns one decisions.csv row per decision of `result` in condition `condition`, each
// ending in '\n'.
std::string DecisionRows(const scenarios::Scenario& scenario, const std::string& condition,
                         const scenarios::EpisodeResult& result);

// Returns the episodes.csv row of `result` in condition `condition`, ending in '\n'; failed is
// 1 and error_message `error` (line breaks replaced by spaces, CSV-quoted when needed) when
// `error` is not empty.
std::string EpisodeRow(const scenarios::Scenario& scenario, const std::string& condition,
                       const scenarios::EpisodeResult& result, const std::string& error);

// How much the console reporter prints per episode.
enum class ConsoleDetail {
  kTotals,     // nothing per episode
  kEpisodes,   // one line per episode: outcome, sent actions, object route
  kDecisions,  // as kEpisodes, plus one line per decision
};

// Prints a header line at Begin (with the shard and the episodes a resumed run skips); per
// episode what `detail` asks for (the outcome, the sent
// actions as "UR5e->P7, UR5e->P12" and the object's route as "P7 -> P12"; a failed episode as
// "FAILED: message"); at End a table with one line per case x agent (runs, successes, success
// rate and 95% Wilson interval, failed episodes; one block per condition of a sweep) and the
// batch's totals.
class ConsoleReporter final : public Reporter {
 public:
  // `out` must outlive the reporter.
  ConsoleReporter(std::ostream& out, ConsoleDetail detail);
  void Begin(const BatchInfo& info) override;
  void Episode(const EpisodeReport& report) override;
  void End(const BatchTotals& totals) override;

 private:
  struct Tally {
    std::string condition;
    std::string case_name;
    std::string agent;
    int runs = 0;
    int successes = 0;
    int failed = 0;
  };

  std::ostream& out_;
  ConsoleDetail detail_;
  BatchInfo info_;
  std::vector<Tally> tallies_;
};

// The name of the file the rows of `csv_name` ("episodes.csv") stream to while a batch runs.
std::string PartialName(const std::string& csv_name);

// The rows an interrupted run left in its folder: the complete episodes at the start of its
// episode list, and their decisions.
struct PartialRun {
  // Number of complete episodes (BatchInfo::episodes[0 .. episodes - 1]).
  std::size_t episodes = 0;
  // episodes.csv and decisions.csv text of those episodes: header, then their rows.
  std::string episodes_csv;
  std::string decisions_csv;
};

// Reads the partial (or, after a kill during the final renames, the final) episodes and
// decisions files of the run folder `dir` of batch `info` and returns the complete episodes:
// an episode row is complete when its line ends in '\n', and only the decision rows of those
// episodes are kept (a decision row of the next episode, or a line cut short, is dropped).
// A missing file (a run killed while it started) holds no rows.
// Throws std::runtime_error naming the file and line when a file is unreadable, its
// header differs from the current one, or a row's condition, case, agent and seed are not the
// next episode of `info` (the folder holds another batch).
PartialRun ScanPartialRun(const std::filesystem::path& dir, const BatchInfo& info);

// Streams the rows of every episode to the run folder `dir` and completes it at End (see the
// file comment), creating `dir` and `dir`/figures when missing. Without `resume`, Begin starts a
// new folder (scenario.yaml and a running manifest.json written atomically, empty partial
// files with their headers); with it, Begin rewrites the partial files to the rows of
// `resume` (what ScanPartialRun found) and appends after them. Begin, Episode and End throw
// std::runtime_error naming the file that could not be written.
class FilesReporter final : public Reporter {
 public:
  explicit FilesReporter(std::filesystem::path dir, std::optional<PartialRun> resume = {});
  void Begin(const BatchInfo& info) override;
  void Episode(const EpisodeReport& report) override;
  void End(const BatchTotals& totals) override;

 private:
  // appends `text` to the partial file `out` (of `name`) and flushes it to the system
  void Append(std::ofstream& out, const std::string& name, const std::string& text);

  std::filesystem::path dir_;
  std::optional<PartialRun> resume_;
  BatchInfo info_;
  std::string scenario_yaml_;
  std::string episodes_;
  std::string decisions_;
  std::ofstream episodes_out_;
  std::ofstream decisions_out_;
};

// Writes placements.csv, summary.csv and figures/ into `dir` (atomically, creating figures/),
// from the text of episodes.csv and decisions.csv and the scenario (grid, labels, targets, T).
// Groups are the condition x case x agent triples in the order they first appear in `episodes`.
// Figures are named after the case and agent (heatmap_S1b_ecaif.png, success.png) when every
// row's condition is "default"; otherwise the n-th condition to appear (1-based) prefixes them
// (heatmap_c2_S1b_ecaif.png, success_c2.png) and their titles name it. Tables without a
// condition column (run folders of ecaif before sweeps) are one condition, "default". Throws
// std::runtime_error naming the file and line for a table that lacks a column, a case that is
// not in the scenario, an unknown agent, point or action label, or a number that does not
// parse; and naming the file for one that cannot be written.
void WriteDerivedOutputs(const scenarios::Scenario& scenario, const CsvTable& episodes,
                         const CsvTable& decisions, const std::filesystem::path& dir);

// Creates `dir` when missing and checks that a file can be created in it (a probe file that is
// removed again). Throws std::runtime_error "DIR: cannot be written (reason)" otherwise.
void PrepareOutputDir(const std::filesystem::path& dir);

// What a manifest says about the rows of its folder.
struct ManifestCounts {
  // "running" while the batch runs, "complete" after End.
  std::string status = "complete";
  // Rows of episodes.csv, failed ones among them, and how many an earlier run had left
  // (resumed; 0 for a run that was not interrupted).
  std::size_t episodes = 0;
  std::size_t failed = 0;
  std::size_t resumed = 0;
};

// Returns the manifest of a batch (pretty-printed JSON ending in '\n'): versions, the request
// (everything --resume and `ecaif merge` need: "request"), the conditions, the shard,
// `counts`, machine and times. The hash is the SHA-256 (hex) of `scenario_yaml`, the resolved
// scenario text written beside it. `totals` may be null while the batch runs (no end time).
std::string ManifestJson(const BatchInfo& info, const BatchTotals* totals,
                         const ManifestCounts& counts, const std::string& scenario_yaml);

// Returns the SHA-256 of `text` in lowercase hex.
std::string Sha256Hex(const std::string& text);

// What --resume reads back from a run folder's manifest.json.
struct RunManifest {
  // The manifest's "request" as a request (out_dir = the folder; arguments and make_world
  // left empty).
  BatchRequest request;
  // The manifest's "status": "running" or "complete" (ManifestCounts::status).
  std::string status;
};

// Reads the manifest.json in `dir`. Throws std::runtime_error naming the file and the field
// when it cannot be read, is not JSON, or lacks or mistypes a field.
RunManifest ReadRunManifest(const std::filesystem::path& dir);

// Returns this process's command line (/proc/self/cmdline), empty when it cannot be read.
std::vector<std::string> ProcessArguments();

}  // namespace ecaif::bench
