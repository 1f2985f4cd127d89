// The suite of `ecaif bench`: one run folder per scenario equal to `ecaif run FILE`, the suite's
// summary, record and figure, refused input before any file, per-scenario checks, resume and
// merged shards.

#include "bench/run/suite.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bench/cli/bench_command.h"
#include "bench/cli/status_command.h"
#include "bench/output/csv_table.h"
#include "bench/output/expectations.h"
#include "bench/output/suite_outputs.h"
#include "scenarios/scenario.h"

#include "tests/bench/run_folders.h"
#include "tests/bench/test_files.h"
#include "tests/sanitizers.h"

namespace ecaif::bench {
namespace {

using run_folders::ExpectSameResults;
using run_folders::FreshDir;
using testing_files::kPaper;
using testing_files::ReadAll;

// two scenario files of the repository: the paper's cell and one that moves a base in it (both
// quick on the symbolic backend: each test of this file runs the suite in its own process)
const std::vector<std::string> kFiles = {kPaper, "scenarios/data/moved_base.yaml"};

// the suite request of the tests: symbolic, 2 seeds, stochastic selection (the seeds matter)
SuiteRequest SymbolicSuite(const std::filesystem::path& out, int threads = 2) {
  SuiteRequest request;
  request.paths = kFiles;
  request.run.command = "bench";
  request.run.detail = ConsoleDetail::kTotals;
  request.run.batch.seeds = 2;
  request.run.batch.threads = threads;
  request.run.batch.overrides = {"agent.selection=stochastic", "agent.alpha=2"};
  request.run.batch.out_dir = out.string();
  return request;
}

// runs `request`; the exit code, with stdout and stderr in `out` and `err`
int RunSuiteOf(const SuiteRequest& request, std::string* out = nullptr,
               std::string* err = nullptr) {
  std::ostringstream o, e;
  const int code = RunSuite(request, o, e);
  if (out != nullptr) *out = o.str();
  if (err != nullptr) *err = e.str();
  return code;
}

// the name of each file's scenario
std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  names.reserve(kFiles.size());
  for (const std::string& file : kFiles) names.push_back(scenarios::LoadScenario(file).name);
  return names;
}

// the file names under `dir`/figures
std::set<std::string> FigureNames(const std::filesystem::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "figures")) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

// Expects two suite folders to hold the same results (wall-clock columns aside).
void ExpectSameSuite(const std::filesystem::path& a, const std::filesystem::path& b) {
  for (const std::string& name : ScenarioNames()) ExpectSameResults(a / name, b / name);
  const CsvTable ta = run_folders::WithoutWallClock(a / "summary.csv");
  const CsvTable tb = run_folders::WithoutWallClock(b / "summary.csv");
  EXPECT_EQ(ta.header, tb.header);
  EXPECT_EQ(ta.rows, tb.rows);
}

// One suite, run once per test process for the tests that read it, on first use (so that a test
// skipped under the sanitizers does not run it).
class SuiteTest : public ::testing::Test {
 protected:
  // the suite's folder
  static const std::filesystem::path& Dir() {
    Run();
    return *dir_;
  }
  // what the suite printed
  static const std::string& Console() {
    Run();
    return *console_;
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete console_;
    dir_ = nullptr;
    console_ = nullptr;
  }

 private:
  static void Run() {
    if (dir_ != nullptr) return;
    dir_ = new std::filesystem::path(FreshDir("ecaif_suite"));
    console_ = new std::string();
    std::string err;
    ASSERT_EQ(RunSuiteOf(SymbolicSuite(*dir_), console_, &err), 0) << err;
  }
  static std::filesystem::path* dir_;
  static std::string* console_;
};
std::filesystem::path* SuiteTest::dir_ = nullptr;
std::string* SuiteTest::console_ = nullptr;

