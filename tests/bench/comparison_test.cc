// `ecaif compare`: the paired comparison of tests/testdata/compare/episodes.csv (hand-written:
// S1a has 5 complete pairs, 1 pair with a failed episode; S1b 3 pairs and 1 unpaired episode)
// and every kind of bad input, each a clear message, exit code 2 and no compare.csv.

#include "bench/output/comparison.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

using testing_files::ReadAll;

const std::filesystem::path kEpisodes = "tests/testdata/compare/episodes.csv";

// a fresh run folder holding `episodes` as episodes.csv (none when `episodes` is empty)
std::filesystem::path RunFolder(const std::string& name, const std::string& episodes) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (!episodes.empty()) std::ofstream(dir / "episodes.csv") << episodes;
  return dir;
}

// the good file with line `line` (1-based) replaced by `text`
std::string WithLine(int line, const std::string& text) {
  std::istringstream in(ReadAll(kEpisodes));
  std::string result, current;
  for (int n = 1; std::getline(in, current); ++n) result += (n == line ? text : current) + "\n";
  return result;
}

TEST(CompareCommandTest, PairsEpisodesBySeed) {
  const std::filesystem::path dir = RunFolder("ecaif_compare_good", ReadAll(kEpisodes));
  std::ostringstream out, err;
  ASSERT_EQ(CompareRun(dir.string(), "ecaif,aif", out, err), 0) << err.str();
  EXPECT_EQ(err.str(), "");
  // S1a: seeds 0-4 give both 1 (seed 1), ecaif only 3 (0, 2, 3), neither 1 (4); seed 5 has a
  // failed ecaif episode. S1b: 3 pairs of successes, aif's seed 3 has no partner. The interval
  // and p-values were computed independently (Python, tests/bench/paired_statistics_test.cc);
  // McNemar: 2 / 2^3 = 0.25.
  EXPECT_EQ(ReadAll(dir / "compare.csv"),
            std::string(kCompareCsvHeader) + "\n" +
                "default,S1a,ecaif,aif,5,0.8,0.2,0.6,-0.000284683,0.831614,3,0,0.25,1,0\n"
                "default,S1b,ecaif,aif,3,1,1,0,-0.561497,0.561497,0,0,1,0,1\n");
  const std::string table = out.str();
  EXPECT_NE(table.find("S1a          5   80.0%   20.0%  +60.0  [  -0.0,  +83.2]       3      0     "
                       " 0.25  1 failed"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("S1b          3  100.0%  100.0%   +0.0  [ -56.1,  +56.1]       0      0     "
                       "    1  1 unpaired"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("wrote " + (dir / "compare.csv").string()), std::string::npos);
}

TEST(CompareCommandTest, SwappedAgentsMirrorTheDifference) {
  const CsvTable episodes = ReadCsvFile(kEpisodes);
  const std::vector<ComparisonLine> ab = CompareAgents(episodes, "ecaif", "aif");
  const std::vector<ComparisonLine> ba = CompareAgents(episodes, "aif", "ecaif");
  ASSERT_EQ(ab.size(), 2u);
  ASSERT_EQ(ba.size(), 2u);
  EXPECT_EQ(ba[0].counts.a_only, ab[0].counts.b_only);
  EXPECT_EQ(ba[0].counts.b_only, ab[0].counts.a_only);
  EXPECT_NEAR(ba[0].difference.low, -ab[0].difference.high, 1e-12);
  EXPECT_NEAR(ba[0].difference.high, -ab[0].difference.low, 1e-12);
  EXPECT_EQ(ba[0].mcnemar_p, ab[0].mcnemar_p);
}

TEST(CompareCommandTest, ConditionsOfASweepAreComparedApart) {
  std::string text = ReadAll(kEpisodes);
  // the same rows again under a second condition, with one outcome changed
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::string row = "agent.gamma=4" + line.substr(std::string("default").size());
    if (row.rfind("agent.gamma=4,S1a,aif,0,0", 0) == 0) row.replace(24, 1, "1");
    text += row + "\n";
  }
  const std::vector<ComparisonLine> lines =
      CompareAgents(ParseCsv(text, "episodes.csv"), "ecaif", "aif");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[2].condition, "agent.gamma=4");
  EXPECT_EQ(lines[2].case_name, "S1a");
  EXPECT_EQ(lines[0].counts.both, 1);
  EXPECT_EQ(lines[2].counts.both, 2);  // seed 0 is now a success for both
  EXPECT_EQ(lines[2].counts.a_only, 2);
  EXPECT_NE(FormatComparison(lines).find("condition agent.gamma=4:\n"), std::string::npos);
}

