#include "bench/run/sweep.h"

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>

#include "common/file.h"
#include "scenarios/yaml_error.h"

namespace ecaif::bench {
namespace {

constexpr std::size_t kMaxCombinations = 10000;

[[noreturn]] void Fail(const std::string& label, const YAML::Mark& mark, const std::string& what) {
  scenarios::ThrowYamlError<SweepError>(label, mark, what);
}

std::string Found(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

// one parameter: its key and its values with their locations
struct Parameter {
  std::string key;
  std::vector<std::string> values;
  std::vector<std::string> locations;
};

Parameter ReadParameter(const std::string& label, const YAML::Node& key, const YAML::Node& list) {
  Parameter p;
  if (!key.IsScalar()) Fail(label, key.Mark(), "expected a parameter key, found " + Found(key));
  p.key = key.Scalar();
  const bool agent = p.key.rfind("agent.", 0) == 0 && p.key.size() > 6;
  const bool faults = p.key.rfind("faults.", 0) == 0 && p.key.size() > 7;
  if (!agent && !faults) {
    Fail(label, key.Mark(),
         "expected a key under agent. or faults. (e.g. agent.gamma), found '" + p.key + "'");
  }
  if (!list.IsSequence() || list.size() == 0) {
    Fail(label, list.Mark(), p.key + ": expected a non-empty list of values, found " + Found(list));
  }
  std::set<std::string> seen;
  for (const YAML::Node& value : list) {
    if (!value.IsScalar() || value.Scalar().empty()) {
      Fail(label, value.Mark(), p.key + ": expected a scalar value, found " + Found(value));
    }
    if (!seen.insert(value.Scalar()).second) {
      Fail(label, value.Mark(), p.key + ": value '" + value.Scalar() + "' is listed twice");
    }
    p.values.push_back(value.Scalar());
    p.locations.push_back(scenarios::YamlLocation(label, value.Mark()));
  }
  return p;
}

// the agents of an `agents:` list (each item as --agent takes it), checked
std::vector<agents::AgentSpec> ReadAgents(const std::string& label, const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(label, node.Mark(),
         "agents: expected a list of agents (ecaif, aif, NAME=exec:COMMAND, ...), found " +
             Found(node));
  }
  std::vector<agents::AgentSpec> specs;
  for (const YAML::Node& item : node) {
    if (!item.IsScalar())
      Fail(label, item.Mark(), "agents: expected an agent, found " + Found(item));
    try {
      for (agents::AgentSpec& spec : agents::ParseAgentList(item.Scalar())) {
        specs.push_back(std::move(spec));
      }
    } catch (const std::invalid_argument& e) {
      Fail(label, item.Mark(), std::string("agents: ") + e.what());
    }
  }
  return specs;
}

}  // namespace

std::vector<agents::AgentSpec> ParseSweepAgents(const std::string& text, const std::string& label) {
  ParseSweep(text, label);  // the whole file is checked
  const YAML::Node root = YAML::Load(text);
  if (!root["agents"]) return {};
  return ReadAgents(label, root["agents"]);
}

std::vector<agents::AgentSpec> LoadSweepAgents(const std::string& path) {
  const std::optional<std::string> text = common::ReadWholeFile(path);
  if (!text) throw SweepError(path + ": cannot be read (missing or not permitted)");
  return ParseSweepAgents(*text, path);
}

std::vector<SweepCombination> ParseSweep(const std::string& text, const std::string& label) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    Fail(label, e.mark, "not valid YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) {
    Fail(label, root.Mark(),
         "expected a mapping with keys format and parameters, found " + Found(root));
  }
  YAML::Node parameters_node;
  bool has_format = false;
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    if (key == "format") {
      if (!entry.second.IsScalar() || entry.second.Scalar() != kSweepFormat) {
        Fail(label, entry.second.Mark(),
             std::string("format: expected ") + kSweepFormat + ", found " + Found(entry.second));
      }
      has_format = true;
    } else if (key == "parameters") {
      parameters_node = entry.second;
    } else if (key == "agents") {
      ReadAgents(label, entry.second);
    } else {
      Fail(label, entry.first.Mark(),
           "unknown key '" + key + "', expected format, parameters or agents");
    }
  }
  if (!has_format) {
    Fail(label, root.Mark(), std::string("expected the key format: ") + kSweepFormat);
  }
  if (!parameters_node || !parameters_node.IsMap() || parameters_node.size() == 0) {
    Fail(label, parameters_node ? parameters_node.Mark() : root.Mark(),
         "parameters: expected a mapping from override key to a list of values");
  }
  std::vector<Parameter> parameters;
  std::set<std::string> keys;
  std::size_t combinations = 1;
  for (const auto& entry : parameters_node) {
    Parameter p = ReadParameter(label, entry.first, entry.second);
    if (!keys.insert(p.key).second) {
      Fail(label, entry.first.Mark(), "parameters: key '" + p.key + "' is given twice");
    }
    combinations *= p.values.size();
    if (combinations > kMaxCombinations) {
      Fail(label, entry.first.Mark(),
           "parameters: expected at most " + std::to_string(kMaxCombinations) +
               " combinations, found more");
    }
    parameters.push_back(std::move(p));
  }

  // the Cartesian product, the last parameter fastest (an odometer over the value indices)
  std::vector<SweepCombination> result;
  std::vector<std::size_t> digit(parameters.size(), 0);
  for (std::size_t n = 0; n < combinations; ++n) {
    SweepCombination c;
    for (std::size_t p = 0; p < parameters.size(); ++p) {
      c.overrides.push_back(parameters[p].key + "=" + parameters[p].values[digit[p]]);
      c.locations.push_back(parameters[p].locations[digit[p]]);
    }
    result.push_back(std::move(c));
    for (std::size_t p = parameters.size(); p-- > 0;) {
      if (++digit[p] < parameters[p].values.size()) break;
      digit[p] = 0;
    }
  }
  return result;
}

std::vector<SweepCombination> LoadSweep(const std::string& path) {
  const std::optional<std::string> text = common::ReadWholeFile(path);
  if (!text) throw SweepError(path + ": cannot be read (missing or not permitted)");
  return ParseSweep(*text, path);
}

}  // namespace ecaif::bench