TEST(SuiteFilesTest, AFolderIsItsYamlFilesSortedByName) {
  std::vector<std::string> expected;
  for (const auto& entry : std::filesystem::directory_iterator("scenarios/data")) {
    if (entry.path().extension() == ".yaml") expected.push_back(entry.path().string());
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(SuiteFiles({"scenarios/data"}), expected);
  EXPECT_GE(expected.size(), 2u);
  EXPECT_EQ(SuiteFiles({kPaper, "scenarios/data"}).front(), kPaper);
  EXPECT_THROW(SuiteFiles({"no/such/folder"}), BatchInputError);
  EXPECT_THROW(SuiteFiles({"docs/figures"}), BatchInputError);  // no *.yaml files
}

TEST_F(SuiteTest, WritesOneRunFolderPerScenarioAndTheSuiteFiles) {
  const SuiteRecord record = ReadSuiteRecord(Dir());
  EXPECT_EQ(record.status, "complete");
  std::vector<std::string> names;
  for (const SuiteMember& m : record.members) names.push_back(m.name);
  EXPECT_EQ(names, ScenarioNames());
  // the suite's summary: a leading scenario column, every row of every scenario's summary
  const CsvTable summary = ReadCsvFile(Dir() / "summary.csv");
  ASSERT_FALSE(summary.header.empty());
  EXPECT_EQ(summary.header.front(), "scenario");
  std::size_t rows = 0;
  std::set<std::string> in_summary;
  for (const auto& row : summary.rows) in_summary.insert(row.front());
  for (const std::string& name : names) {
    EXPECT_TRUE(std::filesystem::is_regular_file(Dir() / name / "manifest.json")) << name;
    const CsvTable own = ReadCsvFile(Dir() / name / "summary.csv");
    EXPECT_EQ(std::vector<std::string>(summary.header.begin() + 1, summary.header.end()),
              own.header);
    rows += own.rows.size();
    EXPECT_EQ(in_summary.count(name), 1u) << name;
    // the console: a header line per scenario
    EXPECT_NE(Console().find("scenario " + name + " ("), std::string::npos) << Console();
  }
  EXPECT_EQ(summary.rows.size(), rows);
  EXPECT_TRUE(std::filesystem::is_regular_file(Dir() / "figures" / "success.png"));
  EXPECT_NE(Console().find("suite: 2 scenarios, 36 episodes, 0 failed, "), std::string::npos)
      << Console();
}

// `ecaif status`: the suite's record and each scenario folder's manifest, one word; a stopped
// batch's "running"; a folder without a record refused with its name.
TEST_F(SuiteTest, StatusPrintsTheRecordedStatus) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const auto status_of = [](const std::filesystem::path& dir, std::string* err = nullptr) {
    std::ostringstream out, e;
    const int code = PrintFolderStatus(dir.string(), out, e);
    if (err != nullptr) *err = e.str();
    return std::to_string(code) + " " + out.str();
  };
  EXPECT_EQ(status_of(Dir()), "0 complete\n");
  for (const std::string& name : ScenarioNames()) {
    EXPECT_EQ(status_of(Dir() / name), "0 complete\n") << name;
  }
  // a copy of a run folder whose manifest and suite record say the batch did not end
  const std::filesystem::path stopped = FreshDir("ecaif_suite_status");
  std::filesystem::create_directories(stopped / "run");
  const std::vector<std::pair<std::filesystem::path, std::filesystem::path>> copies = {
      {Dir() / ScenarioNames().front() / "manifest.json", stopped / "run" / "manifest.json"},
      {Dir() / kSuiteFile, stopped / kSuiteFile}};
  for (const auto& [from, to] : copies) {
    std::string text = ReadAll(from);
    const std::size_t at = text.find("\"complete\"");
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, 10, "\"running\"");
    std::ofstream(to) << text;
  }
  EXPECT_EQ(status_of(stopped / "run"), "0 running\n");
  EXPECT_EQ(status_of(stopped), "0 running\n");
  // neither record, or a record that is not JSON: exit 2, nothing on stdout
  const std::filesystem::path empty = FreshDir("ecaif_suite_status_empty");
  std::filesystem::create_directories(empty);
  std::string err;
  EXPECT_EQ(status_of(empty, &err), "2 ");
  EXPECT_NE(err.find(empty.string() + ": expected a run folder (manifest.json) or a suite folder"),
            std::string::npos)
      << err;
  std::ofstream(empty / "manifest.json") << "{ not json";
  EXPECT_EQ(status_of(empty, &err), "2 ");
  EXPECT_NE(err.find((empty / "manifest.json").string() + ": expected a manifest (JSON)"),
            std::string::npos)
      << err;
}

