#include "bench/run_command.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "bench/output_files.h"
#include "scenarios/model_builder.h"
#include "scenarios/mujoco_world.h"
#include "scenarios/symbolic_world.h"

namespace ecaif::bench {

const char kDecisionsCsvHeader[] =
    "case,agent,seed,timestep,controller,action,sent,probability,G,inference_us,outcome";
const char kEpisodesCsvHeader[] =
    "case,agent,seed,success,timesteps,sim_time_s,wall_time_s,failures,object_route,"
    "final_target,failed,error_message";

namespace {

using scenarios::DecisionRecord;
using scenarios::EpisodeResult;
using scenarios::Scenario;

std::string Number(double value, int precision) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
  return buffer;
}

// quotes a CSV field when it holds a comma, quote or newline
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string PaperAction(const Scenario& s, const scenarios::RobotAction& a) {
  return s.robots[a.robot].name + "->" + scenarios::PointLabel(s.grid, a.point);
}

// prints one line per episode, and every decision when verbose
class ConsoleRunReporter final : public RunReporter {
 public:
  ConsoleRunReporter(std::ostream& out, bool verbose) : out_(out), verbose_(verbose) {}

  void Begin(const Scenario& scenario) override {
    scenario_ = &scenario;
    out_ << "scenario " << scenario.name << " (" << scenario.source << ")\n";
  }

  void Episode(const EpisodeResult& r, const std::string& error) override {
    const Scenario& s = *scenario_;
    const scenarios::EpisodeRecord& e = r.episode;
    out_ << e.case_name << " " << scenarios::AgentKindName(e.agent) << " seed " << e.seed << ": ";
    if (!error.empty()) {
      out_ << "FAILED: " << error << "\n";
      return;
    }
    std::string trace;
    for (const DecisionRecord& d : r.decisions) {
      if (d.sent) trace += (trace.empty() ? "" : ", ") + PaperAction(s, d.action);
    }
    out_ << (e.success ? "success" : "no success") << " after " << e.timesteps
         << " timesteps; actions: " << (trace.empty() ? "(none)" : trace)
         << "; object route: " << scenarios::RouteText(s, e.object_route) << "\n";
    if (!verbose_) return;
    for (const DecisionRecord& d : r.decisions) {
      char line[256];
      std::snprintf(line, sizeof(line), "  tau %2d  %-10s %-20s %-8s p=%.4f  G=%9.4f  %s\n",
                    d.timestep, s.robots[d.controller].name.c_str(),
                    scenarios::ActionName(s, d.action).c_str(), d.sent ? "sent" : "-",
                    d.probability, d.G, scenarios::DecisionOutcomeName(d).c_str());
      out_ << line;
    }
  }

  void End() override {}

 private:
  std::ostream& out_;
  bool verbose_;
  const Scenario* scenario_ = nullptr;
};

// collects rows; writes decisions.csv, episodes.csv and scenario.yaml atomically at the end
class CsvRunReporter final : public RunReporter {
 public:
  explicit CsvRunReporter(std::filesystem::path dir) : dir_(std::move(dir)) {}

  void Begin(const Scenario& scenario) override {
    scenario_ = &scenario;
    decisions_ = std::string(kDecisionsCsvHeader) + "\n";
    episodes_ = std::string(kEpisodesCsvHeader) + "\n";
  }

  void Episode(const EpisodeResult& r, const std::string& error) override {
    if (error.empty()) decisions_ += DecisionRows(*scenario_, r);
    episodes_ += EpisodeRow(*scenario_, r, error);
  }

  void End() override {
    std::filesystem::create_directories(dir_);
    WriteFileAtomically(dir_ / "decisions.csv", decisions_);
    WriteFileAtomically(dir_ / "episodes.csv", episodes_);
    WriteFileAtomically(dir_ / "scenario.yaml", scenarios::SaveScenario(*scenario_));
  }

 private:
  std::filesystem::path dir_;
  const Scenario* scenario_ = nullptr;
  std::string decisions_;
  std::string episodes_;
};

}  // namespace

std::string DecisionRows(const Scenario& s, const EpisodeResult& r) {
  std::string rows;
  const scenarios::EpisodeRecord& e = r.episode;
  for (const DecisionRecord& d : r.decisions) {
    rows += CsvField(e.case_name) + "," + scenarios::AgentKindName(e.agent) + "," +
            std::to_string(e.seed) + "," + std::to_string(d.timestep) + "," +
            s.robots[d.controller].name + "," + CsvField(scenarios::ActionName(s, d.action)) + "," +
            (d.sent ? "1" : "0") + "," + Number(d.probability, 10) + "," + Number(d.G, 10) + "," +
            Number(d.latency_us, 6) + "," + scenarios::DecisionOutcomeName(d) + "\n";
  }
  return rows;
}

std::string EpisodeRow(const Scenario& s, const EpisodeResult& r, const std::string& error) {
  const scenarios::EpisodeRecord& e = r.episode;
  const bool failed = !error.empty();
  return CsvField(e.case_name) + "," + scenarios::AgentKindName(e.agent) + "," +
         std::to_string(e.seed) + "," + (e.success ? "1" : "0") + "," +
         std::to_string(e.timesteps) + "," + Number(e.sim_time_s, 6) + "," +
         Number(e.wall_time_s, 6) + "," + std::to_string(e.failures) + "," +
         CsvField(scenarios::RouteText(s, e.object_route)) + "," +
         (failed ? "" : scenarios::PointLabel(s.grid, e.final_target)) + "," +
         (failed ? "1" : "0") + "," + CsvField(error) + "\n";
}

