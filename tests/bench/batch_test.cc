// The batch runner: canonical order, thread-count independence, world reuse, failed episodes,
// bad input and the report rebuilt from a run's CSV files.

#include "bench/run/batch.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "bench/cli/report_command.h"
#include "bench/cli/run_command.h"
#include "bench/output/console_reporter.h"
#include "bench/output/csv_schema.h"
#include "bench/output/csv_table.h"
#include "bench/output/derived_outputs.h"
#include "bench/output/files_reporter.h"
#include "bench/output/manifest.h"
#include "bench/output/output_files.h"
#include "bench/output/partial_run.h"
#include "bench/output/sha256.h"
#include "worlds/symbolic_world.h"

#include "tests/bench/run_folders.h"
#include "tests/bench/test_files.h"
#include "tests/sanitizers.h"

namespace ecaif::bench {
namespace {

using run_folders::ExpectSameResults;
using run_folders::FreshDir;
using run_folders::RunInto;
using run_folders::WithoutWallClock;
using testing_files::kPaper;
using testing_files::ReadAll;

// A symbolic world behind the World interface, for test worlds that change one call.
class WrappedSymbolicWorld : public scenarios::World {
 public:
  explicit WrappedSymbolicWorld(const scenarios::Scenario& s) : world_(s) {}
  void Reset(const scenarios::Case& c, std::uint64_t seed) override { world_.Reset(c, seed); }
  scenarios::WorldObservation Observe() const override { return world_.Observe(); }
  scenarios::ActionResult Apply(const scenarios::RobotAction& a) override {
    return world_.Apply(a);
  }
  void SetPosture(int robot, int posture) override { world_.SetPosture(robot, posture); }
  bool IsSuccess(const std::vector<int>& targets) const override {
    return world_.IsSuccess(targets);
  }
  double sim_time() const override { return world_.sim_time(); }

 private:
  worlds::SymbolicWorld world_;
};

// A symbolic world whose Reset throws for one seed, as a physical world might fail.
class ThrowingWorld final : public WrappedSymbolicWorld {
 public:
  ThrowingWorld(const scenarios::Scenario& s, std::uint64_t bad_seed)
      : WrappedSymbolicWorld(s), bad_seed_(bad_seed) {}
  void Reset(const scenarios::Case& c, std::uint64_t seed) override {
    if (seed == bad_seed_)
      throw std::runtime_error("simulated fault, \"seed\" " + std::to_string(seed));
    WrappedSymbolicWorld::Reset(c, seed);
  }

 private:
  std::uint64_t bad_seed_;
};

// A symbolic world whose actions take `delay` of wall time each, as a stuck simulation might.
class SlowWorld final : public WrappedSymbolicWorld {
 public:
  SlowWorld(const scenarios::Scenario& s, std::chrono::milliseconds delay)
      : WrappedSymbolicWorld(s), delay_(delay) {}
  scenarios::ActionResult Apply(const scenarios::RobotAction& a) override {
    std::this_thread::sleep_for(delay_);
    return WrappedSymbolicWorld::Apply(a);
  }

