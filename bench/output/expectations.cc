#include "bench/output/expectations.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>

#include "bench/output/manifest.h"
#include "bench/output/suite_outputs.h"
#include "scenarios/model_builder.h"
#include "scenarios/yaml_error.h"

namespace ecaif::bench {
namespace {

[[noreturn]] void Fail(const std::string& source, const YAML::Mark& mark, const std::string& what) {
  scenarios::ThrowYamlError<ExpectationError>(source, mark, what);
}

// Reads a number in [0, 1] from `node`.
double Share(const std::string& source, const YAML::Node& node, const std::string& where) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value) ||
      value < 0.0 || value > 1.0) {
    Fail(source, node.Mark(),
         where + ": expected a success rate in [0, 1], found '" +
             (node.IsScalar() ? node.Scalar() : std::string("a collection")) + "'");
  }
  return value;
}

}  // namespace

namespace {

// Throws the error of an unknown key `name` of the band mapping at `where`.
[[noreturn]] void FailUnknownBandKey(const std::string& source, const YAML::Mark& mark,
                                     const std::string& where, const std::string& name) {
  Fail(source, mark, where + ": unknown key '" + name + "', expected band or from_trial");
}

// Reads the band of agent `key` of case `case_name` (at `where_case`, SCENARIO.CASE) from
// `value`: [min, max], or {band: [min, max], from_trial: K} (a Node is never reassigned:
// yaml-cpp assigns through to the node it refers to). Throws ExpectationError naming the place
// for a bad agent name, an unknown key, a from_trial that is not an integer >= 1, or a band
// that is not two shares with min <= max.
SuccessBand ReadAgentBand(const std::string& source, const YAML::Node& key, const YAML::Node& value,
                          const std::string& case_name, const std::string& where_case,
                          const std::string& scenario) {
  const std::string agent = key.as<std::string>();
  if (agent.empty() || agent.find_first_of(" ,=\"") != std::string::npos) {
    Fail(source, key.Mark(),
         where_case + ": expected an agent name (ecaif, aif or another agent's), found '" + agent +
             "'");
  }
  const std::string where = where_case + "." + agent;
  int from_trial = 1;
  if (value.IsMap()) {
    for (const auto& entry : value) {
      const std::string name = entry.first.as<std::string>();
      if (name != "band" && name != "from_trial") {
        FailUnknownBandKey(source, entry.first.Mark(), where, name);
      }
    }
    const YAML::Node from = value["from_trial"];
    if (from &&
        (!from.IsScalar() || !YAML::convert<int>::decode(from, from_trial) || from_trial < 1)) {
      Fail(source, from.Mark(), where + ".from_trial: expected an integer >= 1");
    }
    if (!value["band"]) Fail(source, value.Mark(), where + ": expected a band: [min, max]");
  }
  const YAML::Node range = value.IsMap() ? value["band"] : value;
  if (!range.IsSequence() || range.size() != 2) {
    Fail(source, range.Mark(),
         where + ": expected a band [min, max] (or {band: [min, max], from_trial: K})");
  }
  SuccessBand band{
      case_name, agent,     Share(source, range[0], where), Share(source, range[1], where),
      scenario,  from_trial};
  if (band.min > band.max) Fail(source, range.Mark(), where + ": expected min <= max");
  return band;
}

// Appends the bands of a mapping from case name to {agent: [min, max]} (`cases`) for
// `scenario` ("" in a `cases:` file); messages name the place as SCENARIO.CASE.AGENT.
void ReadCaseBands(const std::string& source, const YAML::Node& cases, const std::string& scenario,
                   std::vector<SuccessBand>& bands) {
  const std::string prefix = scenario.empty() ? "" : scenario + ".";
  if (!cases.IsMap() || cases.size() == 0) {
    Fail(source, cases.Mark(),
         (scenario.empty() ? std::string("cases") : scenario) +
             ": expected a mapping from case name to bands");
  }
  for (const auto& c : cases) {
    const std::string case_name = c.first.as<std::string>();
    const std::string where_case = prefix + case_name;
    if (!c.second.IsMap() || c.second.size() == 0)
      Fail(source, c.second.Mark(), where_case + ": expected {ecaif: [min, max], aif: [min, max]}");
    for (const auto& a : c.second) {
      bands.push_back(ReadAgentBand(source, a.first, a.second, case_name, where_case, scenario));
    }
  }
}

}  // namespace

