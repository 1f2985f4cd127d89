#pragma once

// `ecaif bench [SCENARIOS...]`: the main job, a suite (bench/run/suite.h) of scenario files run
// one after another with the same options, each into OUT/<scenario name>/ as `ecaif run FILE
// --out OUT/<scenario name>` would write it, then the suite's summary.csv, figures/success.png
// and suite.json (bench/output/suite_outputs.h). The console shows, per scenario, its header line
// and table (ConsoleDetail::kTotals), then one line with the suite's totals.

#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/cli/run_command.h"

namespace ecaif::bench {

// Options of one `ecaif bench`.
struct SuiteRequest {
  // Scenario files or folders (a folder: its *.yaml files, sorted by name); empty: the default
  // suite, DefaultSuitePath().
  std::vector<std::string> paths;
  // The options of every scenario; run.batch.scenario_path is ignored, run.batch.out_dir is the
  // suite folder (empty: no files), run.batch.cases filters each scenario's cases (a scenario
  // with none of them is left out). run.resume_dir: complete the interrupted suite folder there
  // (its suite.json's scenarios and requests), or, when the folder is one run folder (no
  // suite.json), that run as `ecaif run --resume` does.
  RunRequest run;
};

// Returns the folder of the default suite: scenarios/data relative to the working directory
// when it exists, else in the source tree.
std::string DefaultSuitePath();

// Runs the suite of `request`, printing to `out`, problems to `err` and the progress line of
// each scenario to `progress` when not null. Every scenario's inputs are checked (RunScenarios'
// checks, plus ResolveSuite's: duplicate names, --set keys, --case), then every output folder,
// before any episode runs; bad input is one line "ecaif bench: ..." on `err`, exit code 2 and no
// file written. Returns 0 when every episode ran, 1 when some episode failed or a file could
// not be written, 2 on bad input.
int RunSuite(const SuiteRequest& request, std::ostream& out, std::ostream& err,
             std::ostream* progress = nullptr);

// Registers the `bench` subcommand on `app`: every case of every scenario of the suite x both
// agents x --seeds seeds (default 100) on --backend (default mujoco), into --out (default
// runs/bench). Its exit code is left in `exit_code`.
void AddBenchCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
