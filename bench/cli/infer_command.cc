#include "bench/cli/infer_command.h"

#include <iostream>
#include <memory>

namespace ecaif::bench {
namespace {

constexpr std::size_t kMaxPrintedPolicies = 100'000;

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json ToJson(const std::vector<Eigen::VectorXd>& vectors) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& v : vectors) list.push_back(ToJson(v));
  return list;
}

}  // namespace

nlohmann::json RunInfer(const io::ModelFile& file, const InferRequest& request) {
  core::AgentOptions options = file.options;
  if (request.planner) options.planner.kind = *request.planner;
  if (request.full)
    options.planner.max_materialized_policies = std::numeric_limits<std::size_t>::max();
  core::Rng rng(request.seed);

  nlohmann::json out;
  out["name"] = file.name;
  out["planner"] = core::PlannerName(options.planner.kind);
  out["steps"] = nlohmann::json::array();
  core::AgentBeliefs beliefs;
  for (const io::ModelFileStep& step : file.steps) {
    const core::Decision decision = core::Decide(file.model, options, beliefs, step.obs, rng);
    out["num_policies"] = decision.policies.num_policies;
    nlohmann::json s;
    s["obs"] = step.obs;
    s["qs"] = ToJson(decision.qs);
    const bool print_policies =
        decision.policies.G.size() > 0 &&
        (request.full || decision.policies.num_policies <= kMaxPrintedPolicies);
    if (print_policies) {
      s["G"] = ToJson(decision.policies.G);
      s["q_pi"] = ToJson(decision.policies.q_pi);
    }
    s["action_marginals"] = ToJson(decision.policies.action_marginals);
    s["action_probabilities"] = ToJson(decision.action_probabilities);
    s["action"] = decision.action;
    out["steps"].push_back(std::move(s));
    beliefs = core::Remember(decision, decision.action);
  }
  return out;
}

void AddInferCommand(CLI::App& app, int& exit_code) {
  auto request = std::make_shared<InferRequest>();
  auto planner = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "infer", "Run a model file (ecaif-aif-fixture/1 JSON) step by step and print JSON results");
  command
      ->add_option("FILE", request->path,
                   "Model file: generative model, agent options, observations")
      ->required();
  command
      ->add_option("--planner", *planner,
                   "Policy inference: tree, enumerate, si_pymdp (pymdp.legacy's sophisticated "
                   "inference) or si (sophisticated inference in depth); default: the file's "
                   "(si_pymdp when agent.sophisticated is true, tree otherwise)")
      ->check(CLI::IsMember({"tree", "enumerate", "si_pymdp", "si"}));
  command->add_flag("--full", request->full, "Print G and q_pi even above 100000 policies");
  command->add_option("--seed", request->seed, "Seed for stochastic action selection");
  command->callback([request, planner, &exit_code]() {
    if (!planner->empty()) request->planner = core::ParsePlannerKind(*planner);
    try {
      const io::ModelFile file = io::LoadModelFile(request->path);
      std::cout << RunInfer(file, *request).dump() << '\n';
    } catch (const io::ModelFileError& e) {
      std::cerr << "ecaif infer: " << e.what() << '\n';
      exit_code = 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << "ecaif infer: " << request->path << ": " << e.what() << '\n';
      exit_code = 2;
    }
  });
}

}  // namespace ecaif::bench