std::vector<SuccessBand> LoadExpectations(const std::filesystem::path& path) {
  const std::string source = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(source);
  } catch (const YAML::BadFile&) {
    throw ExpectationError(source + ": cannot be read (missing or not permitted)");
  } catch (const YAML::ParserException& e) {
    Fail(source, e.mark, "not valid YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) {
    Fail(source, root.Mark(), "expected a mapping with keys format and cases (or scenarios)");
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key != "format" && key != "cases" && key != "scenarios") {
      Fail(source, entry.first.Mark(),
           "unknown key '" + key + "', expected format, cases or scenarios");
    }
  }
  if (!root["format"] || root["format"].as<std::string>("") != "ecaif-expect/1") {
    Fail(source, root["format"] ? root["format"].Mark() : root.Mark(),
         "expected format: ecaif-expect/1");
  }
  const YAML::Node cases = root["cases"];
  const YAML::Node per_scenario = root["scenarios"];
  if (cases && per_scenario) {
    Fail(source, per_scenario.Mark(),
         "expected cases (one run folder) or scenarios (a suite), found both");
  }
  std::vector<SuccessBand> bands;
  if (!per_scenario) {
    if (!cases) {
      Fail(source, root.Mark(),
           "expected cases: a mapping from case name to bands (or scenarios: one per scenario)");
    }
    ReadCaseBands(source, cases, "", bands);
    return bands;
  }
  if (!per_scenario.IsMap() || per_scenario.size() == 0) {
    Fail(source, per_scenario.Mark(),
         "scenarios: expected a mapping from scenario name to its cases' bands");
  }
  for (const auto& entry : per_scenario) {
    ReadCaseBands(source, entry.second, entry.first.as<std::string>(), bands);
  }
  return bands;
}

std::vector<CheckLine> CheckSuccessRates(const CsvTable& summary,
                                         const std::vector<SuccessBand>& bands,
                                         const std::string& condition) {
  const std::optional<std::size_t> condition_column = summary.OptionalColumn("condition");
  const std::size_t case_column = summary.Column("case");
  const std::size_t agent_column = summary.Column("agent");
  const std::size_t runs_column = summary.Column("runs");
  const std::size_t successes_column = summary.Column("successes");
  const std::optional<std::size_t> trial_column = summary.OptionalColumn("trial");
  const bool has_trial = trial_column.has_value();
  std::vector<CheckLine> lines;
  for (const SuccessBand& band : bands) {
    const std::size_t first_line = lines.size();
    CheckLine line;
    line.band = band;
    for (std::size_t r = 0; r < summary.rows.size(); ++r) {
      if (summary.rows[r][case_column] != band.case_name ||
          summary.rows[r][agent_column] != band.agent ||
          (condition_column && summary.rows[r][*condition_column] != condition))
        continue;
      if (has_trial) {
        // one line per trial the band applies to
        line.trial = static_cast<int>(summary.Integer(r, *trial_column, 1, INT32_MAX));
        if (line.trial < band.from_trial) continue;
      }
      line.runs = static_cast<int>(summary.Integer(r, runs_column, 0, INT32_MAX));
      line.successes = static_cast<int>(summary.Integer(r, successes_column, 0, INT32_MAX));
      if (line.successes > line.runs) {
        throw CsvError(summary.Place(r) + ": more successes than runs");
      }
      line.rate = WilsonInterval(line.successes, line.runs);
      // interval-aware: outside only when the whole interval misses the band
      const bool inside = line.runs > 0 && line.rate.high >= band.min && line.rate.low <= band.max;
      line.verdict = inside ? Verdict::kInside : Verdict::kOutside;
      if (has_trial) lines.push_back(line);
    }
    if (!has_trial || lines.size() == first_line) {
      if (lines.size() == first_line) line.trial = 0;
      lines.push_back(line);
    }
  }
  return lines;
}

namespace {

// the bands of scenario `name`
std::vector<SuccessBand> BandsOf(const std::vector<SuccessBand>& bands, const std::string& name) {
  std::vector<SuccessBand> of;
  for (const SuccessBand& band : bands) {
    if (band.scenario == name) of.push_back(band);
  }
  return of;
}

// the lines of one scenario's run folder `dir` against its bands: a NO BANDS line without any
void CheckScenario(const std::filesystem::path& dir, const std::string& name,
                   const std::vector<SuccessBand>& bands, const std::string& condition,
                   std::vector<CheckLine>& lines) {
  const std::vector<SuccessBand> of = BandsOf(bands, name);
  if (of.empty()) {
    CheckLine line;
    line.band.case_name = "-";
    line.band.agent = "-";
    line.band.scenario = name;
    line.verdict = Verdict::kNoBands;
    lines.push_back(line);
    return;
  }
  for (const CheckLine& line : CheckSuccessRates(ReadCsvFile(dir / "summary.csv"), of, condition)) {
    lines.push_back(line);
  }
}

// true when some band names a scenario (a per-scenario file)
bool PerScenario(const std::vector<SuccessBand>& bands) {
  return std::any_of(bands.begin(), bands.end(),
                     [](const SuccessBand& band) { return !band.scenario.empty(); });
}

}  // namespace

