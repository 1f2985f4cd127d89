#include "bench/cli/status_command.h"

#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bench/output/manifest.h"
#include "bench/output/suite_outputs.h"

namespace ecaif::bench {

int PrintFolderStatus(const std::string& dir, std::ostream& out, std::ostream& err) {
  const std::filesystem::path folder(dir);
  std::string status;
  try {
    if (IsSuiteFolder(folder)) {
      status = ReadSuiteRecord(folder).status;
    } else if (std::filesystem::is_regular_file(folder / "manifest.json")) {
      status = ReadRunManifest(folder).status;
    } else {
      err << "ecaif status: " << dir
          << ": expected a run folder (manifest.json) or a suite folder (" << kSuiteFile
          << "), found neither\n";
      return 2;
    }
  } catch (const std::exception& e) {
    err << "ecaif status: " << e.what() << "\n";
    return 2;
  }
  out << status << "\n";
  return 0;
}

void AddStatusCommand(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<std::string>();
  CLI::App* command =
      app.add_subcommand("status",
                         "Print the status of a run or suite folder: running (started, not ended: "
                         "running or resumable) or complete");
  command->add_option("DIR", *dir, "Run folder (ecaif run --out) or suite folder (ecaif bench)")
      ->required();
  command->callback(
      [dir, &exit_code]() { exit_code = PrintFolderStatus(*dir, std::cout, std::cerr); });
}

}  // namespace ecaif::bench
