#include "agents/registry.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "scenarios/model_agent.h"
#include "scenarios/optimal_agent.h"

namespace ecaif::agents {
namespace {

using scenarios::AgentKind;

// EC-AIF or a baseline: the models of every case, shared by the workers' agents
class ModelPlan final : public AgentPlan {
 public:
  ModelPlan(const scenarios::Scenario& scenario, const std::vector<scenarios::Case>& cases,
            AgentKind kind)
      : scenario_(scenario), kind_(kind), models_(BuildModelsByCase(scenario, cases, kind)) {}
  std::unique_ptr<scenarios::Agent> MakeAgent() const override {
    return std::make_unique<scenarios::ModelAgent>(scenario_, AgentKindName(kind_), models_);
  }

 private:
  const scenarios::Scenario& scenario_;
  AgentKind kind_;
  std::shared_ptr<const scenarios::ModelsByCase> models_;
};

template <AgentKind kind>
std::unique_ptr<AgentPlan> MakeModelPlan(const scenarios::Scenario& scenario,
                                         const std::vector<scenarios::Case>& cases) {
  return std::make_unique<ModelPlan>(scenario, cases, kind);
}

// the optimal agent: nothing to prepare
class OptimalPlan final : public AgentPlan {
 public:
  explicit OptimalPlan(const scenarios::Scenario& scenario) : scenario_(scenario) {}
  std::unique_ptr<scenarios::Agent> MakeAgent() const override {
    return std::make_unique<scenarios::OptimalAgent>(scenario_);
  }

 private:
  const scenarios::Scenario& scenario_;
};

std::unique_ptr<AgentPlan> MakeOptimalPlan(const scenarios::Scenario& scenario,
                                           const std::vector<scenarios::Case>& cases) {
  static_cast<void>(cases);
  return std::make_unique<OptimalPlan>(scenario);
}

// a process agent: its command, started by each worker's agent
class ProcessPlan final : public AgentPlan {
 public:
  ProcessPlan(const scenarios::Scenario& scenario, AgentSpec spec, ProcessAgentOptions options)
      : scenario_(scenario), spec_(std::move(spec)), options_(options) {}
  std::unique_ptr<scenarios::Agent> MakeAgent() const override {
    return std::make_unique<ProcessAgent>(scenario_, spec_.name, spec_.command, options_);
  }

