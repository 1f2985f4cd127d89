#pragma once

// Helpers of the bench tests that run batches into folders and compare them: temporary folders
// removed at exit, and comparisons of run folders apart from the wall-clock columns.

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/cli/run_command.h"
#include "bench/output/csv_table.h"
#include "tests/bench/test_files.h"

namespace ecaif::bench::run_folders {

using testing_files::ReadAll;

// Removes the folders of FreshDir when the test program ends.
class TemporaryFolders final : public ::testing::Environment {
 public:
  void TearDown() override {
    for (const auto& dir : folders) std::filesystem::remove_all(dir);
  }
  std::vector<std::filesystem::path> folders;
};

inline TemporaryFolders* const kFolders =
    static_cast<TemporaryFolders*>(::testing::AddGlobalTestEnvironment(new TemporaryFolders));

// A new empty folder path, unique to this process (ctest runs tests in parallel).
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  kFolders->folders.push_back(dir);
  return dir;
}

// The table of a CSV file with the wall-clock columns emptied.
inline CsvTable WithoutWallClock(const std::filesystem::path& path) {
  CsvTable table = ParseCsv(ReadAll(path), path.string());
  for (const char* name : {"wall_time_s", "latency_us", "median_decision_us"}) {
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      if (table.header[c] != name) continue;
      for (auto& row : table.rows) row[c].clear();
    }
  }
  return table;
}

// Runs `request` into `dir` with `threads` workers; returns the exit code.
inline int RunInto(RunRequest request, const std::filesystem::path& dir, int threads) {
  request.batch.out_dir = dir.string();
  request.batch.threads = threads;
  request.detail = ConsoleDetail::kTotals;
  std::ostringstream out, err;
  const int code = RunScenarios(request, out, err);
  EXPECT_TRUE(err.str().empty()) << err.str();
  return code;
}

// Expects the CSV files of two run folders to be equal apart from the wall-clock columns.
inline void ExpectSameResults(const std::filesystem::path& a, const std::filesystem::path& b) {
  for (const char* file : {"episodes.csv", "decisions.csv", "placements.csv", "summary.csv"}) {
    const CsvTable ta = WithoutWallClock(a / file);
    const CsvTable tb = WithoutWallClock(b / file);
    EXPECT_EQ(ta.header, tb.header) << file;
    ASSERT_EQ(ta.rows.size(), tb.rows.size()) << file;
    for (std::size_t r = 0; r < ta.rows.size(); ++r) {
      EXPECT_EQ(ta.rows[r], tb.rows[r]) << file << " row " << r + 1;
    }
  }
  EXPECT_EQ(ReadAll(a / "placements.csv"), ReadAll(b / "placements.csv"));
  EXPECT_EQ(ReadAll(a / "scenario.yaml"), ReadAll(b / "scenario.yaml"));
}

}  // namespace ecaif::bench::run_folders
