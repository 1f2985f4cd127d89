// `ecaif check`: interval-aware bands, and one message per kind of bad expectation file.

#include "bench/output/expectations.h"

#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "bench/run/suite.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {
namespace {

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  std::filesystem::path path = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

const char kSummary[] =
    "case,agent,runs,successes,success_rate,ci_low,ci_high,mean_timesteps,median_decision_us\n"
    "S1a,ecaif,8,8,1,0.676,1,2,210\n"
    "S1b,ecaif,8,5,0.625,0.306,0.863,4,220\n"
    "S1b,aif,8,0,0,0,0.324,10,1300\n";

TEST(CheckTest, JudgesOnTheWilsonInterval) {
  const CsvTable summary = ParseCsv(kSummary, "summary.csv");
  const std::vector<SuccessBand> bands = {{"S1a", "ecaif", 0.95, 1.0, ""},
                                          {"S1b", "ecaif", 0.95, 1.0, ""},
                                          {"S1b", "aif", 0.0, 0.05, ""},
                                          {"S2a", "ecaif", 0.95, 1.0, ""}};
  const std::vector<CheckLine> lines = CheckSuccessRates(summary, bands);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].verdict, Verdict::kInside);   // 8/8: [0.68, 1] meets [0.95, 1]
  EXPECT_EQ(lines[1].verdict, Verdict::kOutside);  // 5/8: [0.31, 0.86] misses it
  EXPECT_EQ(lines[2].verdict, Verdict::kInside);   // 0/8: [0, 0.32] meets [0, 0.05]
  EXPECT_EQ(lines[3].verdict, Verdict::kMissing);
  const std::string table = FormatCheck(lines);
  EXPECT_NE(table.find("S1b      ecaif      8   62.5%  [ 30.6%,  86.3%]  [  95%,  100%]  OUTSIDE"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("check: 2 passed, 2 failed\n"), std::string::npos) << table;
}

TEST(CheckTest, TheRepositoryExpectationsBandEveryCaseOfEveryScenarioFile) {
  // bands per scenario for every case x {ecaif, aif} of every file the default suite runs
  const std::vector<SuccessBand> bands = LoadExpectations("bench/expected.yaml");
  std::set<std::string> banded, expected;
  for (const SuccessBand& band : bands) {
    EXPECT_FALSE(band.scenario.empty()) << band.case_name;
    banded.insert(band.scenario + "." + band.case_name + "." + band.agent);
  }
  for (const std::string& file : SuiteFiles({"scenarios/data"})) {
    const scenarios::Scenario s = scenarios::LoadScenario(file);
    for (const scenarios::Case& c : s.cases) {
      for (const char* agent : {"ecaif", "aif"})
        expected.insert(s.name + "." + c.name + "." + agent);
    }
  }
  EXPECT_EQ(banded, expected);
  EXPECT_EQ(bands.size(), banded.size());
}

TEST(CheckTest, ReadsBandsPerScenario) {
  const std::vector<SuccessBand> bands = LoadExpectations(
      WriteTemp("per_scenario.yaml",
                "format: ecaif-expect/1\nscenarios:\n  paper: {S1a: {ecaif: [0.9, 1]}}\n"
                "  other: {K1: {aif: [0, 0.1], ecaif: [0.95, 1.0]}}\n"));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[0].scenario, "paper");
  EXPECT_EQ(bands[2].scenario, "other");
  EXPECT_EQ(bands[2].case_name, "K1");
  EXPECT_EQ(bands[2].agent, "ecaif");
  EXPECT_DOUBLE_EQ(bands[2].min, 0.95);
}

TEST(CheckTest, BadExpectationFilesNameTheFileLineAndColumn) {
  const auto message = [](const std::string& text) {
    try {
      LoadExpectations(WriteTemp("expect.yaml", text));
    } catch (const ExpectationError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string path = (std::filesystem::path(testing::TempDir()) / "expect.yaml").string();
  EXPECT_EQ(message("format: ecaif-expect/1\ncases:\n  S1a: {ecaif: [0.95, 1.5]}\n"),
            path + ":3:23: S1a.ecaif: expected a success rate in [0, 1], found '1.5'");
  EXPECT_EQ(message("format: ecaif-expect/1\ncases:\n  S1a: {\"my robot\": [0, 1]}\n"),
            path +
                ":3:9: S1a: expected an agent name (ecaif, aif or another agent's), found "
                "'my robot'");
  EXPECT_EQ(message("format: ecaif-expect/1\ncases:\n  S1a: {aif: [0.9, 0.1]}\n"),
            path + ":3:14: S1a.aif: expected min <= max");
  EXPECT_EQ(message("format: ecaif-expect/1\nbands: {}\n"),
            path + ":2:1: unknown key 'bands', expected format, cases or scenarios");
  EXPECT_EQ(message("format: ecaif-expect/1\nscenarios:\n  paper: {S1a: {aif: [0.9, 2]}}\n"),
            path + ":3:28: paper.S1a.aif: expected a success rate in [0, 1], found '2'");
  EXPECT_EQ(message("format: ecaif-expect/1\nscenarios:\n  paper: [S1a]\n"),
            path + ":3:10: paper: expected a mapping from case name to bands");
  EXPECT_EQ(message("format: ecaif-expect/1\nscenarios: {}\ncases: {S1a: {aif: [0, 1]}}\n"),
            path + ":2:12: expected cases (one run folder) or scenarios (a suite), found both");
  EXPECT_EQ(message("format: [\n"), path + ":2:1: not valid YAML (end of sequence flow not found)");
}

TEST(CheckTest, MalformedSummaryIsAnError) {
  EXPECT_THROW(ParseCsv("case,agent,runs\nS1a,ecaif\n", "summary.csv"), CsvError);
  const CsvTable bad = ParseCsv("case,agent,runs,successes\nS1a,ecaif,8,nine\n", "summary.csv");
  EXPECT_THROW(CheckSuccessRates(bad, {{"S1a", "ecaif", 0.9, 1.0, ""}}), CsvError);
  EXPECT_THROW(ParseCsv("case,agent\n\"S1a,ecaif\n", "summary.csv"), CsvError);
}

TEST(CsvTableTest, ReadsQuotedFields) {
  const CsvTable table = ParseCsv("case,action\nS1b,\"Move(UR5e,P7)\"\n", "decisions.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0][table.Column("action")], "Move(UR5e,P7)");
  EXPECT_THROW(table.Column("missing"), CsvError);
}

}  // namespace
}  // namespace ecaif::bench