 private:
  const scenarios::Scenario& scenario_;
  AgentSpec spec_;
  ProcessAgentOptions options_;
};

constexpr char kExec[] = "=exec:";

// letters, digits, '_' and '-', not empty
bool IsAgentName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

std::string BuiltinNames() {
  std::string names;
  for (const BuiltinAgent& a : BuiltinAgents())
    names += (names.empty() ? "" : ", ") + std::string(a.name);
  return names;
}

}  // namespace

const std::vector<BuiltinAgent>& BuiltinAgents() {
  // the registry: one line per built-in agent
  static const std::vector<BuiltinAgent> agents = {
      {"ecaif", "EC-AIF", "environment-centric active inference, the paper's Algorithm 1",
       &MakeModelPlan<AgentKind::kEcaif>},
      {"aif", "AIF", "the agent-centric baseline on agent.baseline_schedule",
       &MakeModelPlan<AgentKind::kBaseline>},
      {"aif_every_robot", "AIF (every robot)",
       "the agent-centric baseline, every robot acting each timestep",
       &MakeModelPlan<AgentKind::kBaselineEveryRobot>},
      {"optimal", "optimal", "the shortest plan over the rules from the true state",
       &MakeOptimalPlan},
  };
  return agents;
}

const BuiltinAgent* FindBuiltinAgent(const std::string& name) {
  for (const BuiltinAgent& a : BuiltinAgents()) {
    if (name == a.name) return &a;
  }
  return nullptr;
}

std::string AgentTitle(const std::string& name) {
  const BuiltinAgent* builtin = FindBuiltinAgent(name);
  return builtin != nullptr ? builtin->title : name;
}

AgentSpec ParseAgentSpec(const std::string& text) {
  const std::size_t exec = text.find(kExec);
  if (exec == std::string::npos) {
    if (FindBuiltinAgent(text) == nullptr) {
      throw std::invalid_argument("expected an agent name (" + BuiltinNames() +
                                  ") or NAME=exec:COMMAND, found '" + text + "'");
    }
    return {text, ""};
  }
  AgentSpec spec{text.substr(0, exec), text.substr(exec + sizeof(kExec) - 1)};
  if (!IsAgentName(spec.name)) {
    throw std::invalid_argument(
        "expected NAME=exec:COMMAND with a NAME of letters, digits, '_' "
        "and '-', found '" +
        spec.name + "'");
  }
  if (FindBuiltinAgent(spec.name) != nullptr || spec.name == "both" || spec.name == "all") {
    throw std::invalid_argument(
        "expected a NAME of NAME=exec:COMMAND that is not a built-in "
        "agent's (" +
        BuiltinNames() + ", both, all), found '" + spec.name + "'");
  }
  if (spec.command.find_first_not_of(" \t") == std::string::npos) {
    throw std::invalid_argument("expected a COMMAND after " + spec.name + "=exec:, found none");
  }
  return spec;
}

std::string AgentSpecText(const AgentSpec& spec) {
  return spec.is_process() ? spec.name + kExec + spec.command : spec.name;
}

std::vector<AgentSpec> ParseAgentList(const std::string& text) {
  std::vector<AgentSpec> agents;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::size_t exec = text.find(kExec, begin);
    // a process agent's command takes the rest of the value
    const std::size_t end = exec < comma ? text.size() : comma;
    const std::string item = text.substr(begin, end - begin);
    if (item.empty()) {
      throw std::invalid_argument("expected agents separated by commas, found an empty one in '" +
                                  text + "'");
    }
    if (item == "both") {
      agents.push_back({"ecaif", ""});
      agents.push_back({"aif", ""});
    } else if (item == "all") {
      for (const BuiltinAgent& a : BuiltinAgents()) agents.push_back({a.name, ""});
    } else {
      agents.push_back(ParseAgentSpec(item));
    }
    begin = end + 1;
  }
  return agents;
}

std::vector<AgentSpec> CanonicalAgentOrder(const std::vector<AgentSpec>& agents) {
  if (agents.empty()) throw std::invalid_argument("expected at least one agent, found none");
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (!agents[i].is_process()) ParseAgentSpec(agents[i].name);  // throws unless a built-in
    for (std::size_t j = 0; j < i; ++j) {
      if (agents[i].name == agents[j].name) {
        throw std::invalid_argument(agents[i].name + " is given twice");
      }
    }
  }
  std::vector<AgentSpec> ordered;
  for (const BuiltinAgent& a : BuiltinAgents()) {
    for (const AgentSpec& spec : agents) {
      if (!spec.is_process() && spec.name == a.name) ordered.push_back(spec);
    }
  }
  for (const AgentSpec& spec : agents) {
    if (spec.is_process()) ordered.push_back(spec);
  }
  return ordered;
}

std::unique_ptr<AgentPlan> MakeAgentPlan(const AgentSpec& spec, const scenarios::Scenario& scenario,
                                         const std::vector<scenarios::Case>& cases,
                                         const ProcessAgentOptions& process_options) {
  if (spec.is_process()) return std::make_unique<ProcessPlan>(scenario, spec, process_options);
  const BuiltinAgent* builtin = FindBuiltinAgent(spec.name);
  if (builtin == nullptr) {
    throw std::invalid_argument("expected an agent name (" + BuiltinNames() + "), found '" +
                                spec.name + "'");
  }
  return builtin->make_plan(scenario, cases);
}

}  // namespace ecaif::agents
