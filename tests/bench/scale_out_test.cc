// Scale-out: shards of the episode list, `ecaif merge` of their folders (equal to one process
// apart from the wall-clock columns, for N = 1, 2 and 3, on the symbolic world and MuJoCo),
// merges refused for folders that are not one batch, and parameter sweeps as conditions.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/cli/run_command.h"
#include "bench/run/batch.h"
#include "bench/run/merge.h"
#include "bench/run/sweep.h"
#include "tests/bench/run_folders.h"
#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

using run_folders::ExpectSameResults;
using run_folders::FreshDir;
using run_folders::RunInto;
using testing_files::kPaper;
using testing_files::ReadAll;

RunRequest SmallRequest(const std::string& backend, int seeds) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.backend = backend;
  request.batch.cases = {"S1b", "S2a"};
  request.batch.seeds = seeds;
  return request;
}

// Runs `request` as `count` shards and merges them; returns the merged folder.
std::filesystem::path RunSharded(RunRequest request, int count, const std::string& name) {
  const std::filesystem::path root = FreshDir(name);
  std::vector<std::string> shards;
  for (int k = 1; k <= count; ++k) {
    request.batch.shard = {k, count};
    const std::filesystem::path dir = root / ("shard-" + std::to_string(k));
    EXPECT_EQ(RunInto(request, dir, 1), 0);
    shards.push_back(dir.string());
  }
  // merged in any order of the folders
  std::reverse(shards.begin(), shards.end());
  std::ostringstream out, err;
  EXPECT_EQ(MergeRuns((root / "merged").string(), shards, out, err), 0) << err.str();
  return root / "merged";
}

int Merge(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& dirs,
          std::string* message) {
  std::vector<std::string> names;
  names.reserve(dirs.size());
  for (const auto& d : dirs) names.push_back(d.string());
  std::ostringstream out, err;
  const int code = MergeRuns(out_dir.string(), names, out, err);
  *message = err.str();
  return code;
}

TEST(ShardTest, ParsesKOverNAndRejectsTheRest) {
  const Shard shard = ParseShard("2/3");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 3);
  EXPECT_EQ(ShardText(shard), "2/3");
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "-1/3", "1/3x", "a/b", "1//3"}) {
    EXPECT_THROW(ParseShard(bad), BatchInputError) << bad;
  }
}

TEST(ShardTest, ShardsPartitionTheEpisodeListAndKeepEachEpisodesSeed) {
  BatchRequest request = SmallRequest("symbolic", 5).batch;
  const BatchInfo whole = ResolveBatch(request);
  ASSERT_EQ(whole.episodes.size(), 20u);
  std::set<std::size_t> positions;
  for (int k = 1; k <= 3; ++k) {
    request.shard = {k, 3};
    const BatchInfo part = ResolveBatch(request);
    EXPECT_EQ(part.total_episodes, 20u);
    for (const EpisodeKey& key : part.episodes) {
      EXPECT_EQ(key.position % 3, static_cast<std::size_t>(k - 1));
      const EpisodeKey& same = whole.episodes[key.position];
      EXPECT_EQ(key.seed, same.seed);
      EXPECT_EQ(key.case_index, same.case_index);
      EXPECT_EQ(key.agent, same.agent);
      EXPECT_TRUE(positions.insert(key.position).second);
    }
  }
  EXPECT_EQ(positions.size(), 20u);
}

class MergeTest : public ::testing::TestWithParam<int> {};

TEST_P(MergeTest, MergedSymbolicShardsEqualOneProcess) {
  const RunRequest request = SmallRequest("symbolic", 4);
  const std::filesystem::path one = FreshDir("ecaif_merge_one_symbolic");
  ASSERT_EQ(RunInto(request, one, 2), 0);
  const std::filesystem::path merged =
      RunSharded(request, GetParam(), "ecaif_merge_symbolic_" + std::to_string(GetParam()));
  ExpectSameResults(one, merged);
  for (const char* file : {"heatmap_S1b_ecaif.png", "trace_S2a_aif.png", "success.png"}) {
    EXPECT_TRUE(std::filesystem::exists(merged / "figures" / file)) << file;
  }
}

TEST_P(MergeTest, MergedMujocoShardsEqualOneProcess) {
  RunRequest request = SmallRequest("mujoco", 3);
  request.batch.cases = {"S1b"};
  request.batch.agents = {{"ecaif", ""}};
  const std::filesystem::path one = FreshDir("ecaif_merge_one_mujoco");
  ASSERT_EQ(RunInto(request, one, 1), 0);
  const std::filesystem::path merged =
      RunSharded(request, GetParam(), "ecaif_merge_mujoco_" + std::to_string(GetParam()));
  ExpectSameResults(one, merged);
}

INSTANTIATE_TEST_SUITE_P(Shards, MergeTest, ::testing::Values(1, 2, 3));

