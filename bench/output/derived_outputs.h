#pragma once

// What a run folder derives from its episodes.csv and decisions.csv alone: placements.csv,
// summary.csv and figures/ (`ecaif report`, `ecaif merge` and the files reporter all write them
// here, so the three agree byte for byte).

#include <filesystem>

#include "bench/output/csv_table.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {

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

}  // namespace ecaif::bench
