#include "bench/cli/merge_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/output/suite_outputs.h"
#include "bench/run/merge.h"
#include "bench/run/suite.h"

namespace ecaif::bench {

void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto out_dir = std::make_shared<std::string>();
  auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* command = app.add_subcommand(
      "merge",
      "Join the run folders (or suite folders) of the shards of one batch (--shard K/N) into one");
  command->add_option("OUT", *out_dir, "The merged run folder (new or empty)")->required();
  command->add_option("DIR", *dirs, "The shard folders, every shard 1/N .. N/N once")->required();
  command->callback([out_dir, dirs, &exit_code]() {
    // suite folders (ecaif bench) scenario by scenario, run folders as one batch
    exit_code = IsSuiteFolder(dirs->front()) ? MergeSuites(*out_dir, *dirs, std::cout, std::cerr)
                                             : MergeRuns(*out_dir, *dirs, std::cout, std::cerr);
  });
}

}  // namespace ecaif::bench
