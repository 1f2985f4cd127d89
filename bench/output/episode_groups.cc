// A run's episodes grouped (episode_groups.h): episodes.csv read into one group per condition x
// case x agent (x trial), decisions.csv into the groups' latencies and action traces.

#include "bench/output/episode_groups.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "scenarios/episode_runner.h"
#include "scenarios/world.h"

namespace ecaif::bench::derived {
namespace {

using scenarios::Scenario;

// condition (and trial), case and agent of a group
using GroupKey = std::tuple<std::string, std::string, std::string>;
// condition (and trial), case, agent and seed of one episode
using EpisodeId = std::tuple<std::string, std::string, std::string, std::string>;

// The columns that name an episode in episodes.csv or decisions.csv, found once per table:
// case, agent and seed, and the condition and trial, each optional (run folders written
// before conditions existed have no condition column: one condition, "default"; runs of one
// trial have no trial column: trial "").
class EpisodeColumns {
 public:
  explicit EpisodeColumns(const CsvTable& table)
      : condition_(table.OptionalColumn("condition")),
        trial_(table.OptionalColumn("trial")),
        case_(table.Column("case")),
        agent_(table.Column("agent")),
        seed_(table.Column("seed")) {}

  // The row's condition ("default" without the column) and trial ("" without the column).
  std::string condition(const std::vector<std::string>& row) const {
    return condition_ ? row[*condition_] : "default";
  }
  std::string trial(const std::vector<std::string>& row) const {
    return trial_ ? row[*trial_] : std::string();
  }
  // The trial column, if the table has one.
  std::optional<std::size_t> trial_column() const { return trial_; }
  const std::string& case_name(const std::vector<std::string>& row) const { return row[case_]; }
  const std::string& agent(const std::vector<std::string>& row) const { return row[agent_]; }

  // The key of the row's condition and trial (the condition alone without trials).
  std::string ConditionKey(const std::vector<std::string>& row) const {
    return trial_ ? condition(row) + '\x1f' + trial(row) : condition(row);
  }
  // The key of the row's group, and the id of its episode.
  GroupKey Group(const std::vector<std::string>& row) const {
    return {ConditionKey(row), row[case_], row[agent_]};
  }
  EpisodeId Episode(const std::vector<std::string>& row) const {
    return {ConditionKey(row), row[case_], row[agent_], row[seed_]};
  }

