#pragma once

// Every agent a batch can run, found by name (as mujoco_mpc's planners are): the built-in agents
// in one table (registry.cc: a new C++ agent is one file implementing scenarios::Agent and one
// line there), and agents from outside as processes, `NAME=exec:COMMAND` (agents/
// process_agent.h). Whatever the agent, its episodes go through the same runner, CSV files,
// figures, `ecaif check` and `ecaif compare`.

#include <memory>
#include <string>
#include <vector>

#include "agents/process_agent.h"
#include "scenarios/agent.h"
#include "scenarios/scenario.h"

namespace ecaif::agents {

// One agent of a request: a built-in by name, or a process.
struct AgentSpec {
  // The agent's name, the agent column of every CSV file: letters, digits, '_' and '-'.
  std::string name;
  // The command line of a process agent (run by /bin/sh -c); empty for a built-in.
  std::string command;

  // True for an agent from outside.
  bool is_process() const { return !command.empty(); }
  // Equal when name and command are.
  bool operator==(const AgentSpec& other) const {
    return name == other.name && command == other.command;
  }
};

// An agent prepared for one condition of a batch: what every episode shares (the models of
// each case), built once and read-only; each worker makes its own agent from it.
class AgentPlan {
 public:
  virtual ~AgentPlan() = default;
  // Returns a new agent; thread-safe (the plan is not changed).
  virtual std::unique_ptr<scenarios::Agent> MakeAgent() const = 0;
};

// One built-in agent of the registry.
struct BuiltinAgent {
  // Its name ("ecaif"), its title in figures ("EC-AIF") and one line for --help.
  const char* name;
  const char* title;
  const char* summary;
  // Prepares the agent for `scenario` (which must outlive the plan) and the cases it will run.
  std::unique_ptr<AgentPlan> (*make_plan)(const scenarios::Scenario& scenario,
                                          const std::vector<scenarios::Case>& cases);
};

// The built-in agents, in the order batches run them: ecaif, aif, aif_every_robot, optimal.
const std::vector<BuiltinAgent>& BuiltinAgents();

// Returns the built-in agent named `name`, or nullptr.
const BuiltinAgent* FindBuiltinAgent(const std::string& name);

// Returns how figures and titles name an agent: a built-in's title ("EC-AIF", "AIF", "AIF
// (every robot)", "optimal"), else its name.
std::string AgentTitle(const std::string& name);

// Parses one agent: a built-in's name, or NAME=exec:COMMAND (NAME not a built-in's, COMMAND
// not empty). Throws std::invalid_argument naming what was expected, e.g. "expected an agent
// name (ecaif, aif, aif_every_robot, optimal) or NAME=exec:COMMAND, found 'ecaf'".
AgentSpec ParseAgentSpec(const std::string& text);

// Returns the text ParseAgentSpec reads back: the name, or NAME=exec:COMMAND.
std::string AgentSpecText(const AgentSpec& spec);

// Parses an --agent value: agents separated by commas, `both` (ecaif, aif) or `all` (every
// built-in); an item NAME=exec:COMMAND takes the rest of the value, commas included, so a
// process agent comes last (or in an --agent of its own). Throws std::invalid_argument as
// ParseAgentSpec does, and for an empty item.
std::vector<AgentSpec> ParseAgentList(const std::string& text);

// Returns the agents of a request in the order batches run them: the built-ins in registry
// order, then the process agents in the order given. Throws std::invalid_argument for none, for
// a name given twice, or for a built-in name the registry does not have.
std::vector<AgentSpec> CanonicalAgentOrder(const std::vector<AgentSpec>& agents);

// Prepares `spec` for `scenario` (which must outlive the plan) and `cases`: a built-in's models,
// or a process agent's command and `process_options`. Throws std::invalid_argument for an
// unknown built-in, and what building the models throws.
std::unique_ptr<AgentPlan> MakeAgentPlan(const AgentSpec& spec, const scenarios::Scenario& scenario,
                                         const std::vector<scenarios::Case>& cases,
                                         const ProcessAgentOptions& process_options);

}  // namespace ecaif::agents
