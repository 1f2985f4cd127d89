#pragma once

// A suite: the scenario files that `ecaif bench` runs one after another with the same options,
// each as one batch (bench/run/batch.h) into its own run folder OUT/<scenario name>/
// (bench/output/suite_outputs.h describes the suite folder). By default the suite is every
// *.yaml file of scenarios/data, sorted by file name.

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/output/suite_outputs.h"
#include "bench/run/batch.h"

namespace ecaif::bench {

// Returns the scenario files of `paths`, in order: a file as it is given, a folder as its
// *.yaml files (not recursive) sorted by file name. Throws BatchInputError naming the path when
// it does not exist, or is a folder without *.yaml files.
std::vector<std::string> SuiteFiles(const std::vector<std::string>& paths);

// Resolves the suite of `files` with the options of `batch` (whose scenario_path is ignored):
// one member per file, named after its scenario, whose request is `batch` with the file, the
// first seed resolved (the scenario's own `seed` unless batch.first_seed is set), the named
// cases that the scenario has (all when batch.cases is empty; a scenario with none of them is
// left out of the suite), and out_dir = batch.out_dir / name (empty when batch.out_dir is).
// Every member is checked as RunBatch checks a request (ResolveBatch: overrides, reach against
// physics on MuJoCo, ...) before this returns, so nothing has run or been written yet. Throws
// BatchInputError, one line naming the scenario file where it concerns one: a file that does not
// load or an override (--set) that does not apply to it, two files with the same scenario name
// (naming both), a name that cannot be a sub-folder ("figures", or with a '/'), a --case that
// no scenario has, or any other bad option.
std::vector<SuiteMember> ResolveSuite(const std::vector<std::string>& files,
                                      const BatchRequest& batch);

// Merges the suite folders of the shards of one suite (`ecaif bench --shard K/N`) into `out_dir`:
// every dir must be a complete suite folder with the same scenarios (names, files, folders, in
// order); each scenario's sub-folders are merged by MergeRuns (bench/run/merge.h) into
// out_dir/<folder>, then the suite's summary.csv, figures/success.png and suite.json are
// written. Returns 0, or 2 with one line "ecaif merge: ..." on `err` when the folders are not
// shards of one suite or a scenario's merge refuses (the scenarios merged before it stay in
// out_dir, and no suite.json is written).
int MergeSuites(const std::string& out_dir, const std::vector<std::string>& dirs,
                std::ostream& out, std::ostream& err);

}  // namespace ecaif::bench
