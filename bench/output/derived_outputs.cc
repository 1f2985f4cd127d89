// The tables and figures of a run folder (derived_outputs.h), written from the groups of
// episode_groups.h.

#include "bench/output/derived_outputs.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "agents/registry.h"
#include "bench/output/csv.h"
#include "bench/output/csv_schema.h"
#include "bench/output/episode_groups.h"
#include "bench/output/figures.h"
#include "bench/output/output_files.h"
#include "bench/output/statistics.h"
#include "scenarios/model_builder.h"

namespace ecaif::bench {
namespace {

using derived::Group;
using derived::TraceRows;
using scenarios::Scenario;

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// the row of summary.csv of group `g`, whose first columns are `names` (condition, case, agent
// and, with trials, trial), with its line break
std::string SummaryRow(const Group& g, const std::string& names) {
  const Proportion p = WilsonInterval(g.successes, g.runs);
  const double mean_timesteps =
      g.completed > 0 ? static_cast<double>(g.timesteps) / g.completed : 0.0;
  const std::string mean_moves =
      g.successful_runs > 0
          ? CsvNumber(static_cast<double>(g.successful_moves) / g.successful_runs, 6)
          : "";
  const std::string moves_over_optimal =
      g.paired_optimal_moves > 0
          ? CsvNumber(static_cast<double>(g.paired_moves) / g.paired_optimal_moves, 6)
          : "";
  std::string row = names + "," + std::to_string(g.runs) + "," + std::to_string(g.successes) + "," +
                    CsvNumber(p.rate, 6) + "," + CsvNumber(p.low, 6) + "," + CsvNumber(p.high, 6) +
                    "," + CsvNumber(mean_timesteps, 6) + "," +
                    CsvNumber(Median(g.latencies_us), 6) + "," + mean_moves + "," +
                    moves_over_optimal;
  for (std::size_t k = 1; k < g.causes.size(); ++k) row += "," + std::to_string(g.causes[k]);
  row += "\n";
  return row;
}

void WriteTables(const Scenario& s, const std::vector<Group>& groups,
                 const std::filesystem::path& dir) {
  // with trials, a trial column after the agent
  const bool trials =
      std::any_of(groups.begin(), groups.end(), [](const Group& g) { return !g.trial.empty(); });
  std::string placements = WithTrialColumn(kPlacementsCsvHeader, "agent", trials) + "\n";
  std::string summary = WithTrialColumn(kSummaryCsvHeader, "agent", trials) + "\n";
  for (const Group& g : groups) {
    const std::string& agent = g.agent;
    const std::string names = CsvField(g.condition) + "," + CsvField(g.case_name) + "," + agent +
                              (trials ? "," + g.trial : std::string());
    for (std::size_t w = 0; w < g.placements.size(); ++w) {
      placements += names + "," + scenarios::PointLabel(s.grid, static_cast<int>(w)) + "," +
                    std::to_string(g.placements[w]) + "\n";
    }
    summary += SummaryRow(g, names);
  }
  WriteFileAtomically(dir / "placements.csv", placements);
  WriteFileAtomically(dir / "summary.csv", summary);
}

// how figures name the conditions: not at all without a sweep (one condition, "default"),
// else the n-th condition to appear as c<n> in file names and [condition] in titles
class FigureNames {
 public:
  explicit FigureNames(const std::vector<Group>& groups) {
    for (const Group& g : groups) {
      if (std::find(conditions_.begin(), conditions_.end(), g.figure_condition) ==
          conditions_.end()) {
        conditions_.push_back(g.figure_condition);
      }
    }
    named_ = conditions_.size() > 1 || (conditions_.size() == 1 && conditions_[0] != "default");
  }

  const std::vector<std::string>& conditions() const { return conditions_; }

  std::string FilePrefix(const std::string& condition) const {
    const auto n =
        std::find(conditions_.begin(), conditions_.end(), condition) - conditions_.begin();
    return named_ ? "c" + std::to_string(n + 1) + "_" : std::string();
  }

  std::string TitlePrefix(const std::string& condition) const {
    return named_ ? "[" + condition + "] " : std::string();
  }

  std::string SuccessFile(std::size_t k) const {
    return named_ ? "success_c" + std::to_string(k + 1) + ".png" : "success.png";
  }

