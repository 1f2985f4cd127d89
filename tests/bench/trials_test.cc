// Runs of several trials (--trials K): the trial column only when K > 1, results independent of
// the thread count, shards and resume by whole sequences, check and compare trial by trial, and
// the learning-curve figure.

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/cli/run_command.h"
#include "bench/output/comparison.h"
#include "bench/output/csv_table.h"
#include "bench/output/expectations.h"
#include "bench/run/merge.h"
#include "tests/bench/run_folders.h"
#include "tests/bench/test_files.h"
#include "tests/sanitizers.h"

namespace ecaif::bench {
namespace {

using run_folders::ExpectSameResults;
using run_folders::FreshDir;
using run_folders::RunInto;
using run_folders::WithoutWallClock;
using testing_files::ReadAll;

namespace fs = std::filesystem;

constexpr char kUnknownObstacle[] = "scenarios/data/unknown_obstacle.yaml";

RunRequest Trials(int seeds, int trials) {
  RunRequest request;
  request.batch.scenario_path = kUnknownObstacle;
  request.batch.cases = {"U2", "U3"};
  request.batch.seeds = seeds;
  request.batch.trials = trials;
  return request;
}

// the rows of `table` whose column `name` is `value`
std::vector<std::vector<std::string>> RowsWhere(const CsvTable& table, const std::string& name,
                                                const std::string& value) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : table.rows) {
    if (row[table.Column(name)] == value) rows.push_back(row);
  }
  return rows;
}

TEST(TrialsTest, SeveralTrialsAddATrialColumnAndTrialOneIsTheRunOfOneTrial) {
  const fs::path one = FreshDir("ecaif_trials_one");
  const fs::path three = FreshDir("ecaif_trials_three");
  ASSERT_EQ(RunInto(Trials(2, 1), one, 1), 0);
  ASSERT_EQ(RunInto(Trials(2, 3), three, 1), 0);
  const CsvTable single = WithoutWallClock(one / "episodes.csv");
  const CsvTable episodes = WithoutWallClock(three / "episodes.csv");
  EXPECT_EQ(std::find(single.header.begin(), single.header.end(), "trial"), single.header.end());
  ASSERT_EQ(episodes.header[4], "trial");
  EXPECT_EQ(episodes.header[3], "seed");
  // canonical order: case, agent, seed, then trial
  ASSERT_EQ(episodes.rows.size(), 2U * 2 * 2 * 3);
  EXPECT_EQ(episodes.rows[0][4], "1");
  EXPECT_EQ(episodes.rows[1][4], "2");
  EXPECT_EQ(episodes.rows[2][4], "3");
  EXPECT_EQ(episodes.rows[3][3], "1");
  // the first trial of every seed is the episode of the run of one trial
  std::vector<std::vector<std::string>> first = RowsWhere(episodes, "trial", "1");
  for (auto& row : first) row.erase(row.begin() + 4);
  EXPECT_EQ(first, single.rows);
  // decisions too carry the trial; summary and placements have a row per trial
  EXPECT_EQ(WithoutWallClock(three / "decisions.csv").header[4], "trial");
  const CsvTable summary = ParseCsv(ReadAll(three / "summary.csv"), "summary.csv");
  ASSERT_EQ(summary.header[3], "trial");
  EXPECT_EQ(summary.rows.size(), 2U * 2 * 3);
  EXPECT_EQ(ParseCsv(ReadAll(three / "placements.csv"), "placements.csv").header[3], "trial");
  EXPECT_TRUE(fs::exists(three / "figures" / "learning.png"));
  EXPECT_FALSE(fs::exists(one / "figures" / "learning.png"));
  // EC-AIF learns in U2: every trial succeeds, and the third goes through P9 at once
  for (const auto& row : RowsWhere(episodes, "agent", "ecaif")) {
    if (row[1] != "U2") continue;
    EXPECT_EQ(row[episodes.Column("success")], "1");
    if (row[4] == "3") {
      EXPECT_EQ(row[episodes.Column("object_route")], "P7 -> P9 -> P5");
    }
  }
}

TEST(TrialsTest, ResultsDoNotDependOnTheThreadCount) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const fs::path one = FreshDir("ecaif_trials_threads_1");
  const fs::path two = FreshDir("ecaif_trials_threads_2");
  ASSERT_EQ(RunInto(Trials(3, 3), one, 1), 0);
  ASSERT_EQ(RunInto(Trials(3, 3), two, 2), 0);
  ExpectSameResults(one, two);
}

TEST(TrialsTest, ShardsTakeWholeSequencesAndMergeIntoTheRunOfOneProcess) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const fs::path whole = FreshDir("ecaif_trials_whole");
  ASSERT_EQ(RunInto(Trials(3, 2), whole, 1), 0);
  const fs::path root = FreshDir("ecaif_trials_shards");
  std::vector<std::string> shards;
  for (int k = 1; k <= 2; ++k) {
    RunRequest request = Trials(3, 2);
    request.batch.shard = {k, 2};
    const fs::path dir = root / ("shard-" + std::to_string(k));
    ASSERT_EQ(RunInto(request, dir, 1), 0);
    // each seed's two trials stay together in one shard
    const CsvTable rows = ParseCsv(ReadAll(dir / "episodes.csv"), "episodes.csv");
    for (std::size_t r = 0; r < rows.rows.size(); r += 2) {
      EXPECT_EQ(rows.rows[r][4], "1");
      EXPECT_EQ(rows.rows[r + 1][4], "2");
      EXPECT_EQ(rows.rows[r][3], rows.rows[r + 1][3]);
    }
    shards.push_back(dir.string());
  }
  std::ostringstream out, err;
  ASSERT_EQ(MergeRuns((root / "merged").string(), shards, out, err), 0) << err.str();
  ExpectSameResults(whole, root / "merged");
}

