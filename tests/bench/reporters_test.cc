// Regex golden tests of every file a run folder holds (benchmark reporter_output_test style):
// each CSV header exactly, the shape of every row, the manifest's keys.

#include "bench/output/console_reporter.h"
#include "bench/output/csv_schema.h"
#include "bench/output/derived_outputs.h"
#include "bench/output/files_reporter.h"
#include "bench/output/manifest.h"
#include "bench/output/output_files.h"
#include "bench/output/partial_run.h"
#include "bench/output/sha256.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/cli/run_command.h"

#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

using testing_files::kPaper;
using testing_files::ReadAll;

// Expects every line of `text` after the header `header` to match `row`, and at least one.
void ExpectRows(const std::string& text, const std::string& header, const std::string& row,
                const std::string& file) {
  std::istringstream lines(text);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line)) << file;
  EXPECT_EQ(line, header) << file;
  int rows = 0;
  const std::regex pattern(row);
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_TRUE(std::regex_match(line, pattern)) << file << ": " << line;
  }
  EXPECT_GT(rows, 0) << file;
  EXPECT_EQ(text.back(), '\n') << file;
}

class RunFolderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::filesystem::temp_directory_path() /
           ("ecaif_reporters_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    RunRequest request;
    request.batch.scenario_path = kPaper;
    request.batch.cases = {"S1b", "S2c"};
    request.batch.seeds = 2;
    request.batch.threads = 2;
    request.batch.out_dir = dir_.string();
    request.batch.arguments = {"ecaif", "run", kPaper};
    request.detail = ConsoleDetail::kTotals;
    std::ostringstream out, err;
    ASSERT_EQ(RunScenarios(request, out, err), 0) << err.str();
  }

  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  static std::filesystem::path dir_;
};

std::filesystem::path RunFolderTest::dir_;

const std::string kNumber = R"(-?[0-9]+(\.[0-9]+)?(e[-+][0-9]+)?)";
const std::string kLabel = R"((P[0-9]+|UO|Int|CO))";
const std::string kAgent = "(ecaif|aif)";
const std::string kCase = "S[12][abc]";

TEST_F(RunFolderTest, EpisodesCsv) {
  EXPECT_EQ(std::string(kEpisodesCsvHeader),
            "condition,case,agent,seed,success,timesteps,sim_time_s,wall_time_s,failures,"
            "object_route,final_target,slips,disturbances,noisy_observations,"
            "dropped_observations,failed,error_message,failure_cause,failure_detail");
  ExpectRows(ReadAll(dir_ / "episodes.csv"), kEpisodesCsvHeader,
             "default," + kCase + "," + kAgent + ",[0-9]+,[01],[0-9]+," + kNumber + "," + kNumber +
                 ",[0-9]+," + kLabel + "( -> " + kLabel + ")*," + kLabel + ",0,0,0,0,0,," +
                 "(none|timeout),",
             "episodes.csv");
}

TEST_F(RunFolderTest, DecisionsCsv) {
  EXPECT_EQ(std::string(kDecisionsCsvHeader),
            "condition,case,agent,seed,timestep,controller,action,sent,probability,G,latency_us,"
            "outcome");
  ExpectRows(ReadAll(dir_ / "decisions.csv"), kDecisionsCsvHeader,
             "default," + kCase + "," + kAgent +
                 ",[0-9]+,[0-9]+,(UR5e|COBOTTA),\"(Move\\((UR5e|COBOTTA)," + kLabel +
                 "\\)|Stop\\((UR5e|COBOTTA)\\))\",[01]," + kNumber + "," + kNumber + "," + kNumber +
                 ",(moved|grasped|placed|infeasible|blocked|nothing|not_sent)",
             "decisions.csv");
}

