// Nothing lost: rows stream to disk per episode, and `--resume DIR` completes a run killed with
// SIGKILL (a real `ecaif` process) or cut short mid-line, with final files equal to an
// uninterrupted run apart from the wall-clock columns and no duplicate rows.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/cli/run_command.h"
#include "bench/output/console_reporter.h"
#include "bench/output/csv_schema.h"
#include "bench/output/derived_outputs.h"
#include "bench/output/files_reporter.h"
#include "bench/output/manifest.h"
#include "bench/output/output_files.h"
#include "bench/output/partial_run.h"
#include "bench/output/sha256.h"
#include "tests/bench/run_folders.h"
#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

using run_folders::ExpectSameResults;
using run_folders::FreshDir;
using run_folders::RunInto;
using testing_files::kPaper;
using testing_files::ReadAll;

namespace fs = std::filesystem;

// the number of complete lines of the file at `path`
std::size_t CompleteLineCount(const fs::path& path) {
  const std::string text = ReadAll(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

int Resume(const fs::path& dir, std::string* out_text, std::string* err_text) {
  RunRequest request;
  request.resume_dir = dir.string();
  request.detail = ConsoleDetail::kTotals;
  std::ostringstream out, err;
  const int code = RunScenarios(request, out, err);
  *out_text = out.str();
  *err_text = err.str();
  return code;
}

void Write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// the first `n` lines of `text`, each with its '\n'
std::string FirstLines(const std::string& text, std::size_t n) {
  std::size_t end = 0;
  for (std::size_t i = 0; i < n; ++i) end = text.find('\n', end) + 1;
  return text.substr(0, end);
}

TEST(ResumeTest, ARunKilledWithSigkillIsCompletedWithTheSameFiles) {
  const fs::path root = FreshDir("ecaif_resume_kill");
  const fs::path killed = root / "killed";
  fs::create_directories(root);
  const std::vector<std::string> args = {std::string(ECAIF_BINARY_DIR) + "/bin/ecaif",
                                         "run",
                                         kPaper,
                                         "--backend",
                                         "mujoco",
                                         "--case",
                                         "S1b",
                                         "--case",
                                         "S2a",
                                         "--agent",
                                         "ecaif",
                                         "--seeds",
                                         "4",
                                         "--threads",
                                         "2",
                                         "--out",
                                         killed.string()};
  // kill it once three episodes are on disk
  ASSERT_TRUE(run_folders::KillOnceLinesAreWritten(args, killed / "episodes.csv.partial", 4))
      << "the run ended before it was killed";
  ASSERT_TRUE(fs::exists(killed / "episodes.csv.partial"));
  EXPECT_FALSE(fs::exists(killed / "episodes.csv"));
  const std::size_t done = CompleteLineCount(killed / "episodes.csv.partial") - 1;

  std::string out, err;
  ASSERT_EQ(Resume(killed, &out, &err), 0) << err;
  EXPECT_NE(out.find("(resumed: " + std::to_string(done) + " already done)"), std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(killed / "episodes.csv.partial"));
  EXPECT_FALSE(fs::exists(killed / "decisions.csv.partial"));
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(killed / "manifest.json"));
  EXPECT_EQ(manifest["status"], "complete");
  EXPECT_EQ(manifest["episodes"], 8);
  EXPECT_EQ(manifest["resumed_episodes"], done);

  // the same batch, uninterrupted
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.backend = "mujoco";
  request.batch.cases = {"S1b", "S2a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.seeds = 4;
  const fs::path whole = root / "whole";
  ASSERT_EQ(RunInto(request, whole, 2), 0);
  ExpectSameResults(whole, killed);
  // resuming a complete run does nothing
  ASSERT_EQ(Resume(killed, &out, &err), 0) << err;
  EXPECT_NE(out.find("nothing to resume"), std::string::npos) << out;
}

// A symbolic run, and a copy of it as a kill in the middle of writing would leave it.
class CutShortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = FreshDir("ecaif_resume_cut");
    RunRequest request;
    request.batch.scenario_path = kPaper;
    request.batch.cases = {"S1b", "S1c"};
    request.batch.seeds = 3;
    whole_ = root_ / "whole";
    ASSERT_EQ(RunInto(request, whole_, 1), 0);
    cut_ = root_ / "cut";
    fs::create_directories(cut_);
    fs::copy_file(whole_ / "scenario.yaml", cut_ / "scenario.yaml");
    std::string manifest = ReadAll(whole_ / "manifest.json");
    manifest.replace(manifest.find("\"complete\""), 10, "\"running\"");
    Write(cut_ / "manifest.json", manifest);
  }

  // writes the partial files: the first `episodes` episode rows and a cut-short next one, the
  // first `decisions` decision rows (reaching into the next episode) and a cut-short one
  void Cut(std::size_t episodes, std::size_t decisions) {
    const std::string e = ReadAll(whole_ / "episodes.csv");
    const std::string d = ReadAll(whole_ / "decisions.csv");
    const std::string next_episode =
        FirstLines(e, episodes + 2).substr(FirstLines(e, episodes + 1).size());
    const std::string next_decision =
        FirstLines(d, decisions + 2).substr(FirstLines(d, decisions + 1).size());
    Write(cut_ / "episodes.csv.partial",
          FirstLines(e, episodes + 1) + next_episode.substr(0, next_episode.size() / 2));
    Write(cut_ / "decisions.csv.partial",
          FirstLines(d, decisions + 1) + next_decision.substr(0, 7));
  }

  fs::path root_;
  fs::path whole_;
  fs::path cut_;
};

