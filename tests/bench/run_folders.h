#pragma once

// Helpers of the bench tests that run batches into folders and compare them: temporary folders
// removed at exit, and comparisons of run folders apart from the wall-clock columns.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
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
  std::filesystem::path dir =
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

// Runs `args` (a program and its arguments, the program's stdout to /dev/null) in a child process
// and kills it with SIGKILL once the file at `file` holds at least `lines` complete lines (or
// after 120 s). Returns true when the child was killed, false when it ended before.
inline bool KillOnceLinesAreWritten(const std::vector<std::string>& args,
                                    const std::filesystem::path& file, std::size_t lines) {
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  const auto written = [&] {
    const std::string text = ReadAll(file);
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (written() < lines && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

}  // namespace ecaif::bench::run_folders