TEST_F(SuiteTest, EachScenarioEqualsItsOwnRun) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  for (const std::string& file : kFiles) {
    const std::string name = scenarios::LoadScenario(file).name;
    RunRequest run;
    run.batch.scenario_path = file;
    run.batch.seeds = 2;
    run.batch.overrides = {"agent.selection=stochastic", "agent.alpha=2"};
    const std::filesystem::path alone = FreshDir("ecaif_suite_alone_" + name);
    ASSERT_EQ(run_folders::RunInto(run, alone, 1), 0);
    ExpectSameResults(Dir() / name, alone);
    EXPECT_EQ(FigureNames(Dir() / name), FigureNames(alone)) << name;
  }
}

TEST_F(SuiteTest, ChecksEveryScenarioAgainstItsEntry) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const std::vector<std::string> names = ScenarioNames();
  const std::filesystem::path expect = Dir() / "expect.yaml";
  const auto check = [&](const std::string& text) {
    std::ofstream(expect) << text;
    return CheckFolder(Dir(), LoadExpectations(expect), expect.string());
  };
  const auto failed = [](const std::vector<CheckLine>& lines) {
    return std::count_if(lines.begin(), lines.end(),
                         [](const CheckLine& l) { return l.verdict != Verdict::kInside; });
  };
  // every scenario's first case: EC-AIF solves it (the bands are wide: 2 seeds)
  std::string entries;
  for (const std::string& file : kFiles) {
    const scenarios::Scenario s = scenarios::LoadScenario(file);
    entries += "  " + s.name + ": {" + s.cases.front().name + ": {ecaif: [0.5, 1.0]}}\n";
  }
  const std::string head = "format: ecaif-expect/1\nscenarios:\n";
  const std::vector<CheckLine> pass = check(head + entries);
  EXPECT_EQ(pass.size(), names.size());
  EXPECT_EQ(failed(pass), 0) << FormatCheck(pass);
  EXPECT_NE(FormatCheck(pass).find("check: 2 passed, 0 failed"), std::string::npos);

  // an entry without a scenario in the folder
  const std::string extra = head + entries + "  " + names[0] + "_more: {X: {aif: [0, 1]}}\n";
  const std::vector<CheckLine> no_run = check(extra);
  EXPECT_EQ(failed(no_run), 1);
  EXPECT_EQ(no_run.back().verdict, Verdict::kNoRun);
  EXPECT_NE(FormatCheck(no_run).find("NO RUN"), std::string::npos);
  // a band violated
  std::string tight = entries;
  tight.replace(tight.find("[0.5, 1.0]"), 10, "[0.0, 0.0]");
  EXPECT_EQ(check(head + tight).front().verdict, Verdict::kOutside);

  // a scenario of the folder without an entry
  const std::string first_only = head + entries.substr(0, entries.find('\n') + 1);
  const std::vector<CheckLine> no_bands = check(first_only);
  EXPECT_EQ(failed(no_bands), 1);
  EXPECT_EQ(no_bands.back().verdict, Verdict::kNoBands);
  EXPECT_EQ(no_bands.back().band.scenario, names[1]);
  EXPECT_NE(FormatCheck(no_bands).find("NO BANDS"), std::string::npos);

  // a cases: file does not check a suite folder, but checks one of its run folders
  std::ofstream(expect) << "format: ecaif-expect/1\ncases:\n  S1a: {ecaif: [0.5, 1.0]}\n";
  EXPECT_THROW(CheckFolder(Dir(), LoadExpectations(expect), expect.string()), ExpectationError);
  // a per-scenario file checks a run folder by its scenario's entry
  std::ofstream(expect) << head + entries;
  const std::vector<CheckLine> one = CheckFolder(Dir() / names[1], LoadExpectations(expect), "");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].band.scenario, names[1]);
  EXPECT_EQ(one[0].verdict, Verdict::kInside);
}

TEST_F(SuiteTest, ResumeRunsTheScenariosNotDone) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  // a suite killed after its first scenario: the second's folder missing, the record running
  const std::filesystem::path dir = FreshDir("ecaif_suite_resume");
  std::filesystem::copy(Dir(), dir, std::filesystem::copy_options::recursive);
  const std::vector<std::string> names = ScenarioNames();
  std::filesystem::remove_all(dir / names[1]);
  std::filesystem::remove(dir / "summary.csv");
  SuiteRecord record = ReadSuiteRecord(dir);
  record.status = "running";
  std::ofstream(dir / kSuiteFile) << SuiteJson(record);
  SuiteRequest resume;
  resume.run.command = "bench";
  resume.run.resume_dir = dir.string();
  std::string out, err;
  ASSERT_EQ(RunSuiteOf(resume, &out, &err), 0) << err;
  EXPECT_NE(out.find("scenario " + names[0] + ": complete"), std::string::npos) << out;
  EXPECT_EQ(ReadSuiteRecord(dir).status, "complete");
  ExpectSameSuite(Dir(), dir);
  ASSERT_EQ(RunSuiteOf(resume, &out, &err), 0) << err;
  EXPECT_NE(out.find("nothing to resume"), std::string::npos) << out;
}

