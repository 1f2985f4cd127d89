#include "bench/output/comparison.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "bench/output/csv.h"
#include "bench/output/csv_schema.h"
#include "bench/output/output_files.h"
#include "bench/output/suite_outputs.h"

namespace ecaif::bench {

const char kCompareCsvHeader[] =
    "condition,case,agent_a,agent_b,pairs,success_a,success_b,difference,ci_low,ci_high,"
    "discordant_a_only,discordant_b_only,mcnemar_p,failed_pairs,unpaired";

namespace {

// one episode's outcome as the comparison needs it
struct Outcome {
  bool success = false;
  bool failed = false;
  std::size_t line = 0;
};

// the episodes of one condition x case: agent -> seed -> outcome
struct CaseEpisodes {
  std::string condition;
  std::string case_name;
  int trial = 0;
  std::map<std::string, std::map<std::uint64_t, Outcome>> by_agent;
};

// the error of row `row` of `episodes`, the episode of `agent` and `seed` in `group` (its trial
// named when `trials`), which is already on line `first_line`
CsvError RepeatedEpisode(const CsvTable& episodes, std::size_t row, const CaseEpisodes& group,
                         const std::string& agent, std::uint64_t seed, bool trials,
                         std::size_t first_line) {
  return CsvError(
      episodes.source + ": line " + std::to_string(row + 2) + ": the episode of " +
      group.condition + " / " + group.case_name + " / " + agent + " / seed " +
      std::to_string(seed) + (trials ? " / trial " + std::to_string(group.trial) : std::string()) +
      " is already on line " + std::to_string(first_line) + ", expected each episode once");
}

ComparisonLine Compare(const CaseEpisodes& group, const std::string& agent_a,
                       const std::string& agent_b) {
  ComparisonLine line;
  line.condition = group.condition;
  line.case_name = group.case_name;
  line.trial = group.trial;
  line.agent_a = agent_a;
  line.agent_b = agent_b;
  static const std::map<std::uint64_t, Outcome> kNone;
  const auto a_it = group.by_agent.find(agent_a);
  const auto b_it = group.by_agent.find(agent_b);
  const auto& a = a_it == group.by_agent.end() ? kNone : a_it->second;
  const auto& b = b_it == group.by_agent.end() ? kNone : b_it->second;
  for (const auto& [seed, outcome_a] : a) {
    const auto partner = b.find(seed);
    if (partner == b.end()) {
      ++line.unpaired;
      continue;
    }
    const Outcome& outcome_b = partner->second;
    if (outcome_a.failed || outcome_b.failed) {
      ++line.failed_pairs;
    } else if (outcome_a.success && outcome_b.success) {
      ++line.counts.both;
    } else if (outcome_a.success) {
      ++line.counts.a_only;
    } else if (outcome_b.success) {
      ++line.counts.b_only;
    } else {
      ++line.counts.neither;
    }
  }
  for (const auto& entry : b) line.unpaired += a.count(entry.first) == 0 ? 1 : 0;
  line.difference = NewcombePairedDifference(line.counts);
  line.mcnemar_p = McNemarExactP(line.counts.a_only, line.counts.b_only);
  return line;
}

// splits "A,B" into two different names; throws std::invalid_argument otherwise
std::pair<std::string, std::string> ParseAgents(const std::string& text) {
  const std::size_t comma = text.find(',');
  const std::string a = text.substr(0, comma);
  const std::string b = comma == std::string::npos ? "" : text.substr(comma + 1);
  if (a.empty() || b.empty() || b.find(',') != std::string::npos || a == b) {
    throw std::invalid_argument(
        "--agents: expected two different agents A,B (e.g. ecaif,aif), "
        "found '" +
        text + "'");
  }
  return {a, b};
}

}  // namespace

std::vector<ComparisonLine> CompareAgents(const CsvTable& episodes, const std::string& agent_a,
                                          const std::string& agent_b) {
  const std::optional<std::size_t> condition_column = episodes.OptionalColumn("condition");
  const std::size_t case_column = episodes.Column("case");
  const std::size_t agent_column = episodes.Column("agent");
  const std::size_t seed_column = episodes.Column("seed");
  const std::size_t success_column = episodes.Column("success");
  const std::size_t failed_column = episodes.Column("failed");
  const std::optional<std::size_t> trial_column = episodes.OptionalColumn("trial");

  // the episodes grouped by condition x case (x trial), in the order of their first rows
  std::vector<CaseEpisodes> groups;
  std::map<std::tuple<std::string, std::string, int>, std::size_t> group_of;
  std::set<std::string> agents;
  for (std::size_t r = 0; r < episodes.rows.size(); ++r) {
    const std::string condition =
        condition_column ? episodes.Name(r, *condition_column) : std::string("default");
    const std::string& case_name = episodes.Name(r, case_column);
    const std::string& agent = episodes.Name(r, agent_column);
    const std::uint64_t seed = episodes.Unsigned(r, seed_column, "a seed (an integer >= 0)");
    const Outcome outcome{episodes.Flag(r, success_column), episodes.Flag(r, failed_column), r + 2};
    agents.insert(agent);
    const int trial =
        trial_column ? static_cast<int>(episodes.Integer(r, *trial_column, 1, INT32_MAX)) : 0;
    const auto key = std::make_tuple(condition, case_name, trial);
    auto found = group_of.find(key);
    if (found == group_of.end()) {
      found = group_of.emplace(key, groups.size()).first;
      groups.push_back({condition, case_name, trial, {}});
    }
    auto& seeds = groups[found->second].by_agent[agent];
    const auto [it, inserted] = seeds.emplace(seed, outcome);
    if (!inserted) {
      throw RepeatedEpisode(episodes, r, groups[found->second], agent, seed,
                            trial_column.has_value(), it->second.line);
    }
  }
  for (const std::string& agent : {agent_a, agent_b}) {
    if (agents.count(agent) != 0) continue;
    std::string present;
    for (const std::string& name : agents) present += (present.empty() ? "" : ", ") + name;
    throw CsvError(episodes.source + ": no episode of agent '" + agent + "', expected one of " +
                   (present.empty() ? std::string("the agents (the file has no episode)")
                                    : "the agents present: " + present));
  }

  std::vector<ComparisonLine> lines;
  for (const CaseEpisodes& group : groups) {
    if (group.by_agent.count(agent_a) == 0 && group.by_agent.count(agent_b) == 0) continue;
    lines.push_back(Compare(group, agent_a, agent_b));
  }
  return lines;
}

std::string CompareCsv(const std::vector<ComparisonLine>& lines) {
  const bool trials =
      std::any_of(lines.begin(), lines.end(), [](const ComparisonLine& l) { return l.trial > 0; });
  std::string csv = WithTrialColumn(kCompareCsvHeader, "case", trials) + "\n";
  for (const ComparisonLine& l : lines) {
    const PairedDifference& d = l.difference;
    csv += CsvField(l.condition) + "," + CsvField(l.case_name) + "," +
           (trials ? std::to_string(l.trial) + "," : std::string()) + CsvField(l.agent_a) + "," +
           CsvField(l.agent_b) + "," + std::to_string(l.counts.pairs()) + "," +
           CsvNumber(d.rate_a, 6) + "," + CsvNumber(d.rate_b, 6) + "," +
           CsvNumber(d.difference, 6) + "," + CsvNumber(d.low, 6) + "," + CsvNumber(d.high, 6) +
           "," + std::to_string(l.counts.a_only) + "," + std::to_string(l.counts.b_only) + "," +
           CsvNumber(l.mcnemar_p, 6) + "," + std::to_string(l.failed_pairs) + "," +
           std::to_string(l.unpaired) + "\n";
  }
  return csv;
}

std::string FormatComparison(const std::vector<ComparisonLine>& lines) {
  std::set<std::string> conditions;
  for (const ComparisonLine& l : lines) conditions.insert(l.condition);
  const bool show_condition = conditions.size() > 1;
  std::ostringstream out;
  if (!lines.empty()) {
    out << "A = " << lines.front().agent_a << ", B = " << lines.front().agent_b
        << ", paired by seed: success rates, difference A - B in points with its 95% Newcombe "
           "interval, pairs only A / only B succeeded in, McNemar's exact p\n";
  }
  const bool trials =
      std::any_of(lines.begin(), lines.end(), [](const ComparisonLine& l) { return l.trial > 0; });
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%-8s %s%5s %7s %7s %6s  %-16s  %6s %6s %9s  %s\n", "case",
                trials ? "trial " : "", "pairs", "rate_a", "rate_b", "diff", "95% interval",
                "A only", "B only", "McNemar p", "left out");
  out << buffer;
  std::string last_condition;
  for (const ComparisonLine& l : lines) {
    if (show_condition && l.condition != last_condition) {
      out << "condition " << l.condition << ":\n";
      last_condition = l.condition;
    }
    const PairedDifference& d = l.difference;
    std::string left_out;
    if (l.failed_pairs > 0) left_out += std::to_string(l.failed_pairs) + " failed";
    if (l.unpaired > 0) {
      left_out += (left_out.empty() ? "" : ", ") + std::to_string(l.unpaired) + " unpaired";
    }
    char trial[16] = "";
    if (trials) std::snprintf(trial, sizeof trial, "%-5d ", l.trial);
    std::snprintf(buffer, sizeof buffer,
                  "%-8s %s%5lld %6.1f%% %6.1f%% %+6.1f  [%+6.1f, %+6.1f]  %6lld %6lld %9.3g  %s\n",
                  l.case_name.c_str(), trial, static_cast<long long>(l.counts.pairs()),
                  100 * d.rate_a, 100 * d.rate_b, 100 * d.difference, 100 * d.low, 100 * d.high,
                  static_cast<long long>(l.counts.a_only), static_cast<long long>(l.counts.b_only),
                  l.mcnemar_p, left_out.empty() ? "-" : left_out.c_str());
    out << buffer;
  }
  return out.str();
}

