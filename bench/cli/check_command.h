#pragma once

// `ecaif check DIR --expect FILE`: compares a run's success rates with expected bands.
//
// FILE (YAML, format ecaif-expect/1) names, per case and agent, the band [min, max] that the
// success rate must stay in:
//
//   format: ecaif-expect/1
//   cases:
//     S1b: {ecaif: [0.95, 1.0], aif: [0.0, 0.10]}
//
// A rate leaves its band only when its whole 95% Wilson interval lies outside the band, so a
// run with few seeds does not fail by chance: 8 successes out of 8 (interval [0.68, 1]) is
// consistent with a band [0.95, 1], while 5 out of 8 (interval [0.31, 0.86]) is not.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/output/csv_table.h"
#include "bench/output/statistics.h"

namespace ecaif::bench {

// A malformed expectation file; what() reads "FILE:LINE:COLUMN: what was expected, found".
class ExpectationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The expected band of one case and agent; 0 <= min <= max <= 1.
struct SuccessBand {
  std::string case_name;
  std::string agent;  // "ecaif" or "aif", as in summary.csv
  double min = 0.0;
  double max = 1.0;
};

// Reads an expectation file; throws ExpectationError on any error (unknown keys, a band that
// is not two numbers in [0, 1] with min <= max, an agent other than ecaif/aif).
std::vector<SuccessBand> LoadExpectations(const std::filesystem::path& path);

// How one case and agent fared.
enum class Verdict { kInside, kOutside, kMissing };

// One line of the check's table.
struct CheckLine {
  SuccessBand band;
  Verdict verdict = Verdict::kMissing;
  int runs = 0;
  int successes = 0;
  Proportion rate;  // with its 95% Wilson interval
};

// Checks every band against the rows of condition `condition` of a summary.csv table (columns
// condition, case, agent, runs, successes; a table without a condition column has only one). A
// band whose case and agent have no row is kMissing. Throws CsvError on a malformed table.
std::vector<CheckLine> CheckSuccessRates(const CsvTable& summary,
                                         const std::vector<SuccessBand>& bands,
                                         const std::string& condition = "default");

// Returns the table the command prints: one line per band with runs, rate, interval, band and
// verdict (ok / OUTSIDE / MISSING), then a closing line "check: N passed, M failed" (bands kept,
// bands left or missing).
std::string FormatCheck(const std::vector<CheckLine>& lines);

// Registers `check`: exit 0 when every rate is inside its band, 1 when one is outside or
// missing, 2 for unreadable or malformed input (one line naming the file and place); the code
// is left in `exit_code`.
void AddCheckCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