TEST(TrialsTest, AResumedRunPlaysAHalfDoneSequenceAgainAndKeepsOnlyWhatWasMissing) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const fs::path whole = FreshDir("ecaif_trials_resume_whole");
  ASSERT_EQ(RunInto(Trials(2, 3), whole, 1), 0);
  // a copy cut after four episodes: seed 0's three trials and seed 1's first
  const fs::path cut = FreshDir("ecaif_trials_resume_cut");
  fs::create_directories(cut);
  fs::copy_file(whole / "scenario.yaml", cut / "scenario.yaml");
  std::string manifest = ReadAll(whole / "manifest.json");
  manifest.replace(manifest.find("\"complete\""), 10, "\"running\"");
  std::ofstream(cut / "manifest.json") << manifest;
  const std::string episodes = ReadAll(whole / "episodes.csv");
  std::size_t end = 0;
  for (int line = 0; line < 5; ++line) end = episodes.find('\n', end) + 1;
  std::ofstream(cut / "episodes.csv.partial") << episodes.substr(0, end);
  // the decisions of those four episodes (their rows come first in decisions.csv)
  const CsvTable decisions = ParseCsv(ReadAll(whole / "decisions.csv"), "decisions.csv");
  const std::string text = ReadAll(whole / "decisions.csv");
  std::size_t kept = text.find('\n') + 1;
  std::size_t row = 0;
  for (; row < decisions.rows.size(); ++row) {
    const auto& d = decisions.rows[row];
    if (d[3] == "1" && d[4] != "1") break;  // seed 1, trial 2: not done
    kept = text.find('\n', kept) + 1;
  }
  std::ofstream(cut / "decisions.csv.partial") << text.substr(0, kept);
  RunRequest request;
  request.resume_dir = cut.string();
  request.detail = ConsoleDetail::kTotals;
  std::ostringstream out, err;
  ASSERT_EQ(RunScenarios(request, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("(resumed: 4 already done)"), std::string::npos) << out.str();
  ExpectSameResults(whole, cut);
}

TEST(TrialsTest, CheckAndCompareGoTrialByTrial) {
  const fs::path dir = FreshDir("ecaif_trials_check");
  RunRequest request = Trials(2, 3);
  request.batch.agents = {{"ecaif", ""}, {"aif", ""}};
  ASSERT_EQ(RunInto(request, dir, 2), 0);
  const fs::path bands = dir / "bands.yaml";
  std::ofstream(bands) << "format: ecaif-expect/1\n"
                          "cases:\n"
                          "  U3: {ecaif: {band: [0.95, 1.0], from_trial: 2}, aif: [0.0, 0.05]}\n";
  const std::vector<CheckLine> lines =
      CheckFolder(dir, LoadExpectations(bands), bands.string(), "default");
  // ecaif from trial 2 (two lines), aif every trial (three)
  ASSERT_EQ(lines.size(), 5U) << FormatCheck(lines);
  EXPECT_EQ(lines[0].trial, 2);
  EXPECT_EQ(lines[1].trial, 3);
  EXPECT_EQ(lines[2].trial, 1);
  for (const CheckLine& line : lines) {
    EXPECT_EQ(line.verdict, Verdict::kInside) << line.band.agent << " trial " << line.trial;
    EXPECT_EQ(line.runs, 2);
  }
  EXPECT_NE(FormatCheck(lines).find("trial"), std::string::npos);
  // EC-AIF in trial 1 of U3 fails: a band from trial 1 is left
  std::ofstream(bands) << "format: ecaif-expect/1\ncases:\n  U3: {ecaif: [0.95, 1.0]}\n";
  const std::vector<CheckLine> all =
      CheckFolder(dir, LoadExpectations(bands), bands.string(), "default");
  ASSERT_EQ(all.size(), 3U);
  EXPECT_EQ(all[0].verdict, Verdict::kOutside);
  // compare pairs by seed within each trial
  const std::vector<ComparisonLine> compared =
      CompareAgents(ParseCsv(ReadAll(dir / "episodes.csv"), "episodes.csv"), "ecaif", "aif");
  ASSERT_EQ(compared.size(), 2U * 3);
  EXPECT_EQ(compared[0].case_name, "U2");
  EXPECT_EQ(compared[0].trial, 1);
  EXPECT_EQ(compared[2].trial, 3);
  EXPECT_EQ(compared[0].counts.pairs(), 2);
  EXPECT_EQ(CompareCsv(compared).substr(0, 20), "condition,case,trial");
}

TEST(TrialsTest, TrialsBelowOneAreRefused) {
  RunRequest request = Trials(1, 0);
  std::ostringstream out, err;
  EXPECT_EQ(RunScenarios(request, out, err), 2);
  EXPECT_NE(err.str().find("--trials: expected an integer >= 1, found 0"), std::string::npos)
      << err.str();
}

}  // namespace
}  // namespace ecaif::bench