 private:
  std::vector<std::string> conditions_;  // in order of appearance
  bool named_ = false;
};

// the heatmap and the action trace of group `g`
void WriteGroupFigures(const Scenario& s, const Group& g, const TraceRows& trace_rows,
                       const FigureNames& names, const std::filesystem::path& figures) {
  const std::string stem = names.FilePrefix(g.figure_condition) + g.case_name + "_" + g.agent;
  const std::string name =
      names.TitlePrefix(g.figure_condition) + g.case_name + " " + agents::AgentTitle(g.agent);
  const std::string runs_text = std::to_string(g.completed) + (g.completed == 1 ? " run" : " runs");
  HeatmapFigure heatmap;
  heatmap.title = name + ": object placements, " + runs_text;
  heatmap.grid = s.grid;
  heatmap.counts = g.placements;
  for (int target : scenarios::FinalTargets(*g.scenario_case)) {
    if (target != scenarios::kNoTarget) heatmap.targets.push_back(target);
  }
  WriteHeatmap(heatmap, figures / ("heatmap_" + stem + ".png"));
  ActionTraceFigure trace;
  trace.title = name + ": sent action per timestep, " + runs_text;
  trace.actions = trace_rows.labels;
  trace.counts = g.trace;
  trace.runs = g.completed;
  WriteActionTrace(trace, figures / ("trace_" + stem + ".png"));
}

// one success chart per condition
void WriteSuccessCharts(const std::vector<Group>& groups, const FigureNames& names,
                        const std::filesystem::path& figures) {
  for (std::size_t k = 0; k < names.conditions().size(); ++k) {
    const std::string& condition = names.conditions()[k];
    int most_runs = 0;
    std::vector<RateBar> bars;
    for (const Group& g : groups) {
      if (g.figure_condition != condition) continue;
      most_runs = std::max(most_runs, g.runs);
      const Proportion p = WilsonInterval(g.successes, g.runs);
      bars.push_back({g.case_name, agents::AgentTitle(g.agent), p.rate, p.low, p.high, ""});
    }
    WriteSuccessChart(names.TitlePrefix(condition) + "Success rate per case, " +
                          std::to_string(most_runs) + " seeds",
                      bars, figures / names.SuccessFile(k));
  }
}

// one chart of the episodes' outcomes (success or failure cause): a bar per case x condition x
// agent, grouped by case
void WriteOutcomeCharts(const std::vector<Group>& groups, const FigureNames& names,
                        const std::filesystem::path& figures) {
  std::vector<std::string> outcomes;
  for (scenarios::FailureCause cause : scenarios::kAllFailureCauses) {
    outcomes.push_back(
        cause == scenarios::FailureCause::kNone ? "success" : scenarios::FailureCauseName(cause));
  }
  std::vector<std::string> cases;
  for (const Group& g : groups) {
    if (std::find(cases.begin(), cases.end(), g.case_name) == cases.end()) {
      cases.push_back(g.case_name);
    }
  }
  std::vector<OutcomeBar> bars;
  for (const std::string& case_name : cases) {
    for (const std::string& condition : names.conditions()) {
      for (const Group& g : groups) {
        if (g.case_name != case_name || g.figure_condition != condition) continue;
        const std::string prefix = names.FilePrefix(condition);
        bars.push_back({case_name,
                        (prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1) + "\n") +
                            agents::AgentTitle(g.agent),
                        g.causes});
      }
    }
  }
  WriteOutcomeChart("Episode outcomes per case: success or the cause of failure", outcomes, bars,
                    figures / "outcomes.png");
}

// the learning curves of a run of several trials: one figure per condition (learning.png, or
// learning_c<k>.png for the k-th of several), a panel per case, a line per agent; nothing
// without trials
void WriteLearningCurveCharts(const std::vector<Group>& groups,
                              const std::filesystem::path& figures) {
  std::vector<std::string> conditions;
  for (const Group& g : groups) {
    if (g.trial.empty()) return;
    if (std::find(conditions.begin(), conditions.end(), g.condition) == conditions.end()) {
      conditions.push_back(g.condition);
    }
  }
  const bool named =
      conditions.size() > 1 || (conditions.size() == 1 && conditions[0] != "default");
  for (std::size_t k = 0; k < conditions.size(); ++k) {
    std::vector<LearningPoint> points;
    int most_runs = 0;
    for (const Group& g : groups) {
      if (g.condition != conditions[k]) continue;
      LearningPoint p;
      p.panel = g.case_name;
      p.series = agents::AgentTitle(g.agent);
      p.trial = g.trial_number;
      const Proportion rate = WilsonInterval(g.successes, g.runs);
      p.rate = rate.rate;
      p.low = rate.low;
      p.high = rate.high;
      p.episodes = static_cast<int>(g.episode_moves.size());
      most_runs = std::max(most_runs, g.runs);
      if (p.episodes > 0) {
        // the mean and its normal 95% interval
        double sum = 0.0, squares = 0.0;
        for (long m : g.episode_moves) sum += static_cast<double>(m);
        p.moves = sum / p.episodes;
        for (long m : g.episode_moves) {
          squares += (static_cast<double>(m) - p.moves) * (static_cast<double>(m) - p.moves);
        }
        const double half =
            p.episodes > 1 ? 1.96 * std::sqrt(squares / (p.episodes - 1) / p.episodes) : 0.0;
        p.moves_low = std::max(0.0, p.moves - half);
        p.moves_high = p.moves + half;
      }
      points.push_back(p);
    }
    WriteLearningCurves(
        (named ? "[" + conditions[k] + "] " : std::string()) +
            "Learning curves: success and moves per trial, " + std::to_string(most_runs) + " seeds",
        points,
        figures /
            (named ? "learning_c" + std::to_string(k + 1) + ".png" : std::string("learning.png")));
  }
}

}  // namespace

void WriteDerivedOutputs(const Scenario& s, const CsvTable& episodes, const CsvTable& decisions,
                         const std::filesystem::path& dir) {
  const TraceRows trace_rows = derived::MakeTraceRows(s);
  const std::vector<Group> groups = derived::ReadGroups(s, trace_rows, episodes, decisions);
  WriteTables(s, groups, dir);
  const FigureNames names(groups);
  const std::filesystem::path figures = dir / "figures";
  std::filesystem::create_directories(figures);
  for (const Group& g : groups) WriteGroupFigures(s, g, trace_rows, names, figures);
  WriteSuccessCharts(groups, names, figures);
  WriteOutcomeCharts(groups, names, figures);
  WriteLearningCurveCharts(groups, figures);
}

}  // namespace ecaif::bench