 private:
  std::chrono::milliseconds delay_;
};

// Records the order of the episodes it receives.
class OrderReporter final : public Reporter {
 public:
  void Begin(const BatchInfo& info) override { begun = static_cast<int>(info.episodes.size()); }
  void Episode(const EpisodeReport& report) override {
    const scenarios::EpisodeRecord& e = report.result.episode;
    order.push_back(e.case_name + " " + e.agent + " " + std::to_string(e.seed));
    indices.push_back(report.index);
  }
  void End(const BatchTotals& totals) override { ended = totals.episodes; }
  int begun = -1;
  int ended = -1;
  std::vector<std::string> order;
  std::vector<std::size_t> indices;
};

TEST(BatchTest, EpisodesArriveInCanonicalOrder) {
  BatchRequest request;
  request.scenario_path = kPaper;
  request.cases = {"S2b", "S1a"};
  request.agents = {{"aif", ""}, {"ecaif", ""}};
  request.seeds = 2;
  request.first_seed = 7;
  request.threads = 3;
  OrderReporter reporter;
  const BatchTotals totals = RunBatch(request, {&reporter});
  EXPECT_EQ(totals.episodes, 8);
  EXPECT_EQ(reporter.begun, 8);
  EXPECT_EQ(reporter.ended, 8);
  EXPECT_EQ(reporter.order,
            (std::vector<std::string>{"S2b ecaif 7", "S2b ecaif 8", "S2b aif 7", "S2b aif 8",
                                      "S1a ecaif 7", "S1a ecaif 8", "S1a aif 7", "S1a aif 8"}));
  EXPECT_EQ(reporter.indices, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(BatchTest, SymbolicResultsDoNotDependOnTheThreadCount) {
  // stochastic selection, so that the seeds matter
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.seeds = 4;
  request.batch.overrides = {"agent.selection=stochastic", "agent.alpha=2"};
  const std::filesystem::path one = FreshDir("ecaif_batch_symbolic_1");
  const std::filesystem::path two = FreshDir("ecaif_batch_symbolic_2");
  const std::filesystem::path fresh = FreshDir("ecaif_batch_symbolic_fresh");
  ASSERT_EQ(RunInto(request, one, 1), 0);
  ASSERT_EQ(RunInto(request, two, 2), 0);
  request.batch.reuse_worlds = false;
  ASSERT_EQ(RunInto(request, fresh, 2), 0);
  ExpectSameResults(one, two);
  ExpectSameResults(one, fresh);
  // 6 cases x 2 agents x 4 seeds
  EXPECT_EQ(ParseCsv(ReadAll(one / "episodes.csv"), "episodes.csv").rows.size(), 48U);
}

TEST(BatchTest, MujocoResultsDoNotDependOnTheThreadCountOrOnWorldReuse) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.backend = "mujoco";
  request.batch.cases = {"S1a"};
  request.batch.seeds = 2;
  const std::filesystem::path one = FreshDir("ecaif_batch_mujoco_1");
  const std::filesystem::path two = FreshDir("ecaif_batch_mujoco_2");
  const std::filesystem::path fresh = FreshDir("ecaif_batch_mujoco_fresh");
  ASSERT_EQ(RunInto(request, one, 1), 0);
  ASSERT_EQ(RunInto(request, two, 2), 0);
  request.batch.reuse_worlds = false;
  ASSERT_EQ(RunInto(request, fresh, 1), 0);
  ExpectSameResults(one, two);
  ExpectSameResults(one, fresh);
  // simulated time is part of the result and is not zero on MuJoCo
  const CsvTable episodes = ParseCsv(ReadAll(one / "episodes.csv"), "episodes.csv");
  ASSERT_EQ(episodes.rows.size(), 4U);
  EXPECT_NE(episodes.rows[0][episodes.Column("sim_time_s")], "0");
}

TEST(BatchTest, PhysicsDecidesAsTheSymbolicSemanticsInEveryCaseOfEveryScenario) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  // the MuJoCo cell assembled from each scenario file must realise the discrete rules
  // (docs/semantics.md): same decisions, same outcomes, same placements, for both agents
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(ECAIF_SOURCE_DIR) + "/scenarios/data")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 3u);  // paper.yaml and at least two others
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    RunRequest request;
    request.batch.scenario_path = file.string();
    const std::string stem = file.stem().string();
    const std::filesystem::path symbolic = FreshDir("ecaif_batch_semantics_symbolic_" + stem);
    const std::filesystem::path mujoco = FreshDir("ecaif_batch_semantics_mujoco_" + stem);
    ASSERT_EQ(RunInto(request, symbolic, 2), 0);
    request.batch.backend = "mujoco";
    ASSERT_EQ(RunInto(request, mujoco, 2), 0);
    const CsvTable a = WithoutWallClock(symbolic / "decisions.csv");
    const CsvTable b = WithoutWallClock(mujoco / "decisions.csv");
    ASSERT_EQ(a.rows.size(), b.rows.size());
    EXPECT_GT(a.rows.size(), 10U);
    for (std::size_t r = 0; r < a.rows.size(); ++r)
      EXPECT_EQ(a.rows[r], b.rows[r]) << "row " << r + 1;
    EXPECT_EQ(ReadAll(symbolic / "placements.csv"), ReadAll(mujoco / "placements.csv"));
    // and EC-AIF solves every case of the files of this repository on MuJoCo (in one episode
    // where the models are told everything; unknown_obstacle.yaml's cases need trials)
    if (!scenarios::LoadScenario(file.string()).unmodelled.empty()) continue;
    const CsvTable episodes = WithoutWallClock(mujoco / "episodes.csv");
    for (const auto& row : episodes.rows) {
      if (row[episodes.Column("agent")] == "ecaif") {
        EXPECT_EQ(row[episodes.Column("success")], "1") << row[episodes.Column("case")];
      }
    }
  }
}

