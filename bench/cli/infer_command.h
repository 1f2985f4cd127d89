#pragma once

// `ecaif infer FILE.json`: runs a model file's agent step by step and prints its results.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "io/model_file.h"

namespace ecaif::bench {

// Options of one `ecaif infer` run.
struct InferRequest {
  std::string path;  // the model file
  // The policy inference; unset: the file's (tree, or si_pymdp with agent.sophisticated).
  std::optional<core::PlannerKind> planner;
  // The planners' cut (core::PlannerOptions::prune_mass), in [0, 1); unset: core::AutoPruneMass
  // of the planner (1e-3 for si, 0 for the others).
  std::optional<double> prune_mass;
  bool full = false;            // print q_pi and G even above 100000 policies
  unsigned long long seed = 0;  // seeds stochastic selection
};

// Runs the file's steps: at each, infer states from the observation and the prior (D, then B
// under the previous step's chosen action), infer policies, select an action. Returns
// {"name", "planner", "num_policies", "steps": [{"qs", "G", "q_pi", "action_marginals",
// "action_probabilities", "action"}, ...]} with the fixture format's field names; G and q_pi
// are left out when there are more than 100000 policies, unless request.full. A learning file
// (concentrations, a learning_loop or new_trial steps) runs pymdp's learning loop
// (core/learning_agent.h): each step then also prints pA and pB after its updates, and a
// new-trial step "new_trial": true and pD after its UpdateD; arrays of at most 4096 entries
// print dense ("shape", "data"), larger ones sparse ("shape", "nonzeros"), as the reader reads
// them.
nlohmann::json RunInfer(const io::ModelFile& file, const InferRequest& request);

// Registers the `infer` subcommand on `app`. Errors in the file print one line on stderr and
// leave exit code 2 in `exit_code` (0 otherwise).
void AddInferCommand(CLI::App& app, int& exit_code);

}  // namespace ecaif::bench
