#pragma once

// Parameter sweeps (`ecaif bench --sweep FILE`): a YAML file that lists values for scenario
// settings; every combination of them is one condition of the batch (bench/run/batch.h).
//
//   format: ecaif-sweep/1
//   parameters:                      # applied in this order; the last one varies fastest
//     agent.gamma: [4, 16]
//     agent.policy_len: [2, 4]
//     faults.observation_noise: [0, 0.05]
//
// Keys are scenario override keys (scenarios::LoadScenario) under `agent.` or `faults.`: the
// settings that may differ between conditions while the grid, robots and cases stay the same.
// Values are YAML scalars, written into the override as they appear in the file. An optional
// `agents:` list names the agents the batch runs when the command line names none (each item as
// --agent takes it: `ecaif`, `both`, `mine=exec:python3 my_agent.py`).

#include <stdexcept>
#include <string>
#include <vector>

#include "agents/registry.h"

namespace ecaif::bench {

// The value of the `format` key every sweep file must carry.
inline constexpr char kSweepFormat[] = "ecaif-sweep/1";

// A sweep file that cannot be read or does not follow the format; what() is
// "FILE:LINE:COLUMN: what was expected, found what" (1-based).
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One combination of a sweep's values.
struct SweepCombination {
  // "KEY=VALUE" per parameter, in file order.
  std::vector<std::string> overrides;
  // For each override, where its value stands in the file ("FILE:LINE:COLUMN"), for messages.
  std::vector<std::string> locations;
};

// Reads the sweep at `path` and returns its combinations in canonical order (the first
// parameter's values outermost, the last one's innermost), at least one. Throws SweepError for
// an unreadable file, YAML syntax, a missing or wrong format, a missing or empty `parameters`
// mapping, an unknown top-level key, a key outside agent./faults. or given twice, a value list
// that is empty, not a sequence of scalars, or repeats a value, and more than 10000
// combinations.
std::vector<SweepCombination> LoadSweep(const std::string& path);

// Parses a sweep from YAML `text`; `label` names it in messages. Otherwise as LoadSweep.
std::vector<SweepCombination> ParseSweep(const std::string& text, const std::string& label);

// Returns the agents of the sweep at `path` (its `agents:` list, in file order; none when it has
// none). Throws SweepError as LoadSweep does, and for an `agents:` that is not a non-empty list
// of agents (agents::ParseAgentList).
std::vector<agents::AgentSpec> LoadSweepAgents(const std::string& path);

// Parses the agents of a sweep from YAML `text`; otherwise as LoadSweepAgents.
std::vector<agents::AgentSpec> ParseSweepAgents(const std::string& text, const std::string& label);

}  // namespace ecaif::bench
