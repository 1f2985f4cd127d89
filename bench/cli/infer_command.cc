#include "bench/cli/infer_command.h"

#include <algorithm>
#include <iostream>
#include <memory>

#include "core/learning_agent.h"

namespace ecaif::bench {
namespace {

constexpr std::size_t kMaxPrintedPolicies = 100'000;
// Concentration arrays of at most this many entries print dense ("data"), larger ones sparse
// ("nonzeros").
constexpr std::size_t kMaxDenseArrayEntries = 4096;

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json ToJson(const std::vector<Eigen::VectorXd>& vectors) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& v : vectors) list.push_back(ToJson(v));
  return list;
}

// Returns one array of the model-file format: {"shape", "data"} (C order) when it has at most
// kMaxDenseArrayEntries entries, else {"shape", "nonzeros": [[i0, i1, ..., value], ...]} with
// its nonzero entries in C order. `entries` lists (flat C-order index, value), any order.
nlohmann::json ArrayJson(const std::vector<long>& shape,
                         std::vector<std::pair<std::size_t, double>> entries) {
  std::size_t size = 1;
  for (long n : shape) size *= static_cast<std::size_t>(n);
  nlohmann::json array;
  array["shape"] = shape;
  if (size <= kMaxDenseArrayEntries) {
    std::vector<double> data(size, 0.0);
    for (const auto& [flat, value] : entries) data[flat] = value;
    array["data"] = data;
    return array;
  }
  std::sort(entries.begin(), entries.end());
  nlohmann::json nonzeros = nlohmann::json::array();
  std::vector<int> sizes(shape.begin(), shape.end());
  for (const auto& [flat, value] : entries) {
    if (value == 0.0) continue;
    nlohmann::json entry = core::StateTuple(sizes, flat);
    entry.push_back(value);
    nonzeros.push_back(std::move(entry));
  }
  array["nonzeros"] = std::move(nonzeros);
  return array;
}

// Returns pA (or any A-shaped list) in the model-file format, one array per modality of shape
// [num_obs[m], num_states...].
nlohmann::json LikelihoodsJson(const core::GenerativeModel& model,
                               const std::vector<core::SparseMatrix>& arrays) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t m = 0; m < arrays.size(); ++m) {
    std::vector<long> shape = {model.num_obs[m]};
    for (int n : model.num_states) shape.push_back(n);
    const auto joint = static_cast<std::size_t>(arrays[m].cols());
    std::vector<std::pair<std::size_t, double>> entries;
    for (Eigen::Index col = 0; col < arrays[m].outerSize(); ++col) {
      for (core::SparseMatrix::InnerIterator it(arrays[m], col); it; ++it) {
        entries.emplace_back(
            static_cast<std::size_t>(it.row()) * joint + static_cast<std::size_t>(col), it.value());
      }
    }
    list.push_back(ArrayJson(shape, std::move(entries)));
  }
  return list;
}

// Returns pB (or any B-shaped list) in the model-file format, one array per factor of shape
// [num_states[f], num_states[f], num_controls[f]].
nlohmann::json TransitionsJson(const std::vector<std::vector<core::SparseMatrix>>& arrays) {
  nlohmann::json list = nlohmann::json::array();
  for (const std::vector<core::SparseMatrix>& controls : arrays) {
    const long n = controls.front().rows();
    const auto num_controls = static_cast<std::size_t>(controls.size());
    std::vector<std::pair<std::size_t, double>> entries;
    for (std::size_t u = 0; u < num_controls; ++u) {
      for (Eigen::Index col = 0; col < controls[u].outerSize(); ++col) {
        for (core::SparseMatrix::InnerIterator it(controls[u], col); it; ++it) {
          const auto flat = static_cast<std::size_t>(it.row() * n + col);
          entries.emplace_back(flat * num_controls + u, it.value());
        }
      }
    }
    list.push_back(ArrayJson({n, n, static_cast<long>(num_controls)}, std::move(entries)));
  }
  return list;
}