TEST(BatchTest, FramesRenderTheFirstSeedWithoutChangingTheResults) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.backend = "mujoco";
  request.batch.cases = {"S1a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.seeds = 2;
  const std::filesystem::path plain = FreshDir("ecaif_batch_frames_off");
  const std::filesystem::path framed = FreshDir("ecaif_batch_frames_on");
  ASSERT_EQ(RunInto(request, plain, 2), 0);
  request.batch.frames = true;
  ASSERT_EQ(RunInto(request, framed, 2), 0);
  ExpectSameResults(plain, framed);
  // one sheet: the first seed of the one case x agent
  EXPECT_TRUE(std::filesystem::exists(framed / "figures" / "frames_S1a_ecaif.png"));
  int sheets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(framed / "figures")) {
    sheets += entry.path().filename().string().rfind("frames_", 0) == 0;
  }
  EXPECT_EQ(sheets, 1);
}

TEST(BatchTest, AnEpisodePastItsWallClockLimitIsAFailedRowAndTheBatchGoesOn) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1a", "S1b"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.episode_time_limit_s = 0.6;
  // S1a takes two actions (0.4 s, 0.2 s under the limit, enough for its decisions on a slow
  // sanitizer build), S1b four (0.8 s: past the limit from its third action on)
  request.batch.make_world = [](const scenarios::Scenario& s) {
    return std::make_unique<SlowWorld>(s, std::chrono::milliseconds(200));
  };
  const std::filesystem::path dir = FreshDir("ecaif_batch_timeout");
  EXPECT_EQ(RunInto(request, dir, 1), 1);
  const CsvTable episodes = ParseCsv(ReadAll(dir / "episodes.csv"), "episodes.csv");
  ASSERT_EQ(episodes.rows.size(), 2u);
  const std::size_t failed = episodes.Column("failed");
  const std::size_t message = episodes.Column("error_message");
  EXPECT_EQ(episodes.rows[0][failed], "0");
  EXPECT_EQ(episodes.rows[1][failed], "1");
  EXPECT_NE(episodes.rows[1][message].find("wall-clock limit of 0.6 s"), std::string::npos)
      << episodes.rows[1][message];
}

TEST(BatchTest, AThrowingTrialEndsItsSequenceAndTheOtherSeedsGoOn) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.seeds = 2;
  request.batch.trials = 3;
  // trial 2 of seed 0 throws; its trial 3 does not run; seed 1 plays all three
  const std::uint64_t bad = scenarios::TrialSeed(0, 2);
  request.batch.make_world = [bad](const scenarios::Scenario& s) {
    return std::make_unique<ThrowingWorld>(s, bad);
  };
  const std::filesystem::path dir = FreshDir("ecaif_batch_trial_throws");
  EXPECT_EQ(RunInto(request, dir, 1), 1);
  const CsvTable episodes = ParseCsv(ReadAll(dir / "episodes.csv"), "episodes.csv");
  ASSERT_EQ(episodes.rows.size(), 6u);
  const std::size_t failed = episodes.Column("failed");
  const std::size_t message = episodes.Column("error_message");
  const std::vector<std::string> expected_failed = {"0", "1", "1", "0", "0", "0"};
  for (std::size_t r = 0; r < 6; ++r) {
    EXPECT_EQ(episodes.rows[r][failed], expected_failed[r]) << "row " << r;
    EXPECT_EQ(episodes.rows[r][episodes.Column("trial")], std::to_string(r % 3 + 1));
  }
  EXPECT_NE(episodes.rows[1][message].find("simulated fault"), std::string::npos);
  EXPECT_NE(episodes.rows[2][message].find("not run: an earlier trial of seed 0 failed"),
            std::string::npos)
      << episodes.rows[2][message];
}