namespace {

// a suite folder: every scenario's run folder in turn, each with its compare.csv
int CompareSuite(const std::filesystem::path& folder, const std::string& agents, std::ostream& out,
                 std::ostream& err) {
  std::vector<SuiteMember> members;
  try {
    members = ReadSuiteRecord(folder).members;
  } catch (const std::exception& e) {
    err << "ecaif compare: " << e.what() << "\n";
    return 2;
  }
  for (const SuiteMember& member : members) {
    out << "scenario " << member.name << "\n";
    const int code = CompareRun((folder / member.folder).string(), agents, out, err);
    if (code != 0) return code;
  }
  return 0;
}

}  // namespace

int CompareRun(const std::string& dir, const std::string& agents, std::ostream& out,
               std::ostream& err) {
  const std::filesystem::path folder(dir);
  if (IsSuiteFolder(folder)) return CompareSuite(folder, agents, out, err);
  std::string table;
  try {
    // every input is read and checked before anything is written
    const auto [agent_a, agent_b] = ParseAgents(agents);
    if (!std::filesystem::is_directory(folder)) {
      throw std::runtime_error(dir + ": expected a run folder, found none");
    }
    const CsvTable episodes = ReadCsvFile(folder / "episodes.csv");
    const std::vector<ComparisonLine> lines = CompareAgents(episodes, agent_a, agent_b);
    table = FormatComparison(lines);
    WriteFileAtomically(folder / "compare.csv", CompareCsv(lines));
  } catch (const std::exception& e) {
    err << "ecaif compare: " << e.what() << "\n";
    return 2;
  }
  out << table << "wrote " << (folder / "compare.csv").string() << "\n";
  return 0;
}

}  // namespace ecaif::bench
