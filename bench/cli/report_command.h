#pragma once

// `ecaif report DIR`: rebuilds a run folder's placements.csv, summary.csv and figures/ from its
// episodes.csv and decisions.csv, with the grid, labels and targets of its scenario.yaml
// (bench/output/derived_outputs.h, WriteDerivedOutputs). The rebuilt files equal the ones the run
// wrote.

#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

namespace ecaif::bench {

// Rebuilds the derived outputs of run folder `dir`, every file atomically, and prints one line
// naming what it wrote on `out`. Returns 0 on success and 2 on bad input (a missing or
// unreadable file, a scenario.yaml that does not load, a CSV that does not parse or does not
// match the scenario, a folder that cannot be written) with one line "ecaif report: ..." on
// `err`; nothing is written then. A suite folder (suite.json, bench/output/suite_outputs.h) is
// rebuilt scenario by scenario, then its summary.csv and figures/success.png (a scenario
// whose input is bad stops it there, after the scenarios before it were rebuilt).
int RebuildReport(const std::string& dir, std::ostream& out, std::ostream& err);

// Registers the `report` subcommand on `app`; its exit code (RebuildReport) is left in
// `exit_code`.
void AddReportCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