// Returns the printed results of one decision on `step` (the keys every file prints).
nlohmann::json StepJson(const io::ModelFileStep& step, const core::Decision& decision,
                        const InferRequest& request) {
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
  return s;
}

// Returns true when the file learns: it has concentrations, states a learning loop or starts a
// trial at some step.
bool Learns(const io::ModelFile& file) {
  if (!file.model.pA.empty() || !file.model.pB.empty() || !file.model.pD.empty()) return true;
  if (file.learning_loop) return true;
  for (const io::ModelFileStep& step : file.steps) {
    if (step.new_trial) return true;
  }
  return false;
}

// Runs a learning file through core/learning_agent.h and appends its steps to out["steps"]:
// the base keys, and after each step's updates pA and pB (when the model has them), and on a
// new-trial step "new_trial": true and pD.
void RunLearning(const io::ModelFile& file, const core::AgentOptions& options,
                 const InferRequest& request, core::Rng& rng, nlohmann::json& out) {
  core::LearnerState state = core::MakeLearner(file.model);
  for (const io::ModelFileStep& step : file.steps) {
    if (step.new_trial) core::BeginTrial(state, options.learning);
    const core::Decision decision = core::LearnAndDecide(state, options, step.obs, rng);
    out["num_policies"] = decision.policies.num_policies;
    nlohmann::json s = StepJson(step, decision, request);
    if (step.new_trial) {
      s["new_trial"] = true;
      if (!state.model.pD.empty()) s["pD"] = ToJson(state.model.pD);
    }
    if (!state.model.pA.empty()) s["pA"] = LikelihoodsJson(state.model, state.model.pA);
    if (!state.model.pB.empty()) s["pB"] = TransitionsJson(state.model.pB);
    out["steps"].push_back(std::move(s));
    core::RememberLearned(state, decision, decision.action);
  }
}

}  // namespace

nlohmann::json RunInfer(const io::ModelFile& file, const InferRequest& request) {
  core::AgentOptions options = file.options;
  if (request.planner) options.planner.kind = *request.planner;
  options.planner.prune_mass = request.prune_mass.value_or(core::AutoPruneMass(options.planner.kind));
  if (request.full)
    options.planner.max_materialized_policies = std::numeric_limits<std::size_t>::max();
  core::Rng rng(request.seed);

  nlohmann::json out;
  out["name"] = file.name;
  out["planner"] = core::PlannerName(options.planner.kind);
  out["prune_mass"] = options.planner.prune_mass;
  out["steps"] = nlohmann::json::array();
  if (Learns(file)) {
    RunLearning(file, options, request, rng, out);
    return out;
  }
  core::AgentBeliefs beliefs;
  for (const io::ModelFileStep& step : file.steps) {
    const core::Decision decision = core::Decide(file.model, options, beliefs, step.obs, rng);
    out["num_policies"] = decision.policies.num_policies;
    out["steps"].push_back(StepJson(step, decision, request));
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
  auto prune_mass = std::make_shared<std::string>("auto");
  command
      ->add_option("--prune-mass", *prune_mass,
                   "The planners' cut: each belief cut to its most probable states holding 1 - "
                   "this of its mass, in [0, 1) (0: exact), or auto: 0.001 for si, 0 for the "
                   "others (docs/method.md)")
      ->check([](const std::string& value) -> std::string {
        if (value == "auto") return "";
        try {
          std::size_t used = 0;
          const double number = std::stod(value, &used);
          if (used == value.size() && number >= 0.0 && number < 1.0) return "";
        } catch (const std::exception&) {
        }
        return "expected a number in [0, 1) or auto, found '" + value + "'";
      });
  command->add_flag("--full", request->full, "Print G and q_pi even above 100000 policies");
  command->add_option("--seed", request->seed, "Seed for stochastic action selection");
  command->callback([request, planner, prune_mass, &exit_code]() {
    if (!planner->empty()) request->planner = core::ParsePlannerKind(*planner);
    if (*prune_mass != "auto") request->prune_mass = std::stod(*prune_mass);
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
