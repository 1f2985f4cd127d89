#pragma once

// `ecaif status DIR`: the status a run folder's manifest.json or a suite folder's suite.json
// records, one word on stdout, for the scripts (and people) that decide whether a batch must
// run again or be resumed (scripts/slurm).

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

namespace ecaif::bench {

// Writes to `out` the status recorded in `dir`: suite.json's when `dir` is a suite folder (ecaif
// bench), else manifest.json's (a run folder): "running" (the batch has started and not ended:
// it is running, or was stopped and can be resumed) or "complete", then '\n'. Returns 0; 2 when
// `dir` holds neither record or its record cannot be read, with the reason on `err` (the
// folder, the file and what was expected) and nothing on `out`.
int PrintFolderStatus(const std::string& dir, std::ostream& out, std::ostream& err);

// Registers the `status` subcommand on `app`; its exit code (PrintFolderStatus) is left in
// `exit_code`.
void AddStatusCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