 private:
  std::optional<std::size_t> condition_;
  std::optional<std::size_t> trial_;
  std::size_t case_;
  std::size_t agent_;
  std::size_t seed_;
};

// the index of a cause in kAllFailureCauses
std::size_t CauseIndex(scenarios::FailureCause cause) {
  return static_cast<std::size_t>(std::find(std::begin(scenarios::kAllFailureCauses),
                                            std::end(scenarios::kAllFailureCauses), cause) -
                                  std::begin(scenarios::kAllFailureCauses));
}

// the cause of an episode row: its failure_cause (column `cause_column`, unless absent: a
// table written before the column), else error for a failed row, none for a success and
// timeout otherwise
std::size_t CauseOfRow(const std::vector<std::string>& row, std::optional<std::size_t> cause_column,
                       bool failed, bool success, const std::string& where) {
  if (cause_column) {
    for (scenarios::FailureCause cause : scenarios::kAllFailureCauses) {
      if (row[*cause_column] == scenarios::FailureCauseName(cause)) return CauseIndex(cause);
    }
    throw CsvError(where +
                   ": expected a failure_cause (none, object_lost, "
                   "false_success, grasp_failed_repeatedly, timeout, error, agent_error), found '" +
                   row[*cause_column] + "'");
  }
  return CauseIndex(failed    ? scenarios::FailureCause::kError
                    : success ? scenarios::FailureCause::kNone
                              : scenarios::FailureCause::kTimeout);
}

// a completed episode: its group, length and success
struct CompletedRun {
  std::size_t group = 0;
  int timesteps = 0;
  bool success = false;
};

// every group in order of first appearance, and the completed episodes
struct Groups {
  std::vector<Group> list;
  std::map<GroupKey, std::size_t> index_of;
  std::map<EpisodeId, CompletedRun> completed;
};

// the sent actions' trace rows of every episode, by timestep
using SentActions = std::map<EpisodeId, std::map<int, std::vector<int>>>;
// the group of a new condition x case x agent
Group NewGroup(const Scenario& s, const TraceRows& trace_rows, std::string condition,
               std::string trial, const std::string& case_name, const std::string& agent,
               const std::string& where) {
  Group g;
  g.condition = std::move(condition);
  g.trial = std::move(trial);
  g.figure_condition = g.trial.empty()            ? g.condition
                       : g.condition == "default" ? "trial " + g.trial
                                                  : g.condition + " trial " + g.trial;
  g.case_name = case_name;
  if (agent.empty()) throw CsvError(where + ": expected an agent name, found none");
  g.agent = agent;
  for (const scenarios::Case& c : s.cases) {
    if (c.name == case_name) g.scenario_case = &c;
  }
  if (g.scenario_case == nullptr) {
    throw CsvError(where + ": expected a case of scenario " + s.name + ", found '" + case_name +
                   "'");
  }
  g.placements.assign(s.grid.points.size(), 0);
  g.trace.assign(static_cast<std::size_t>(g.scenario_case->T),
                 std::vector<int>(trace_rows.labels.size(), 0));
  return g;
}

// counts every point of each object's route ("P7 -> Int -> P5") once per occurrence
// (consecutive repeats are not in a route)
void CountRoute(const Scenario& s, const std::string& route, const std::string& where, Group& g) {
  std::vector<std::vector<int>> routes;
  try {
    routes = scenarios::ParseRoutesText(s, route);
  } catch (const std::invalid_argument& e) {
    throw CsvError(where + ": object_route: " + e.what());
  }
  for (const std::vector<int>& points : routes) {
    for (int point : points) ++g.placements[static_cast<std::size_t>(point)];
  }
}

// episodes.csv: one group per condition x case x agent, runs, successes and placements
Groups ReadEpisodes(const Scenario& s, const TraceRows& trace_rows, const CsvTable& episodes) {
  const EpisodeColumns columns(episodes);
  const std::size_t success_column = episodes.Column("success");
  const std::size_t timesteps_column = episodes.Column("timesteps");
  const std::size_t route_column = episodes.Column("object_route");
  const std::size_t failed_column = episodes.Column("failed");
  const std::optional<std::size_t> cause_column = episodes.OptionalColumn("failure_cause");
  Groups groups;
  for (std::size_t i = 0; i < episodes.rows.size(); ++i) {
    const std::vector<std::string>& row = episodes.rows[i];
    const std::string where = episodes.Place(i);
    const GroupKey key = columns.Group(row);
    auto found = groups.index_of.find(key);
    if (found == groups.index_of.end()) {
      groups.list.push_back(NewGroup(s, trace_rows, columns.condition(row), columns.trial(row),
                                     columns.case_name(row), columns.agent(row), where));
      if (const std::optional<std::size_t> trial_column = columns.trial_column()) {
        groups.list.back().trial_number =
            static_cast<int>(episodes.Integer(i, *trial_column, 1, INT32_MAX));
      }
      found = groups.index_of.emplace(key, groups.list.size() - 1).first;
    }
    Group& g = groups.list[found->second];
    ++g.runs;
    const bool failed = episodes.Flag(i, failed_column);
    const bool succeeded = episodes.Flag(i, success_column);
    ++g.causes[CauseOfRow(row, cause_column, failed, succeeded, where)];
    if (failed) continue;
    g.successes += succeeded ? 1 : 0;
    const long long timesteps = episodes.Integer(i, timesteps_column, 0, g.scenario_case->T);
    ++g.completed;
    g.timesteps += timesteps;
    groups.completed[columns.Episode(row)] = {found->second, static_cast<int>(timesteps),
                                              succeeded};
    CountRoute(s, row[route_column], where, g);
  }
  return groups;
}

// decisions.csv: the latencies per group, and the trace row of the sent action per episode and
// timestep
SentActions ReadDecisions(const TraceRows& trace_rows, const CsvTable& decisions, Groups& groups) {
  const EpisodeColumns columns(decisions);
  const std::size_t timestep_column = decisions.Column("timestep");
  const std::size_t action_column = decisions.Column("action");
  const std::size_t sent_column = decisions.Column("sent");
  const std::size_t latency_column = decisions.Column("latency_us");
  SentActions sent;
  for (std::size_t i = 0; i < decisions.rows.size(); ++i) {
    const std::vector<std::string>& row = decisions.rows[i];
    const std::string where = decisions.Place(i);
    const auto found = groups.index_of.find(columns.Group(row));
    if (found == groups.index_of.end()) {
      throw CsvError(where + ": expected a condition, case and agent of episodes.csv, " + "found " +
                     columns.condition(row) + " " + columns.case_name(row) + " " +
                     columns.agent(row));
    }
    groups.list[found->second].latencies_us.push_back(decisions.Real(i, latency_column));
    if (!decisions.Flag(i, sent_column)) continue;
    const auto action = trace_rows.row_of.find(row[action_column]);
    if (action == trace_rows.row_of.end()) {
      throw CsvError(where + ": expected a sent Move action of the scenario, found '" +
                     row[action_column] + "'");
    }
    const long long timestep = decisions.Integer(i, timestep_column, 0, INT32_MAX);
    sent[columns.Episode(row)][static_cast<int>(timestep)].push_back(action->second);
  }
  return sent;
}

// adds every timestep of every completed episode to its group's trace (each sent action's
// row, or "no motion"), and the moves of each successful episode to its group's counts and,
// where the optimal agent succeeded on the same condition, case and seed, to the pair sums
void CountTraces(const TraceRows& trace_rows, const SentActions& sent, Groups& groups) {
  const auto moves_of = [&](const EpisodeId& key) {
    long moves = 0;
    const auto actions = sent.find(key);
    if (actions == sent.end()) return moves;
    for (const auto& [t, rows] : actions->second) moves += static_cast<long>(rows.size());
    return moves;
  };
  const std::string optimal = "optimal";
  for (const auto& [key, run] : groups.completed) {
    Group& g = groups.list[run.group];
    const auto actions = sent.find(key);
    for (int t = 0; t < run.timesteps; ++t) {
      std::vector<int> rows;
      if (actions != sent.end()) {
        const auto a = actions->second.find(t);
        if (a != actions->second.end()) rows = a->second;
      }
      if (rows.empty()) rows.push_back(trace_rows.no_motion);
      for (int row : rows) ++g.trace[static_cast<std::size_t>(t)][static_cast<std::size_t>(row)];
    }
    const long moves = moves_of(key);
    g.episode_moves.push_back(moves);
    if (!run.success) continue;
    ++g.successful_runs;
    g.successful_moves += moves;
    const auto& [condition, case_name, agent, seed] = key;
    const auto reference = groups.completed.find({condition, case_name, optimal, seed});
    if (reference == groups.completed.end() || !reference->second.success) continue;
    g.paired_moves += moves;
    g.paired_optimal_moves += moves_of(reference->first);
  }
}

}  // namespace

TraceRows MakeTraceRows(const Scenario& s) {
  TraceRows rows;
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    for (const int w : s.robots[r].reach) {
      const std::string label = scenarios::ActionName(s, {static_cast<int>(r), w});
      rows.row_of[label] = static_cast<int>(rows.labels.size());
      rows.labels.push_back(label);
    }
  }
  rows.no_motion = static_cast<int>(rows.labels.size());
  rows.labels.push_back("no motion");
  return rows;
}

std::vector<Group> ReadGroups(const Scenario& s, const TraceRows& trace_rows,
                              const CsvTable& episodes, const CsvTable& decisions) {
  Groups groups = ReadEpisodes(s, trace_rows, episodes);
  CountTraces(trace_rows, ReadDecisions(trace_rows, decisions, groups), groups);
  return std::move(groups.list);
}

}  // namespace ecaif::bench::derived
