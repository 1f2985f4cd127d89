// The example agent process that plans with ecaif.Agent (examples/python/ecaif_process_agent.py)
// through the batch: on the symbolic backend it sends the built-in EC-AIF agent's moves, with
// its successes and object routes, in every case of the paper's file (10 seeds), the baseline's
// with --kind aif, and those of a cell whose reach sets the harness fills from physics; and it
// solves S1b on MuJoCo as the built-in does.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bench/run/batch.h"
#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

namespace fs = std::filesystem;
using testing_files::kPaper;

// Keeps what an episode of each agent did: the sent moves by (case, seed, timestep), and the
// success and object routes by (case, seed).
class SentMovesByAgent final : public Reporter {
 public:
  using Timestep = std::tuple<std::string, std::uint64_t, int>;
  using Move = std::tuple<int, int, int>;  // controller, robot, point
  using EpisodeKey = std::pair<std::string, std::uint64_t>;
  using Result = std::pair<bool, std::vector<std::vector<int>>>;  // success, object routes
  void Begin(const BatchInfo& info) override { static_cast<void>(info); }
  // Keeps the episode's sent moves, success and object routes under its agent's name.
  void Episode(const EpisodeReport& report) override {
    const scenarios::EpisodeResult& r = report.result;
    const std::string& agent = r.episode.agent;
    errors += report.error;
    for (const scenarios::DecisionRecord& d : r.decisions) {
      if (!d.sent) continue;
      moves[agent][{r.episode.case_name, r.episode.seed, d.timestep}] = {
          d.controller, d.action.robot, d.action.point};
    }
    results[agent][{r.episode.case_name, r.episode.seed}] = {r.episode.success,
                                                             r.episode.object_routes};
  }
  void End(const BatchTotals& totals) override { static_cast<void>(totals); }
  std::map<std::string, std::map<Timestep, Move>> moves;
  std::map<std::string, std::map<EpisodeKey, Result>> results;
  std::string errors;
};

// The command that runs the example on `scenario` with `arguments` (after the file).
std::string ExampleCommand(const std::string& scenario, const std::string& arguments) {
  return "PYTHONPATH=" + std::string(ECAIF_BINARY_DIR) +
         "/python /usr/bin/python3 examples/python/ecaif_process_agent.py " + scenario + arguments;
}

// True when the Python package is built (the example imports it).
bool PackageBuilt() {
  return fs::exists(fs::path(ECAIF_BINARY_DIR) / "python" / "ecaif" / "env.py");
}

// Runs the built-in agent `builtin` and the example with `arguments` (as "py") on `scenario`,
// `seeds` seeds of every case of `cases` (all when empty) on `backend`, and expects the same
// sent moves, successes and object routes; returns the example's successes.
int ExpectTheBuiltinsMoves(const std::string& scenario, const std::string& builtin,
                           const std::string& arguments, int seeds,
                           const std::string& backend = "symbolic",
                           const std::vector<std::string>& cases = {}) {
  BatchRequest request;
  request.scenario_path = scenario;
  request.agents = {{builtin, ""}, {"py", ExampleCommand(scenario, arguments)}};
  request.seeds = seeds;
  request.threads = 2;
  request.backend = backend;
  request.cases = cases;
  SentMovesByAgent reporter;
  RunBatch(request, {&reporter});
  EXPECT_EQ(reporter.errors, "") << scenario;
  EXPECT_FALSE(reporter.moves[builtin].empty()) << scenario;
  EXPECT_EQ(reporter.moves["py"], reporter.moves[builtin]) << scenario << " " << builtin;
  EXPECT_EQ(reporter.results["py"], reporter.results[builtin]) << scenario << " " << builtin;
  EXPECT_EQ(reporter.results["py"].size(), reporter.results[builtin].size());
  int successes = 0;
  for (const auto& [episode, result] : reporter.results["py"]) successes += result.first ? 1 : 0;
  return successes;
}

TEST(ProcessPythonAgentTest, TheExampleMakesTheBuiltinEcaifAgentsMovesInThePapersCases) {
  if (!PackageBuilt()) GTEST_SKIP() << "the Python package ecaif is not built";
  // every case of the paper, 10 seeds each: all succeed, as the built-in's do
  EXPECT_EQ(ExpectTheBuiltinsMoves(kPaper, "ecaif", "", 10), 60);
}

TEST(ProcessPythonAgentTest, TheExampleMakesTheBuiltinBaselinesMovesWithKindAif) {
  if (!PackageBuilt()) GTEST_SKIP() << "the Python package ecaif is not built";
  // the agent-centric baseline solves S1a and S2a only (2 of the 6 cases)
  EXPECT_EQ(ExpectTheBuiltinsMoves(kPaper, "aif", " --kind aif", 10), 20);
}

TEST(ProcessPythonAgentTest, TheExampleTakesTheReachSetsTheHarnessFilledFromPhysics) {
  if (!PackageBuilt()) GTEST_SKIP() << "the Python package ecaif is not built";
  // reach: auto and keep_out: auto, which the harness resolves (ecaif.make does not): the
  // example builds its models from the reach sets and keep-outs of the episode message
  EXPECT_EQ(ExpectTheBuiltinsMoves("scenarios/data/moved_base.yaml", "ecaif", "", 3), 9);
}

TEST(ProcessPythonAgentTest, TheExampleSolvesS1bOnMujoco) {
  if (!PackageBuilt()) GTEST_SKIP() << "the Python package ecaif is not built";
  // the handover through Int on the physics, as the built-in makes it
  EXPECT_EQ(ExpectTheBuiltinsMoves(kPaper, "ecaif", "", 1, "mujoco", {"S1b"}), 1);
}

}  // namespace
}  // namespace ecaif::bench