TEST_F(RunFolderTest, PlacementsCsv) {
  EXPECT_EQ(std::string(kPlacementsCsvHeader), "condition,case,agent,where,count");
  const std::string text = ReadAll(dir_ / "placements.csv");
  ExpectRows(text, kPlacementsCsvHeader,
             "default," + kCase + "," + kAgent + "," + kLabel + ",[0-9]+", "placements.csv");
  // 2 cases x 2 agents x 15 points; the paper's hot cells: S1b EC-AIF at P7, Int, P5 and the
  // baseline at P7 only
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 60);
  for (const char* hot :
       {"default,S1b,ecaif,P7,2\n", "default,S1b,ecaif,Int,2\n", "default,S1b,ecaif,P5,2\n",
        "default,S1b,aif,P7,2\n", "default,S1b,aif,P5,0\n", "default,S1b,ecaif,P12,0\n"}) {
    EXPECT_NE(text.find(hot), std::string::npos) << hot;
  }
}

TEST_F(RunFolderTest, SummaryCsv) {
  EXPECT_EQ(std::string(kSummaryCsvHeader),
            "condition,case,agent,runs,successes,success_rate,ci_low,ci_high,mean_timesteps,"
            "median_decision_us,mean_moves,moves_over_optimal,object_lost,false_success,"
            "grasp_failed_repeatedly,timeout,error,agent_error");
  const std::string text = ReadAll(dir_ / "summary.csv");
  ExpectRows(text, kSummaryCsvHeader,
             "default," + kCase + "," + kAgent + ",2,[0-2]," + kNumber + "," + kNumber + "," +
                 kNumber + "," + kNumber + "," + kNumber + ",(" + kNumber + ")?,,0,0,0,[0-2],0,0",
             "summary.csv");
  // the optimal agent did not run: no ratio; the baseline never succeeded: no mean moves, and
  // both its episodes ran out of time
  EXPECT_TRUE(std::regex_search(
      text, std::regex("\ndefault,S1b,ecaif,2,2,1,0.34238,1,4,[^,]*,4,,0,0,0,0,0,0\n")));
  EXPECT_TRUE(std::regex_search(
      text, std::regex("\ndefault,S1b,aif,2,0,0,0,0.65762,10,[^,]*,,,0,0,0,2,0,0\n")));
}

TEST_F(RunFolderTest, ScenarioManifestAndFigures) {
  EXPECT_NE(ReadAll(dir_ / "scenario.yaml").find("format: ecaif-scenario/1"), std::string::npos);
  const nlohmann::json m = nlohmann::json::parse(ReadAll(dir_ / "manifest.json"));
  for (const char* key : {"ecaif_version", "git_commit", "git_dirty", "mujoco_version",
                          "ompl_version", "scenario", "arguments", "backend", "cases", "agents",
                          "first_seed", "seeds", "threads", "machine", "start_time", "end_time"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_EQ(m["ecaif_version"], ECAIF_VERSION);
  EXPECT_TRUE(
      std::regex_match(m["scenario"]["sha256"].get<std::string>(), std::regex("[0-9a-f]{64}")));
  EXPECT_TRUE(std::regex_match(m["mujoco_version"].get<std::string>(), std::regex("2\\.2\\..*")));
  EXPECT_EQ(m["ompl_version"], "1.5.2");
  EXPECT_EQ(m["arguments"], nlohmann::json::array({"ecaif", "run", kPaper}));
  EXPECT_EQ(m["cases"], nlohmann::json::array({"S1b", "S2c"}));
  EXPECT_EQ(m["seeds"], 2);
  EXPECT_EQ(m["threads"], 2);
  EXPECT_GE(m["machine"]["nproc"].get<int>(), 1);
  EXPECT_TRUE(std::regex_match(m["start_time"].get<std::string>(),
                               std::regex("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z")));
  for (const char* figure : {"heatmap_S1b_ecaif.png", "heatmap_S2c_aif.png", "trace_S1b_aif.png",
                             "trace_S2c_ecaif.png", "success.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir_ / "figures" / figure), 1000U) << figure;
  }
  // nothing is left behind by the atomic writes
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace ecaif::bench
