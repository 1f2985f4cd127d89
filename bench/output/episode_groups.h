#pragma once

// A run's episodes grouped, as derived_outputs.cc writes them (internal to bench/output/): one
// group per condition x case x agent (x trial) of episodes.csv, with its runs, successes,
// failure causes, placements, action trace and moves, and the latencies of decisions.csv.

#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "bench/output/csv_table.h"
#include "scenarios/agent.h"
#include "scenarios/scenario.h"

namespace ecaif::bench::derived {

// The rows of the action traces: the robots' moves in action order (Move(r, w) for w in
// reach(r)), then "no motion" for a timestep in which every controller stopped.
struct TraceRows {
  std::vector<std::string> labels;
  std::map<std::string, int> row_of;  // by action name
  int no_motion = 0;                  // the row of "no motion"
};

// Returns the trace rows of scenario `s`.
TraceRows MakeTraceRows(const scenarios::Scenario& s);

// The aggregates of one condition x case x agent (x trial, with trials).
struct Group {
  std::string condition;
  // the trial ("" without trials), and what figures call the condition: the condition, with
  // " trial K" when there are trials ("trial K" alone for the condition "default")
  std::string trial;
  int trial_number = 0;  // the trial as a number (0 without trials)
  std::string figure_condition;
  std::string case_name;
  std::string agent;
  const scenarios::Case* scenario_case = nullptr;  // in the scenario the groups were read with
  int runs = 0;
  int successes = 0;
  int completed = 0;  // episodes that did not fail
  long timesteps = 0;
  std::vector<double> latencies_us;
  std::vector<int> placements;          // per grid point
  std::vector<std::vector<int>> trace;  // [timestep][trace row]
  int successful_runs = 0;              // completed with success
  long successful_moves = 0;            // sent moves of those
  long paired_moves = 0;                // ... of those the optimal agent also solved
  long paired_optimal_moves = 0;        // the optimal agent's moves on the same seeds
  std::vector<long> episode_moves;      // sent moves of every completed episode
  // episodes per failure cause (scenarios::kAllFailureCauses order; kNone: the successes)
  std::vector<int> causes = std::vector<int>(std::size(scenarios::kAllFailureCauses), 0);
};

// Returns the groups of `episodes` (episodes.csv) in order of first appearance, with the
// latencies and sent actions of `decisions` (decisions.csv) counted in: a trace row per
// timestep of every completed episode (its sent actions, or "no motion"), and the moves of
// each successful episode, paired with the optimal agent's where it succeeded on the same
// condition, case and seed. The groups point into `s`, which must outlive them. Throws
// CsvError naming the file and line for a missing column, a case not in `s`, an empty agent
// name, an unknown point, action or failure cause, a decision of no episode's group, or a
// number that does not parse.
std::vector<Group> ReadGroups(const scenarios::Scenario& s, const TraceRows& trace_rows,
                              const CsvTable& episodes, const CsvTable& decisions);

}  // namespace ecaif::bench::derived
