#include "bench/cli/run_command.h"

#include "bench/output/console_reporter.h"
#include "bench/output/csv_schema.h"
#include "bench/output/derived_outputs.h"
#include "bench/output/files_reporter.h"
#include "bench/output/manifest.h"
#include "bench/output/output_files.h"
#include "bench/output/partial_run.h"
#include "bench/output/sha256.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

using testing_files::kPaper;
using testing_files::ReadAll;

std::filesystem::path FreshDir(const std::string& name) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(RunCommandTest, WritesTracesAndCsvFiles) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1b"};
  request.batch.out_dir = FreshDir("ecaif_run_command_test").string();
  std::ostringstream out, err;
  ASSERT_EQ(RunScenarios(request, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("S1b ecaif seed 0: success after 4 timesteps; actions: UR5e->P7, "
                           "UR5e->Int, COBOTTA->Int, COBOTTA->P5; object route: P7 -> Int -> P5"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("S1b aif seed 0: no success after 10 timesteps"), std::string::npos);

  const std::string decisions =
      ReadAll(std::filesystem::path(request.batch.out_dir) / "decisions.csv");
  const std::string episodes =
      ReadAll(std::filesystem::path(request.batch.out_dir) / "episodes.csv");
  // regex golden: header, then rows with the fixed column set
  const std::string number = R"(-?[0-9.]+(e[-+][0-9]+)?)";
  EXPECT_TRUE(std::regex_search(
      decisions, std::regex("^" + std::string(kDecisionsCsvHeader) + "\n" +
                            "default,S1b,ecaif,0,0,UR5e,\"Move\\(UR5e,P7\\)\",1," + number + "," +
                            number + "," + number + ",grasped\n")))
      << decisions;
  EXPECT_TRUE(std::regex_search(
      decisions,
      std::regex("\ndefault,S1b,ecaif,0,2,UR5e,\"Move\\(COBOTTA,Int\\)\",0,[^\n]*,not_sent\n"
                 "default,S1b,ecaif,0,2,COBOTTA,\"Move\\(COBOTTA,Int\\)\",1,[^\n]*,grasped\n")));
  EXPECT_TRUE(std::regex_search(
      episodes,
      std::regex("^" + std::string(kEpisodesCsvHeader) + "\n" + "default,S1b,ecaif,0,1,4,0," +
                 number + ",0,P7 -> Int -> P5,P5,0,0,0,0,0,,none,\n" + "default,S1b,aif,0,0,10,0," +
                 number + ",0,P7,P5,0,0,0,0,0,,timeout,\n$")))
      << episodes;
  // the resolved scenario goes with the results
  EXPECT_NE(
      ReadAll(std::filesystem::path(request.batch.out_dir) / "scenario.yaml").find("policy_len: 4"),
      std::string::npos);
}

TEST(RunCommandTest, SeedsAndOverrides) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.seeds = 3;
  request.batch.first_seed = 5;
  request.batch.overrides = {"agent.selection=stochastic"};
  std::ostringstream out, err;
  ASSERT_EQ(RunScenarios(request, out, err), 0) << err.str();
  for (const char* seed : {"seed 5:", "seed 6:", "seed 7:"}) {
    EXPECT_NE(out.str().find(std::string("S1a ecaif ") + seed), std::string::npos) << out.str();
  }
}

TEST(RunCommandTest, BadInputIsExitCodeTwo) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S9"};
  std::ostringstream out, err;
  EXPECT_EQ(RunScenarios(request, out, err), 2);
  EXPECT_NE(err.str().find("ecaif run: --case: "), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("expected a case of the scenario"), std::string::npos) << err.str();
  request.batch.cases = {};
  request.batch.overrides = {"agent.policy_len=zero"};
  err.str("");
  EXPECT_EQ(RunScenarios(request, out, err), 2);
  EXPECT_NE(err.str().find("override \"agent.policy_len=zero\":1:18: expected an integer"),
            std::string::npos)
      << err.str();
}

TEST(RunCommandTest, CsvQuotesFieldsWithCommas) {
  scenarios::EpisodeResult r;
  r.episode.case_name = "S1a";
  const scenarios::Scenario s = scenarios::LoadScenario(kPaper);
  const std::string row = EpisodeRow(s, "default", r, "bad, \"thing\"");
  EXPECT_TRUE(std::regex_search(row, std::regex(",1,\"bad, \"\"thing\"\"\",error,\n$"))) << row;
}

TEST(RunCommandTest, ALostObjectRowSaysWhereTheObjectLies) {
  scenarios::EpisodeResult r;
  r.episode.case_name = "S1b";
  r.episode.failure_cause = scenarios::FailureCause::kObjectLost;
  r.episode.failure_detail = "object lies at x 0.100, y 0.200 m, farther than 0.140 m";
  const scenarios::Scenario s = scenarios::LoadScenario(kPaper);
  const std::string row = EpisodeRow(s, "default", r, "");
  EXPECT_TRUE(std::regex_search(
      row, std::regex(",0,,object_lost,\"object lies at x 0.100, y 0.200 m, farther than "
                      "0.140 m\"\n$")))
      << row;
}

}  // namespace
}  // namespace ecaif::bench