TEST(BatchTest, AThrowingEpisodeIsAFailedRowAndTheBatchGoesOn) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.seeds = 3;
  request.batch.make_world = [](const scenarios::Scenario& s) {
    return std::make_unique<ThrowingWorld>(s, 1);
  };
  const std::filesystem::path dir = FreshDir("ecaif_batch_failed");
  EXPECT_EQ(RunInto(request, dir, 2), 1);
  const std::string episodes = ReadAll(dir / "episodes.csv");
  EXPECT_TRUE(std::regex_search(
      episodes,
      std::regex(
          "\ndefault,S1a,ecaif,0,1,2,0,[^,]+,0,P7 -> P12,P12,0,0,0,0,0,,none,\n"
          "default,S1a,ecaif,1,0,0,0,[^,]+,0,,,0,0,0,0,1,\"simulated fault, \"\"seed\"\" 1\","
          "error,\n"
          "default,S1a,ecaif,2,1,2,0,[^,]+,0,P7 -> P12,P12,0,0,0,0,0,,none,\n$")))
      << episodes;
  // the summary counts the failed episode as a run without success
  EXPECT_NE(ReadAll(dir / "summary.csv").find("\ndefault,S1a,ecaif,3,2,0.666667,"),
            std::string::npos);
}

TEST(BatchTest, ReportRebuildsTheDerivedFilesExactly) {
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1b", "S1c"};
  request.batch.seeds = 3;
  request.batch.overrides = {"agent.selection=stochastic"};
  const std::filesystem::path dir = FreshDir("ecaif_batch_report");
  ASSERT_EQ(RunInto(request, dir, 2), 0);
  const std::vector<std::string> derived = {"placements.csv", "summary.csv",
                                            "figures/heatmap_S1b_ecaif.png",
                                            "figures/trace_S1c_aif.png", "figures/success.png"};
  std::vector<std::string> before;
  before.reserve(derived.size());
  for (const std::string& file : derived) before.push_back(ReadAll(dir / file));
  std::filesystem::remove(dir / "placements.csv");
  std::filesystem::remove(dir / "summary.csv");
  std::filesystem::remove_all(dir / "figures");

  std::ostringstream out, err;
  ASSERT_EQ(RebuildReport(dir.string(), out, err), 0) << err.str();
  for (std::size_t i = 0; i < derived.size(); ++i) {
    EXPECT_FALSE(before[i].empty()) << derived[i];
    EXPECT_EQ(ReadAll(dir / derived[i]), before[i]) << derived[i];
  }
}

TEST(BatchTest, ReportOfAFolderWithoutRunsIsExitCodeTwo) {
  const std::filesystem::path dir = FreshDir("ecaif_batch_report_empty");
  std::filesystem::create_directories(dir);
  std::ostringstream out, err;
  EXPECT_EQ(RebuildReport(dir.string(), out, err), 2);
  EXPECT_TRUE(
      std::regex_search(err.str(), std::regex("^ecaif report: [^\n]*scenario.yaml[^\n]*\n$")))
      << err.str();
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.csv"));
}