int RunScenarios(const RunRequest& request, std::ostream& out, std::ostream& err) {
  // inputs: every problem here is the user's, reported on one line
  Scenario scenario;
  std::vector<const scenarios::Case*> cases;
  std::vector<scenarios::AgentKind> kinds;
  try {
    scenario = scenarios::LoadScenario(request.scenario_path, request.overrides);
    if (request.cases.empty()) {
      for (const scenarios::Case& c : scenario.cases) cases.push_back(&c);
    }
    for (const std::string& name : request.cases) cases.push_back(&scenarios::FindCase(scenario, name));
  } catch (const scenarios::ScenarioError& e) {
    err << "ecaif run: " << e.what() << "\n";
    return 2;
  }
  if (request.agent == "ecaif" || request.agent == "both") kinds.push_back(scenarios::AgentKind::kEcaif);
  if (request.agent == "aif" || request.agent == "both") kinds.push_back(scenarios::AgentKind::kBaseline);
  if (kinds.empty() || (request.backend != "symbolic" && request.backend != "mujoco") ||
      request.seeds < 1) {
    err << "ecaif run: expected --agent ecaif|aif|both, --backend symbolic|mujoco and --seeds >= 1, "
           "found "
        << request.agent << ", " << request.backend << ", " << request.seeds << "\n";
    return 2;
  }
  const std::uint64_t first_seed = request.seed.value_or(scenario.seed);
  // the world: the symbolic rules, or the scenario's MuJoCo scene (a scene that does not load is
  // bad input)
  std::unique_ptr<scenarios::World> world;
  try {
    if (request.backend == "mujoco") {
      world = std::make_unique<scenarios::MujocoWorld>(scenario);
    } else {
      world = std::make_unique<scenarios::SymbolicWorld>(scenario);
    }
  } catch (const std::exception& e) {
    err << "ecaif run: " << e.what() << "\n";
    return 2;
  }

  std::vector<std::unique_ptr<RunReporter>> reporters;
  reporters.push_back(std::make_unique<ConsoleRunReporter>(out, request.verbose || request.seeds == 1));
  if (!request.out_dir.empty()) reporters.push_back(std::make_unique<CsvRunReporter>(request.out_dir));
  for (auto& reporter : reporters) reporter->Begin(scenario);

  // the batch: a failing episode is a failed row, and the batch goes on
  int exit_code = 0;
  for (const scenarios::Case* c : cases) {
    for (scenarios::AgentKind kind : kinds) {
      const scenarios::CaseModels models = scenarios::BuildCaseModels(scenario, *c, kind);
      for (int k = 0; k < request.seeds; ++k) {
        const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
        EpisodeResult result;
        std::string error;
        try {
          result = scenarios::RunEpisode(scenario, *c, models, seed, *world);
        } catch (const std::exception& e) {
          result = EpisodeResult{};
          result.episode.case_name = c->name;
          result.episode.agent = kind;
          result.episode.seed = seed;
          error = e.what();
          exit_code = 1;
        }
        for (auto& reporter : reporters) reporter->Episode(result, error);
      }
    }
  }
  try {
    for (auto& reporter : reporters) reporter->End();
  } catch (const std::exception& e) {
    err << "ecaif run: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}

void AddRunCommand(CLI::App& app) {
  auto request = std::make_shared<RunRequest>();
  auto seed = std::make_shared<std::uint64_t>(0);
  CLI::App* command = app.add_subcommand(
      "run", "Run scenario cases with EC-AIF and/or the agent-centric baseline (Algorithm 1)");
  command->add_option("SCENARIO", request->scenario_path, "Scenario file (YAML)")->required();
  command->add_option("--case", request->cases, "Case(s) to run (default: all)");
  command->add_option("--agent", request->agent, "ecaif, aif or both (default)")
      ->check(CLI::IsMember({"ecaif", "aif", "both"}));
  command->add_option("--backend", request->backend, "World backend: symbolic (default) or mujoco")
      ->check(CLI::IsMember({"symbolic", "mujoco"}));
  CLI::Option* seed_option =
      command->add_option("--seed", *seed, "First seed (default: the scenario's seed)");
  command->add_option("--seeds", request->seeds, "Number of seeds: seed .. seed+N-1 (default 1)")
      ->check(CLI::PositiveNumber);
  command->add_option("--out", request->out_dir,
                      "Output folder for decisions.csv, episodes.csv, scenario.yaml");
  command->add_option("--set", request->overrides,
                      "Scenario override KEY=VALUE, e.g. agent.policy_len=3 (repeatable)");
  command->add_flag("--verbose", request->verbose, "Print every decision of every episode");
  command->callback([request, seed, seed_option]() {
    if (seed_option->count() > 0) request->seed = *seed;
    const int code = RunScenarios(*request, std::cout, std::cerr);
    if (code != 0) std::exit(code);
  });
}

}  // namespace ecaif::bench
