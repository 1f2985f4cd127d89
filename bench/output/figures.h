#pragma once

// PNG figures of a run, drawn with cairo: object-placement heatmaps over the grid (the paper's
// Fig. 6 and 8), action traces (Fig. 5 and 7) and a success-rate chart with intervals.
// Every writer draws to memory and writes the file atomically; it throws std::runtime_error
// naming the file when it cannot be written. The heatmaps, confusion matrices and traces are
// drawn in figures.cc, the charts in charts.cc, both with the pieces of figure_canvas.h.

#include <filesystem>
#include <string>
#include <vector>

#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {

// A heatmap over a scenario's grid: counts[i] for grid point i (as many as the grid's points),
// each cell labelled as output names the point (scenarios::PointLabel) and drawn at its column
// and row: rows are the distinct y values (largest y on top), and within a row the points are
// ordered by x, so uneven spacing, and rows offset against each other, keep the grid's columns.
struct HeatmapFigure {
  std::string title;
  scenarios::Grid grid;
  std::vector<int> counts;
  // Indices of the cells to outline as targets (empty: none).
  std::vector<int> targets;
};

// Writes a heatmap PNG (about 560 x 360 px).
void WriteHeatmap(const HeatmapFigure& figure, const std::filesystem::path& path);

// A confusion matrix as a heatmap: counts[i][j], rows the true value i (row_labels), columns the
// observed one j (column_labels); each cell is shaded by its share of its row (white 0, dark red
// 1) and labelled with its count (blank for 0), and each row ends with its total.
struct ConfusionFigure {
  std::string title;
  std::vector<std::string> row_labels;
  std::vector<std::string> column_labels;
  std::vector<std::vector<long long>> counts;
  // The axis titles, e.g. "true point" and "observed point".
  std::string row_title;
  std::string column_title;
};

// Writes a confusion-matrix PNG (28 px per cell plus margins). Throws std::invalid_argument when
// counts is not row_labels.size() rows of column_labels.size() entries.
void WriteConfusionMatrix(const ConfusionFigure& figure, const std::filesystem::path& path);

// An action trace: for every timestep, how many runs chose each action. counts[t][a] over
// actions[a] (the labels, in action order, e.g. "Move(UR5e,P7)"), runs in total.
struct ActionTraceFigure {
  std::string title;
  std::vector<std::string> actions;
  std::vector<std::vector<int>> counts;
  int runs = 0;
};

// Writes an action-trace PNG: timesteps across, actions down, a disc per (t, action) whose
// area is the share of runs, so one seed shows the trace itself.
void WriteActionTrace(const ActionTraceFigure& figure, const std::filesystem::path& path);

// One bar of the success-rate chart.
struct RateBar {
  std::string group;   // e.g. the case, "S1b"
  std::string series;  // e.g. the agent, "EC-AIF"
  double rate = 0.0;   // in [0, 1]
  double low = 0.0;    // interval, in [0, 1]
  double high = 0.0;
  // The panel the group belongs to, e.g. the scenario of a suite, "paper"; empty (the default)
  // for a chart without panels.
  std::string panel;
};

// Writes a grouped bar chart of success rates with interval whiskers; series are coloured in
// the order they first appear. Groups are told apart by panel and name, in order of first
// appearance; when some bar names a panel, consecutive groups of one panel stand together under
// the panel's name, with a gap and a separator line between panels (a chart without panels is
// drawn as before panels existed).
void WriteSuccessChart(const std::string& title, const std::vector<RateBar>& bars,
                       const std::filesystem::path& path);

// One bar of the episode-outcome chart: how many episodes of a group ended with each outcome.
struct OutcomeBar {
  std::string group;  // e.g. the case, "S1b"
  // under the bar, one line per '\n'-separated part, e.g. "EC-AIF" or "c2\nEC-AIF" (a
  // sweep's condition, then the agent)
  std::string label;
  std::vector<int> counts;  // one per outcome name of the chart, in its order
};

// Writes a chart of stacked bars, one per OutcomeBar, each the share of its episodes per
// outcome (`outcomes` names them, in stacking order from the bottom, e.g. "success",
// "object_lost", ...; every bar has one count per name), bars grouped by OutcomeBar::group, each
// labelled below with its episode count and, for every outcome after the first with a nonzero
// count, a swatch of that outcome's colour and the count. Throws std::invalid_argument when a
// bar's counts do not match `outcomes`.
void WriteOutcomeChart(const std::string& title, const std::vector<std::string>& outcomes,
                       const std::vector<OutcomeBar>& bars, const std::filesystem::path& path);

// One point of a learning curve: how an agent did in one trial of one case (a run of several
// trials, --trials).
struct LearningPoint {
  std::string panel;   // the case, e.g. "U2" (one panel per case, in order of appearance)
  std::string series;  // the agent, e.g. "EC-AIF" (coloured in order of appearance)
  int trial = 1;       // 1-based
  // Success rate with its 95% interval, each in [0, 1].
  double rate = 0.0;
  double low = 0.0;
  double high = 0.0;
  // Mean sent moves per finished episode with its 95% interval (>= 0); episodes 0 draws no
  // point.
  double moves = 0.0;
  double moves_low = 0.0;
  double moves_high = 0.0;
  int episodes = 0;
};

// Writes the learning curves: per panel (case) a success-rate plot above a moves plot, trials
// across, one line per series with interval whiskers at each trial.
void WriteLearningCurves(const std::string& title, const std::vector<LearningPoint>& points,
                         const std::filesystem::path& path);

}  // namespace ecaif::bench
