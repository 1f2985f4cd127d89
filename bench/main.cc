// The `ecaif` command line.

#include <CLI/CLI.hpp>

#include "bench/check_command.h"
#include "bench/doctor_command.h"
#include "bench/infer_command.h"
#include "bench/merge_command.h"
#include "bench/reach_check.h"
#include "bench/report_command.h"
#include "bench/run_command.h"

int main(int argc, char** argv) {
  CLI::App app{"ecaif: Environment-Centric Active Inference benchmark harness"};
  app.set_version_flag("--version", std::string("ecaif ") + ECAIF_VERSION);
  app.require_subcommand(1);
  ecaif::bench::AddInferCommand(app);
  ecaif::bench::AddRunCommand(app);
  ecaif::bench::AddBenchCommand(app);
  ecaif::bench::AddMergeCommand(app);
  ecaif::bench::AddReportCommand(app);
  ecaif::bench::AddCheckCommand(app);
  ecaif::bench::AddDoctorCommand(app);
  ecaif::bench::AddReachCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // usage errors exit with 2 (CLI11's own code for --help and --version is 0)
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return 0;
}