TEST(MergeTest, RefusesShardsThatAreNotOneCompleteBatch) {
  const std::filesystem::path root = FreshDir("ecaif_merge_refusals");
  RunRequest request = SmallRequest("symbolic", 2);
  std::vector<std::filesystem::path> shards;
  for (int k = 1; k <= 3; ++k) {
    request.batch.shard = {k, 3};
    shards.push_back(root / ("shard-" + std::to_string(k)));
    ASSERT_EQ(RunInto(request, shards.back(), 1), 0);
  }
  // another scenario (an override) in place of shard 3
  RunRequest other = request;
  other.batch.overrides = {"agent.gamma=8"};
  const std::filesystem::path foreign = root / "foreign-3";
  ASSERT_EQ(RunInto(other, foreign, 1), 0);
  // a shard of a split into 2
  RunRequest halves = SmallRequest("symbolic", 2);
  halves.batch.shard = {2, 2};
  const std::filesystem::path half = root / "half-2";
  ASSERT_EQ(RunInto(halves, half, 1), 0);

  std::string message;
  EXPECT_EQ(Merge(root / "m1", {shards[0], shards[1]}, &message), 2);
  EXPECT_EQ(message, "ecaif merge: shard 3/3 is missing (given 2 of 3)\n");
  EXPECT_EQ(Merge(root / "m2", {shards[0], shards[1], shards[1]}, &message), 2);
  EXPECT_NE(message.find("shard 2/3 is given twice"), std::string::npos) << message;
  EXPECT_EQ(Merge(root / "m3", {shards[0], shards[1], foreign}, &message), 2);
  EXPECT_NE(message.find("resolved scenario differs"), std::string::npos) << message;
  EXPECT_EQ(Merge(root / "m4", {shards[0], shards[1], half}, &message), 2);
  EXPECT_NE(message.find("is shard 2/2, but"), std::string::npos) << message;
  EXPECT_EQ(Merge(shards[0], {shards[0], shards[1], shards[2]}, &message), 2);
  EXPECT_NE(message.find("is one of the shard folders"), std::string::npos) << message;
  EXPECT_EQ(Merge(root / "m5", {shards[0], shards[1], root / "none"}, &message), 2);
  EXPECT_NE(message.find("expected a run folder"), std::string::npos) << message;
  // an interrupted shard is not merged
  std::filesystem::copy(shards[2], root / "running-3");
  std::string manifest = ReadAll(root / "running-3" / "manifest.json");
  manifest.replace(manifest.find("\"complete\""), 10, "\"running\"");
  std::ofstream(root / "running-3" / "manifest.json") << manifest;
  EXPECT_EQ(Merge(root / "m6", {shards[0], shards[1], root / "running-3"}, &message), 2);
  EXPECT_NE(message.find("the run is not complete"), std::string::npos) << message;
  // nothing was written by a refused merge
  for (const char* m : {"m1", "m2", "m3", "m4", "m5", "m6"}) {
    EXPECT_FALSE(std::filesystem::exists(root / m)) << m;
  }
  // and the good set merges, once
  EXPECT_EQ(Merge(root / "good", shards, &message), 0) << message;
  EXPECT_EQ(Merge(root / "good", shards, &message), 2);
  EXPECT_NE(message.find("already holds a run"), std::string::npos) << message;
}

TEST(SweepTest, CombinationsComeInFileOrderTheLastKeyFastest) {
  const std::vector<SweepCombination> combinations = ParseSweep(
      "format: ecaif-sweep/1\n"
      "parameters:\n"
      "  agent.policy_len: [3, 4]\n"
      "  agent.gamma: [4, 16, 32]\n",
      "sweep.yaml");
  ASSERT_EQ(combinations.size(), 6u);
  EXPECT_EQ(combinations[0].overrides,
            (std::vector<std::string>{"agent.policy_len=3", "agent.gamma=4"}));
  EXPECT_EQ(combinations[1].overrides,
            (std::vector<std::string>{"agent.policy_len=3", "agent.gamma=16"}));
  EXPECT_EQ(combinations[5].overrides,
            (std::vector<std::string>{"agent.policy_len=4", "agent.gamma=32"}));
  EXPECT_EQ(combinations[1].locations[1], "sweep.yaml:4:20");
}