TEST_F(SuiteTest, MergedShardsEqualOneProcess) {
  ECAIF_SKIP_UNDER_SANITIZERS();
  const std::filesystem::path root = FreshDir("ecaif_suite_shards");
  std::vector<std::string> shards;
  for (int k = 1; k <= 2; ++k) {
    SuiteRequest request = SymbolicSuite(root / ("shard-" + std::to_string(k)), 1);
    request.run.batch.shard = Shard{k, 2};
    std::string err;
    ASSERT_EQ(RunSuiteOf(request, nullptr, &err), 0) << err;
    shards.push_back(request.run.batch.out_dir);
  }
  std::ostringstream out, err;
  ASSERT_EQ(MergeSuites((root / "merged").string(), shards, out, err), 0) << err.str();
  ExpectSameSuite(Dir(), root / "merged");
  EXPECT_EQ(ReadSuiteRecord(root / "merged").status, "complete");
  // a missing shard is refused by the scenarios' merge
  std::ostringstream out2, err2;
  EXPECT_EQ(MergeSuites((root / "merged2").string(), {shards[0]}, out2, err2), 2);
  EXPECT_NE(err2.str().find("ecaif merge: "), std::string::npos) << err2.str();
}

TEST(SuiteInputTest, DuplicateScenarioNamesAreRefused) {
  const std::filesystem::path dir = FreshDir("ecaif_suite_duplicate");
  SuiteRequest request = SymbolicSuite(dir);
  request.paths = {kPaper, kFiles[1], kPaper};
  std::string err;
  EXPECT_EQ(RunSuiteOf(request, nullptr, &err), 2);
  const std::string name = scenarios::LoadScenario(kPaper).name;
  EXPECT_EQ(err, "ecaif bench: two scenarios are named " + name + ": " + kPaper + " and " + kPaper +
                     " (a suite needs distinct names: they name its folders)\n");
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(SuiteInputTest, ASetKeyOneScenarioLacksIsRefusedBeforeAnyFile) {
  // an object that only the second file has
  const std::string two_objects = "scenarios/data/two_objects.yaml";
  const scenarios::Scenario second = scenarios::LoadScenario(two_objects);
  const std::string object = second.objects.back().name;
  // its own start: a change of nothing in that file
  const std::string point = scenarios::PointLabel(second.grid, second.objects.back().start);
  const std::filesystem::path dir = FreshDir("ecaif_suite_bad_set");
  SuiteRequest request = SymbolicSuite(dir);
  request.paths = {two_objects, kFiles[0]};
  request.run.batch.overrides = {"objects." + object + ".start=" + point};
  std::string err;
  EXPECT_EQ(RunSuiteOf(request, nullptr, &err), 2);
  EXPECT_EQ(err.rfind("ecaif bench: scenario " + kFiles[0] + ": override \"objects." + object, 0),
            0u)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(SuiteInputTest, CasesFilterEachScenario) {
  const std::vector<std::string> names = ScenarioNames();
  const scenarios::Scenario first = scenarios::LoadScenario(kFiles[0]);
  SuiteRequest request = SymbolicSuite("");
  request.run.batch.cases = {first.cases.back().name};
  std::string out, err;
  EXPECT_EQ(RunSuiteOf(request, &out, &err), 0) << err;
  EXPECT_NE(out.find("suite: 1 scenario, 4 episodes"), std::string::npos) << out;
  request.run.batch.cases = {"no_such_case"};
  EXPECT_EQ(RunSuiteOf(request, &out, &err), 2);
  EXPECT_NE(err.find("--case: no_such_case is a case of no scenario of the suite"),
            std::string::npos)
      << err;
}

}  // namespace
}  // namespace ecaif::bench
