#pragma once

// `ecaif merge OUT DIR...`: joins the run folders of the shards of one batch into one
// (bench/run/merge.h).

#include <CLI/CLI.hpp>

namespace ecaif::bench {

// Registers the `merge` subcommand on `app`; its exit code (MergeRuns) is left in `exit_code`.
void AddMergeCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