TEST(SweepTest, BadSweepFilesNameTheLineAndWhatWasExpected) {
  const std::pair<const char*, const char*> cases[] = {
      {"parameters: {agent.gamma: [1]}\n",
       "sweep.yaml:1:1: expected the key format: ecaif-sweep/1"},
      {"format: ecaif-sweep/2\nparameters: {agent.gamma: [1]}\n",
       "sweep.yaml:1:9: format: expected ecaif-sweep/1, found 'ecaif-sweep/2'"},
      {"format: ecaif-sweep/1\nparameters:\n  grid.tolerance: [0.1]\n",
       "sweep.yaml:3:3: expected a key under agent. or faults. (e.g. agent.gamma), found "
       "'grid.tolerance'"},
      {"format: ecaif-sweep/1\nparameters:\n  agent.gamma: []\n",
       "sweep.yaml:3:16: agent.gamma: expected a non-empty list of values, found a sequence"},
      {"format: ecaif-sweep/1\nparameters:\n  agent.gamma: [4, 4]\n",
       "sweep.yaml:3:20: agent.gamma: value '4' is listed twice"},
      {"format: ecaif-sweep/1\nparameters:\n  agent.gamma: 4\n",
       "sweep.yaml:3:16: agent.gamma: expected a non-empty list of values, found '4'"},
      {"format: ecaif-sweep/1\nseeds: 3\n",
       "sweep.yaml:2:1: unknown key 'seeds', expected format, parameters or agents"},
      {"format: ecaif-sweep/1\nparameters: {agent.gamma: [1]}\nagents: [ecaf]\n",
       "sweep.yaml:3:10: agents: expected an agent name (ecaif, aif, aif_every_robot, optimal) "
       "or NAME=exec:COMMAND, found 'ecaf'"},
      {"format: ecaif-sweep/1\nparameters: {agent.gamma: [1]}\nagents: ecaif\n",
       "sweep.yaml:3:9: agents: expected a list of agents (ecaif, aif, NAME=exec:COMMAND, ...), "
       "found 'ecaif'"},
      {"format: ecaif-sweep/1\n",
       "sweep.yaml:1:1: parameters: expected a mapping from override "
       "key to a list of values"},
  };
  for (const auto& [text, message] : cases) {
    try {
      ParseSweep(text, "sweep.yaml");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const SweepError& e) {
      EXPECT_EQ(std::string(e.what()), message) << text;
    }
  }
}

TEST(SweepTest, EveryCombinationIsAConditionOfTheOutputs) {
  const std::filesystem::path dir = FreshDir("ecaif_sweep_run");
  std::filesystem::create_directories(dir);
  const std::filesystem::path sweep = dir / "sweep.yaml";
  std::ofstream(sweep) << "format: ecaif-sweep/1\nparameters:\n  agent.policy_len: [3, 4]\n";
  RunRequest request = SmallRequest("symbolic", 2);
  request.batch.cases = {"S1b"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.sweep_path = sweep.string();
  ASSERT_EQ(RunInto(request, dir / "run", 2), 0);
  // S1b needs the four-step plan: it fails at policy_len 3 and succeeds at 4
  const std::string summary = ReadAll(dir / "run" / "summary.csv");
  EXPECT_NE(summary.find("\nagent.policy_len=3,S1b,ecaif,2,0,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nagent.policy_len=4,S1b,ecaif,2,2,"), std::string::npos) << summary;
  for (const char* file : {"heatmap_c1_S1b_ecaif.png", "heatmap_c2_S1b_ecaif.png", "success_c1.png",
                           "success_c2.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / "figures" / file)) << file;
  }
  // a sweep value that does not apply is bad input naming the sweep file's line
  std::ofstream(sweep) << "format: ecaif-sweep/1\nparameters:\n  agent.policy_len: [3, 0]\n";
  request.batch.out_dir = (dir / "bad").string();
  std::ostringstream out, err;
  EXPECT_EQ(RunScenarios(request, out, err), 2);
  EXPECT_EQ(err.str().rfind("ecaif run: --sweep: " + sweep.string() + ":3:25: ", 0), 0u)
      << err.str();
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
}

TEST(SweepTest, ASweepsAgentsRunWhenTheCommandLineNamesNone) {
  const std::string text =
      "format: ecaif-sweep/1\nparameters:\n  agent.gamma: [16]\n"
      "agents: [optimal, \"mine=exec:python3 examples/agents/optimal_agent.py\"]\n";
  const std::vector<agents::AgentSpec> specs = ParseSweepAgents(text, "sweep.yaml");
  ASSERT_EQ(specs.size(), 2U);
  EXPECT_EQ(specs[1].command, "python3 examples/agents/optimal_agent.py");
  const std::filesystem::path dir = FreshDir("ecaif_sweep_agents");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sweep.yaml") << text;
  BatchRequest request;
  request.scenario_path = testing_files::kPaper;
  request.sweep_path = (dir / "sweep.yaml").string();
  request.agents_from_sweep = true;
  BatchInfo info = ResolveBatch(request);
  ASSERT_EQ(info.agents.size(), 2U);
  EXPECT_EQ(info.agents[0].name, "optimal");
  EXPECT_EQ(info.agents[1].name, "mine");
  // the command line's agents win
  request.agents_from_sweep = false;
  info = ResolveBatch(request);
  ASSERT_EQ(info.agents.size(), 2U);
  EXPECT_EQ(info.agents[0].name, "ecaif");
  EXPECT_EQ(info.agents[1].name, "aif");
}

}  // namespace
}  // namespace ecaif::bench