TEST(BatchTest, BadInputIsOneLineAndExitCodeTwo) {
  struct BadCase {
    std::string argument;
    std::function<void(RunRequest&)> change;
  };
  const std::filesystem::path file = FreshDir("ecaif_batch_not_a_folder");
  std::ofstream(file) << "a file, not a folder\n";
  const std::vector<BadCase> cases = {
      {"--threads", [](RunRequest& r) { r.batch.threads = 0; }},
      {"--seeds", [](RunRequest& r) { r.batch.seeds = 0; }},
      {"--case", [](RunRequest& r) { r.batch.cases = {"S9"}; }},
      {"--case",
       [](RunRequest& r) {
         r.batch.cases = {"S1a", "S1a"};
       }},
      {"--agent", [](RunRequest& r) { r.batch.agents = {}; }},
      {"--backend", [](RunRequest& r) { r.batch.backend = "bullet"; }},
      {"--frames", [](RunRequest& r) { r.batch.frames = true; }},
      {"--out", [&](RunRequest& r) { r.batch.out_dir = (file / "run").string(); }},
  };
  for (const BadCase& bad : cases) {
    RunRequest request;
    request.batch.scenario_path = kPaper;
    request.batch.out_dir = FreshDir("ecaif_batch_bad_input").string();
    bad.change(request);
    std::ostringstream out, err;
    EXPECT_EQ(RunScenarios(request, out, err), 2) << bad.argument;
    EXPECT_TRUE(
        std::regex_match(err.str(), std::regex("ecaif run: " + bad.argument + ": [^\n]+\n")))
        << err.str();
    EXPECT_TRUE(out.str().empty()) << out.str();
    EXPECT_FALSE(
        std::filesystem::exists(std::filesystem::path(request.batch.out_dir) / "episodes.csv"));
  }
}

TEST(BatchTest, ADeclaredReachThatPhysicsContradictsIsRefusedBeforeAnyEpisode) {
  // P15 lies beyond UR5e's safety zone: declaring it reachable is refused on MuJoCo, in one line
  // naming the robot and the point, with exit code 2 and no files; the symbolic world, which has
  // no physics, runs it, and so does MuJoCo with the check skipped
  RunRequest request;
  request.batch.scenario_path = kPaper;
  request.batch.cases = {"S1a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.backend = "mujoco";
  request.batch.overrides = {
      "robots.UR5e.reach=[P1, UO, Int, P6, P7, P8, P9, P11, P12, P13, P14, P15]"};
  request.batch.out_dir = FreshDir("ecaif_batch_bad_reach").string();
  std::ostringstream out, err;
  EXPECT_EQ(RunScenarios(request, out, err), 2);
  EXPECT_TRUE(std::regex_match(
      err.str(), std::regex("ecaif run: reach check of [^\n]*paper.yaml: robot UR5e at P15: the "
                            "scenario declares it reachable, physics does not reach it "
                            "\\(outside_safety_zone[^\n]*--skip-reach-check runs anyway\n")))
      << err.str();
  EXPECT_FALSE(
      std::filesystem::exists(std::filesystem::path(request.batch.out_dir) / "episodes.csv"));
  request.batch.check_reach = false;
  EXPECT_EQ(RunInto(request, FreshDir("ecaif_batch_bad_reach_skipped"), 1), 0);
  request.batch.check_reach = true;
  request.batch.backend = "symbolic";
  EXPECT_EQ(RunInto(request, FreshDir("ecaif_batch_bad_reach_symbolic"), 1), 0);
}

TEST(BatchTest, ProgressLineCountsEpisodes) {
  BatchRequest request;
  request.scenario_path = kPaper;
  request.cases = {"S1a"};
  request.seeds = 2;
  std::ostringstream progress;
  RunBatch(request, {}, &progress);
  EXPECT_TRUE(std::regex_match(progress.str(),
                               std::regex("(\r[1-3]/4 episodes  [0-9.]+/s  eta [0-9hms]+   )*"
                                          "\r4/4 episodes  [0-9.]+/s  eta 0s   \n")))
      << progress.str();
}

}  // namespace
}  // namespace ecaif::bench