TEST_F(CutShortTest, LinesCutShortAndDecisionsOfAnUnfinishedEpisodeAreDropped) {
  // S1b EC-AIF takes 6 decisions per seed: 2 episodes done, the third one's decisions partly on
  // disk
  Cut(2, 15);
  std::string out, err;
  ASSERT_EQ(Resume(cut_, &out, &err), 0) << err;
  EXPECT_NE(out.find("(resumed: 2 already done)"), std::string::npos) << out;
  ExpectSameResults(whole_, cut_);
}

TEST_F(CutShortTest, AKillBeforeTheFirstEpisodeResumesFromTheStart) {
  Cut(0, 0);
  std::string out, err;
  ASSERT_EQ(Resume(cut_, &out, &err), 0) << err;
  ExpectSameResults(whole_, cut_);
}

TEST_F(CutShortTest, AKillBeforeThePartialFilesExistedResumesFromTheStart) {
  std::string out, err;
  ASSERT_EQ(Resume(cut_, &out, &err), 0) << err;
  ExpectSameResults(whole_, cut_);
}

TEST_F(CutShortTest, ANewRunDoesNotOverwriteAnInterruptedOne) {
  Cut(2, 12);
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.out_dir = cut_.string();
  std::ostringstream out, err;
  EXPECT_EQ(RunScenarios(request, out, err), 2);
  EXPECT_EQ(err.str(), "ecaif run: --out: " + cut_.string() +
                           ": holds an interrupted run; complete it with --resume " +
                           cut_.string() + " or choose another folder\n");
  EXPECT_TRUE(fs::exists(cut_ / "episodes.csv.partial"));
}

TEST_F(CutShortTest, ResumeRefusesAnotherBatchOrAChangedScenario) {
  Cut(2, 12);
  std::string out, err;
  // rows of another batch
  const std::string partial = ReadAll(cut_ / "episodes.csv.partial");
  std::string foreign = partial;
  foreign.replace(foreign.find("S1b,ecaif,1"), 11, "S1b,ecaif,7");
  Write(cut_ / "episodes.csv.partial", foreign);
  EXPECT_EQ(Resume(cut_, &out, &err), 2);
  EXPECT_NE(err.find("episodes.csv.partial:3: expected the episode default|S1b|ecaif|1"),
            std::string::npos)
      << err;
  Write(cut_ / "episodes.csv.partial", partial);
  // the scenario resolved now differs from the one the run started with
  Write(cut_ / "scenario.yaml", ReadAll(cut_ / "scenario.yaml") + "# edited\n");
  EXPECT_EQ(Resume(cut_, &out, &err), 2);
  EXPECT_NE(err.find("the scenario changed since the run started"), std::string::npos) << err;
  // a folder that is no run
  EXPECT_EQ(Resume(root_ / "none", &out, &err), 2);
  EXPECT_NE(err.find("expected a run folder with manifest.json"), std::string::npos) << err;
}

}  // namespace
}  // namespace ecaif::bench