std::vector<CheckLine> CheckFolder(const std::filesystem::path& dir,
                                   const std::vector<SuccessBand>& bands, const std::string& source,
                                   const std::string& condition) {
  if (!IsSuiteFolder(dir)) {
    if (!PerScenario(bands))
      return CheckSuccessRates(ReadCsvFile(dir / "summary.csv"), bands, condition);
    std::vector<CheckLine> lines;
    CheckScenario(dir, ReadRunManifest(dir).scenario_name, bands, condition, lines);
    return lines;
  }
  if (!PerScenario(bands)) {
    throw ExpectationError(source +
                           ": expected scenarios: (bands per scenario) for the suite "
                           "folder " +
                           dir.string() + ", found cases: (bands of one run folder)");
  }
  const SuiteRecord suite = ReadSuiteRecord(dir);
  std::vector<CheckLine> lines;
  std::set<std::string> names;
  for (const SuiteMember& member : suite.members) {
    names.insert(member.name);
    CheckScenario(dir / member.folder, member.name, bands, condition, lines);
  }
  // entries of the file that the folder has no scenario for
  std::set<std::string> reported;
  for (const SuccessBand& band : bands) {
    if (names.count(band.scenario) > 0 || !reported.insert(band.scenario).second) continue;
    CheckLine line;
    line.band = band;
    line.band.case_name = "-";
    line.band.agent = "-";
    line.verdict = Verdict::kNoRun;
    lines.push_back(line);
  }
  return lines;
}

std::string FormatCheck(const std::vector<CheckLine>& lines) {
  std::ostringstream out;
  std::size_t scenario_width = 0;
  for (const CheckLine& line : lines) {
    scenario_width = std::max(scenario_width, line.band.scenario.size());
  }
  // the scenario column, only when some line names a scenario
  const auto scenario = [&](const std::string& name) {
    if (scenario_width == 0) return std::string();
    const std::size_t width = std::max<std::size_t>(scenario_width, 8);
    return name + std::string(width - std::min(width, name.size()) + 1, ' ');
  };
  // the trial column, only when some line is of a trial
  const bool trials =
      std::any_of(lines.begin(), lines.end(), [](const CheckLine& line) { return line.trial > 0; });
  const auto trial = [&](int k) {
    if (!trials) return std::string();
    char cell[16];
    std::snprintf(cell, sizeof cell, "%-5s ", k > 0 ? std::to_string(k).c_str() : "-");
    return std::string(cell);
  };
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%-8s %-6s %s%5s %7s  %-15s  %-13s  %s\n", "case", "agent",
                trials ? "trial " : "", "runs", "rate", "95% interval", "band", "verdict");
  out << scenario("scenario") << buffer;
  int inside = 0;
  for (const CheckLine& line : lines) {
    inside += line.verdict == Verdict::kInside;
    if (line.verdict == Verdict::kNoBands || line.verdict == Verdict::kNoRun) {
      out << scenario(line.band.scenario)
          << (line.verdict == Verdict::kNoBands
                  ? "NO BANDS: the folder has this scenario, the expectation file no entry\n"
                  : "NO RUN: the expectation file has this scenario, the folder no run\n");
      continue;
    }
    const char* verdict = line.verdict == Verdict::kInside    ? "ok"
                          : line.verdict == Verdict::kOutside ? "OUTSIDE"
                                                              : "MISSING";
    std::snprintf(buffer, sizeof buffer,
                  "%-8s %-6s %s%5d %6.1f%%  [%5.1f%%, %5.1f%%]  [%4.0f%%, %4.0f%%]  %s\n",
                  line.band.case_name.c_str(), line.band.agent.c_str(), trial(line.trial).c_str(),
                  line.runs, 100 * line.rate.rate, 100 * line.rate.low, 100 * line.rate.high,
                  100 * line.band.min, 100 * line.band.max, verdict);
    out << scenario(line.band.scenario) << buffer;
  }
  // the plain closing line of test runners: bands kept, bands left or missing
  out << "check: " << inside << " passed, " << lines.size() - static_cast<std::size_t>(inside)
      << " failed\n";
  return out.str();
}

}  // namespace ecaif::bench