// runs the command on `episodes` and expects exit code 2, `message` on stderr and no output file
void ExpectBadInput(const std::string& name, const std::string& episodes, const std::string& agents,
                    const std::string& message) {
  const std::filesystem::path dir = RunFolder(name, episodes);
  std::ostringstream out, err;
  EXPECT_EQ(CompareRun(dir.string(), agents, out, err), 2) << out.str();
  const std::string text = err.str();
  EXPECT_NE(text.find(message), std::string::npos) << text;
  EXPECT_EQ(text.rfind("ecaif compare: ", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(std::filesystem::exists(dir / "compare.csv"));
}

TEST(CompareCommandTest, BadInputNamesFileAndLine) {
  const std::string file =
      (std::filesystem::temp_directory_path() / "ecaif_compare_bad" / "episodes.csv").string();
  ExpectBadInput("ecaif_compare_bad",
                 WithLine(4, "default,S1a,ecaif,2,yes,2,7.0,0.5,0,P7 -> P10,P10,0,0,0,0,0,"),
                 "ecaif,aif", file + ": line 4: column 'success' is 'yes', expected 0 or 1");
  ExpectBadInput("ecaif_compare_bad",
                 WithLine(3, "default,S1a,ecaif,-1,1,2,7.2,0.5,0,P7 -> P10,P10,0,0,0,0,0,"),
                 "ecaif,aif", file + ": line 3: column 'seed' is '-1', expected a seed");
  ExpectBadInput("ecaif_compare_bad", WithLine(7, "default,S1a,ecaif,5,0,0,0,0.1,0,,,0,0,0,0,2,x"),
                 "ecaif,aif", file + ": line 7: column 'failed' is '2', expected 0 or 1");
  ExpectBadInput("ecaif_compare_bad", WithLine(9, "default,S1a,aif,1,1,3"), "ecaif,aif",
                 file + ": record 9: expected 17 fields, found 6");
  ExpectBadInput(
      "ecaif_compare_bad",
      WithLine(3, "default,S1a,ecaif,0,1,2,7.2,0.5,0,P7 -> P10,P10,0,0,0,0,0,"), "ecaif,aif",
      file + ": line 3: the episode of default / S1a / ecaif / seed 0 is already on line 2");
  ExpectBadInput("ecaif_compare_bad",
                 WithLine(1,
                          "condition,case,agent,seed,succeeded,timesteps,"
                          "sim_time_s,wall_time_s,failures,object_route,"
                          "final_target,slips,disturbances,"
                          "noisy_observations,dropped_observations,failed,"
                          "error_message"),
                 "ecaif,aif", file + ": no column 'success' in the header");
}

TEST(CompareCommandTest, BadFolderAgentsAndMissingAgent) {
  const std::filesystem::path missing =
      std::filesystem::temp_directory_path() / "ecaif_compare_none";
  std::filesystem::remove_all(missing);
  std::ostringstream out, err;
  EXPECT_EQ(CompareRun(missing.string(), "ecaif,aif", out, err), 2);
  EXPECT_NE(err.str().find(missing.string() + ": expected a run folder, found none"),
            std::string::npos)
      << err.str();
  EXPECT_FALSE(std::filesystem::exists(missing));

  const std::filesystem::path empty = RunFolder("ecaif_compare_empty", "");
  ExpectBadInput("ecaif_compare_empty", "", "ecaif,aif",
                 (empty / "episodes.csv").string() + ": cannot be read");
  ExpectBadInput("ecaif_compare_agents", ReadAll(kEpisodes), "ecaif,random",
                 "episodes.csv: no episode of agent 'random', expected one of the agents present: "
                 "aif, ecaif");
  ExpectBadInput("ecaif_compare_agents", ReadAll(kEpisodes), "ecaif",
                 "--agents: expected two different agents A,B");
  ExpectBadInput("ecaif_compare_agents", ReadAll(kEpisodes), "aif,aif",
                 "--agents: expected two different agents A,B");
}

TEST(CompareCommandTest, TheBinaryExitsWithTwoOnBadInput) {
  const std::filesystem::path dir = RunFolder("ecaif_compare_binary", ReadAll(kEpisodes));
  const std::string binary = std::string(ECAIF_BINARY_DIR) + "/bin/ecaif compare ";
  EXPECT_EQ(std::system((binary + dir.string() + " > /dev/null").c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "compare.csv"));
  const int status =
      std::system((binary + dir.string() + " --agents ecaif,nobody > /dev/null 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
}

}  // namespace
}  // namespace ecaif::bench
