#pragma once

// `ecaif run SCENARIO` (and each scenario of `ecaif bench`, bench/cli/bench_command.h): batches of
// scenario cases with EC-AIF and/or the agent-centric baseline (bench/run/batch.h), the traces on
// the console (bench/output/console_reporter.h) and, with --out, the run folder (episodes.csv,
// decisions.csv, placements.csv, summary.csv, scenario.yaml, manifest.json, figures/).

#include <iosfwd>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "bench/output/console_reporter.h"
#include "bench/output/partial_run.h"
#include "bench/run/batch.h"

namespace ecaif::bench {

// Options of one `ecaif run` or `ecaif bench`.
struct RunRequest {
  // What runs; batch.out_dir empty writes no files.
  BatchRequest batch;
  // What the console shows per episode: `ecaif run` prints episode lines, and decisions too
  // when it runs one seed or --verbose is given; `ecaif bench` prints only the totals table.
  ConsoleDetail detail = ConsoleDetail::kEpisodes;
  // The command's name in error messages ("run", "bench").
  std::string command = "run";
  // --resume DIR: complete the interrupted run in DIR instead of `batch` (whose fields other
  // than threads are then ignored): the batch of DIR/manifest.json, after the episodes whose
  // rows are already on disk (ScanPartialRun). Empty (the default): a new run.
  std::string resume_dir;
  // With resume_dir: worker threads to use instead of the manifest's (results do not depend on
  // them); unset keeps the manifest's.
  std::optional<int> resume_threads;
};

// A run whose inputs have been checked (PrepareRun), ready for StartRun.
struct PreparedRun {
  // What runs: the request's batch, or for --resume the manifest's batch after the done episodes.
  BatchRequest batch;
  // For --resume: the rows the interrupted run left (none for a new run).
  std::optional<PartialRun> partial;
  // For --resume of a finished run: nothing to run.
  bool complete = false;
};

// Checks the inputs of `request` (the batch, or for --resume the folder and manifest it
// completes, as RunScenarios describes) without writing anything, into `prepared`. Returns 0, or
// 2 after one line "ecaif COMMAND: ..." on `err`.
int PrepareRun(const RunRequest& request, PreparedRun& prepared, std::ostream& err);

// Checks and creates the output folder of a prepared run (nothing without one, or when it is
// complete): a new run refuses a folder that holds an interrupted run. Returns 0, or 2 after one
// line "ecaif COMMAND: --out: ..." on `err`.
int PrepareRunFolder(const RunRequest& request, const PreparedRun& prepared, std::ostream& err);

// Runs a prepared run with the console reporter (request.detail) and, with an output folder, the
// files reporter. Returns 0, 1 or 2 as RunScenarios; `totals`, when not null, receives the
// batch's totals when it ran.
int StartRun(const RunRequest& request, PreparedRun prepared, std::ostream& out, std::ostream& err,
             std::ostream* progress, BatchTotals* totals = nullptr);

// Runs `request`, printing to `out` and problems to `err`; `progress`, when not null, receives
// the progress line (bench/run/batch.h). Checks the input, then the output folder, before any
// episode runs. Returns the exit code: 0 when every episode ran (successful or not), 1 when some
// episode threw (its row has failed=1) or a result file could not be written, 2 on bad input
// (scenario file, override, case, agent, backend, seeds, threads, shard, sweep, an --out folder
// that cannot be written or holds an interrupted run; for --resume a folder without a manifest,
// with another scenario now, or a finished run), with one line "ecaif COMMAND: ..." on `err`
// and no file written.
int RunScenarios(const RunRequest& request, std::ostream& out, std::ostream& err,
                 std::ostream* progress = nullptr);

// Registers the `run` subcommand on `app`; its exit code (RunScenarios) is left in `exit_code`.
void AddRunCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
