#include "bench/cli/report_command.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bench/output/csv_table.h"
#include "bench/output/derived_outputs.h"
#include "bench/output/output_files.h"
#include "bench/output/suite_outputs.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {
namespace {

// a suite folder: every scenario's run folder, then the suite's summary and figure
int RebuildSuiteReport(const std::filesystem::path& folder, std::ostream& out, std::ostream& err) {
  std::vector<SuiteMember> members;
  try {
    members = ReadSuiteRecord(folder).members;
  } catch (const std::exception& e) {
    err << "ecaif report: " << e.what() << "\n";
    return 2;
  }
  for (const SuiteMember& member : members) {
    if (const int code = RebuildReport((folder / member.folder).string(), out, err); code != 0) {
      return code;
    }
  }
  try {
    WriteSuiteOutputs(folder, members);
  } catch (const std::exception& e) {
    err << "ecaif report: " << e.what() << "\n";
    return 2;
  }
  out << "wrote " << (folder / "summary.csv").string() << " and "
      << (folder / "figures" / "success.png").string() << "\n";
  return 0;
}

}  // namespace

int RebuildReport(const std::string& dir, std::ostream& out, std::ostream& err) {
  const std::filesystem::path folder(dir);
  if (IsSuiteFolder(folder)) return RebuildSuiteReport(folder, out, err);
  try {
    // every input is read and parsed before anything is written
    if (!std::filesystem::is_directory(folder)) {
      throw std::runtime_error(dir + ": expected a run folder, found none");
    }
    const scenarios::Scenario scenario =
        scenarios::LoadScenario((folder / "scenario.yaml").string());
    const CsvTable episodes = ReadCsvFile(folder / "episodes.csv");
    const CsvTable decisions = ReadCsvFile(folder / "decisions.csv");
    PrepareOutputDir(folder);
    WriteDerivedOutputs(scenario, episodes, decisions, folder);
  } catch (const std::exception& e) {
    err << "ecaif report: " << e.what() << "\n";
    return 2;
  }
  out << "wrote " << (folder / "placements.csv").string() << ", "
      << (folder / "summary.csv").string() << " and " << (folder / "figures").string() << "/\n";
  return 0;
}

void AddReportCommand(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "report",
      "Rebuild placements.csv, summary.csv and figures/ of a run folder from its CSV files");
  command->add_option("DIR", *dir, "Run folder (ecaif run --out) or suite folder (ecaif bench)")
      ->required();
  command->callback([dir, &exit_code]() { exit_code = RebuildReport(*dir, std::cout, std::cerr); });
}

}  // namespace ecaif::bench
