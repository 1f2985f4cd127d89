// The charts of a run and a suite (figures.h): success rates with their intervals, the
// episodes' outcomes as stacked shares, and the learning curves over trials. The figures over a
// grid or a table of counts are in figures.cc.

#include "bench/output/figures.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "bench/output/figure_canvas.h"

namespace ecaif::bench {
namespace {

// The horizontal layout of a success chart: each group's left edge and the panels' spans.
struct ChartLayout {
  std::vector<std::pair<std::string, std::string>> groups;  // (panel, group), first appearance
  std::vector<double> group_x;                              // left edge of each group, px
  std::vector<std::size_t> panel_first;                     // first group of each panel
  double end_x = 0.0;                                       // right edge of the last group
  bool panels = false;                                      // some bar names a panel
};

ChartLayout LayOutGroups(const std::vector<RateBar>& bars, double left, double group_width) {
  ChartLayout layout;
  for (const RateBar& bar : bars) {
    const std::pair<std::string, std::string> key{bar.panel, bar.group};
    if (std::find(layout.groups.begin(), layout.groups.end(), key) == layout.groups.end())
      layout.groups.push_back(key);
    layout.panels = layout.panels || !bar.panel.empty();
  }
  // a panel gap of half a group between panels
  double x = left + 12;
  for (std::size_t g = 0; g < layout.groups.size(); ++g) {
    const bool new_panel = g == 0 || layout.groups[g].first != layout.groups[g - 1].first;
    if (layout.panels && new_panel) {
      if (g > 0) x += group_width / 2;
      layout.panel_first.push_back(g);
    }
    layout.group_x.push_back(x);
    x += group_width;
  }
  layout.end_x = x;
  return layout;
}

}  // namespace

void WriteSuccessChart(const std::string& title, const std::vector<RateBar>& bars,
                       const std::filesystem::path& path) {
  std::vector<std::string> series;
  for (const RateBar& bar : bars) {
    if (std::find(series.begin(), series.end(), bar.series) == series.end())
      series.push_back(bar.series);
  }
  const double left = 60.0, top = 60.0, plot_height = 260.0, bar_width = 26.0;
  const double group_width = bar_width * static_cast<double>(series.size()) + 24.0;
  const ChartLayout layout = LayOutGroups(bars, left, group_width);
  const double groups_width =
      layout.panels
          ? layout.end_x - left - 12
          : group_width * static_cast<double>(std::max<std::size_t>(layout.groups.size(), 1));
  const int width = std::max(460, static_cast<int>(left + groups_width + 40));
  const int height = static_cast<int>(top + plot_height + 70 + (layout.panels ? 22 : 0));
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  canvas.SetColour(kInk);
  canvas.Title(title, width / 2.0, 22, 16, width - 16.0);

  PercentAxis(canvas, left, top, plot_height, width);
  Legend(canvas, series, left, 38, 110);
  for (const RateBar& bar : bars) {
    const auto g = static_cast<std::size_t>(std::find(layout.groups.begin(), layout.groups.end(),
                                                      std::make_pair(bar.panel, bar.group)) -
                                            layout.groups.begin());
    const auto s = static_cast<std::size_t>(std::find(series.begin(), series.end(), bar.series) -
                                            series.begin());
    const double x = layout.group_x[g] + bar_width * static_cast<double>(s);
    // a 0% bar keeps a 2 px stub in its series colour, so that it can still be told apart
    const double y = std::min(top + plot_height * (1.0 - bar.rate), top + plot_height - 2.0);
    canvas.SetColour(kSeries[s % kSeriesColours]);
    cairo_rectangle(cr, x + 2, y, bar_width - 4, top + plot_height - y);
    cairo_fill(cr);
    // the interval
    canvas.SetColour(kInk);
    cairo_set_line_width(cr, 1.5);
    const double cx = x + bar_width / 2;
    const double y_low = top + plot_height * (1.0 - bar.low);
    const double y_high = top + plot_height * (1.0 - bar.high);
    cairo_move_to(cr, cx, y_low);
    cairo_line_to(cr, cx, y_high);
    cairo_move_to(cr, cx - 5, y_low);
    cairo_line_to(cr, cx + 5, y_low);
    cairo_move_to(cr, cx - 5, y_high);
    cairo_line_to(cr, cx + 5, y_high);
    cairo_stroke(cr);
  }
  for (std::size_t g = 0; g < layout.groups.size(); ++g) {
    canvas.SetColour(kInk);
    canvas.Text(layout.groups[g].second,
                layout.group_x[g] + bar_width * static_cast<double>(series.size()) / 2,
                top + plot_height + 16, 12, 0.5, true);
  }
  // panels: the name under its groups, a separator line before every panel but the first
  for (std::size_t p = 0; p < layout.panel_first.size(); ++p) {
    const std::size_t first = layout.panel_first[p];
    const std::size_t end =
        p + 1 < layout.panel_first.size() ? layout.panel_first[p + 1] : layout.groups.size();
    const double x0 = layout.group_x[first];
    const double x1 = layout.group_x[end - 1] + group_width - 24.0;
    canvas.SetColour(kInk);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, x0, top + plot_height + 28);
    cairo_line_to(cr, x1, top + plot_height + 28);
    cairo_stroke(cr);
    canvas.Text(layout.groups[first].first, (x0 + x1) / 2, top + plot_height + 40, 12, 0.5);
    if (p == 0) continue;
    const double separator = x0 - group_width / 4 - 12;  // mid-gap
    canvas.SetColour(kGridLine);
    cairo_move_to(cr, separator, top);
    cairo_line_to(cr, separator, top + plot_height + 44);
    cairo_stroke(cr);
  }
  canvas.SetColour(kInk);
  canvas.Text("success rate with 95% Wilson interval", width / 2.0, height - 16, 12, 0.5);
  canvas.Save(path);
}
namespace {

// Throws std::invalid_argument unless every bar has one count per outcome.
void CheckOutcomeCounts(const std::vector<std::string>& outcomes,
                        const std::vector<OutcomeBar>& bars) {
  for (const OutcomeBar& bar : bars) {
    if (bar.counts.size() != outcomes.size()) {
      throw std::invalid_argument("WriteOutcomeChart: expected " + std::to_string(outcomes.size()) +
                                  " counts per bar, found " + std::to_string(bar.counts.size()));
    }
  }
}

// The colour of outcome k: success (k = 0) in the first series colour, then the other series
// colours, then greys.
Colour OutcomeColour(std::size_t k) {
  return k < kSeriesColours
             ? kSeries[k]
             : Colour{0.35 + 0.1 * static_cast<double>(k - kSeriesColours), 0.35, 0.35};
}

// The layout of an outcome chart, in px: the bars' left edges, the legend's rows above the
// plot, the plot's top, and the line of the group names under the bars' labels.
struct OutcomeLayout {
  static constexpr double kLeft = 60.0, kPlotHeight = 240.0, kBarWidth = 40.0, kGap = 18.0;
  static constexpr double kLegendStep = 170.0, kLegendTop = 40.0;
  std::vector<double> bar_x;  // left edge of each bar
  int width = 0;
  int height = 0;
  std::size_t per_row = 1;  // legend entries per row
  double top = 0.0;         // the plot's top
  double group_y = 0.0;     // the group names' line
};

// Lays out `bars` (grouped by OutcomeBar::group, a gap between groups) and the legend of
// `outcomes` in rows of as many entries as fit.
OutcomeLayout LayOutOutcomes(const std::vector<std::string>& outcomes,
                             const std::vector<OutcomeBar>& bars) {
  OutcomeLayout layout;
  double x_end = OutcomeLayout::kLeft + 12;
  for (std::size_t b = 0; b < bars.size(); ++b) {
    if (b > 0 && bars[b].group != bars[b - 1].group) x_end += OutcomeLayout::kGap;
    layout.bar_x.push_back(x_end);
    x_end += OutcomeLayout::kBarWidth;
  }
  layout.width = std::max(520, static_cast<int>(x_end + 30));
  layout.per_row = std::max<std::size_t>(
      1,
      static_cast<std::size_t>((layout.width - OutcomeLayout::kLeft) / OutcomeLayout::kLegendStep));
  const std::size_t legend_rows = (outcomes.size() + layout.per_row - 1) / layout.per_row;
  layout.top = OutcomeLayout::kLegendTop + 16.0 * static_cast<double>(legend_rows) + 14.0;
  // under each bar: its label's lines, its episode count, then one line per failure outcome it
  // has (a swatch of the outcome's colour and its count), so that a few failures among a
  // hundred episodes can be read off
  std::size_t label_lines = 0, count_lines = 0;
  for (const OutcomeBar& bar : bars) {
    label_lines = std::max<std::size_t>(
        label_lines,
        1 + static_cast<std::size_t>(std::count(bar.label.begin(), bar.label.end(), '\n')));
    count_lines = std::max<std::size_t>(
        count_lines, static_cast<std::size_t>(std::count_if(
                         bar.counts.begin() + 1, bar.counts.end(), [](int n) { return n > 0; })));
  }
  layout.group_y = layout.top + OutcomeLayout::kPlotHeight + 30 +
                   11.0 * static_cast<double>(label_lines + count_lines);
  layout.height = static_cast<int>(layout.group_y + 42);
  return layout;
}

// The legend: a swatch and the name of every outcome, `layout.per_row` to a row.
void OutcomeLegend(const Canvas& canvas, const std::vector<std::string>& outcomes,
                   const OutcomeLayout& layout) {
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    // integer division: the legend row of entry k
    const std::size_t legend_row = k / layout.per_row;
    const double legend_x =
        OutcomeLayout::kLeft + OutcomeLayout::kLegendStep * static_cast<double>(k % layout.per_row);
    const double legend_y = OutcomeLayout::kLegendTop + 16.0 * static_cast<double>(legend_row);
    canvas.SetColour(OutcomeColour(k));
    cairo_rectangle(canvas.cr(), legend_x, legend_y - 6, 12, 12);
    cairo_fill(canvas.cr());
    canvas.SetColour(kInk);
    canvas.Text(outcomes[k], legend_x + 16, legend_y, 11);
  }
}

// One bar at left edge `x`: its outcomes stacked from the bottom as shares of its episodes,
// then under it its label's lines, its episode count and a swatch and count per failure.
void DrawOutcomeBar(const Canvas& canvas, const OutcomeBar& bar, double x, double top) {
  cairo_t* cr = canvas.cr();
  const double plot_height = OutcomeLayout::kPlotHeight, bar_width = OutcomeLayout::kBarWidth;
  int total = 0;
  for (int count : bar.counts) total += count;
  double y = top + plot_height;
  for (std::size_t k = 0; k < bar.counts.size() && total > 0; ++k) {
    const double h = plot_height * bar.counts[k] / total;
    if (h <= 0) continue;
    canvas.SetColour(OutcomeColour(k));
    cairo_rectangle(cr, x + 2, y - h, bar_width - 4, h);
    cairo_fill(cr);
    y -= h;
  }
  canvas.SetColour(kInk);
  double line_y = top + plot_height + 12;
  for (std::size_t from = 0; from <= bar.label.size();) {
    const std::size_t end = std::min(bar.label.find('\n', from), bar.label.size());
    canvas.Text(bar.label.substr(from, end - from), x + bar_width / 2, line_y, 9, 0.5);
    line_y += 11;
    from = end + 1;
  }
  canvas.Text(std::to_string(total), x + bar_width / 2, line_y, 9, 0.5);
  for (std::size_t k = 1; k < bar.counts.size(); ++k) {
    if (bar.counts[k] <= 0) continue;
    line_y += 11;
    canvas.SetColour(OutcomeColour(k));
    cairo_rectangle(cr, x + 6, line_y - 4, 7, 7);
    cairo_fill(cr);
    canvas.SetColour(kInk);
    canvas.Text(std::to_string(bar.counts[k]), x + bar_width - 6, line_y, 9, 1.0);
  }
}

}  // namespace

void WriteOutcomeChart(const std::string& title, const std::vector<std::string>& outcomes,
                       const std::vector<OutcomeBar>& bars, const std::filesystem::path& path) {
  CheckOutcomeCounts(outcomes, bars);
  const OutcomeLayout layout = LayOutOutcomes(outcomes, bars);
  const int width = layout.width;
  Canvas canvas(width, layout.height);
  canvas.SetColour(kInk);
  canvas.Title(title, width / 2.0, 22, 16, width - 16.0);
  PercentAxis(canvas, OutcomeLayout::kLeft, layout.top, OutcomeLayout::kPlotHeight, width);
  OutcomeLegend(canvas, outcomes, layout);
  for (std::size_t b = 0; b < bars.size(); ++b) {
    DrawOutcomeBar(canvas, bars[b], layout.bar_x[b], layout.top);
  }
  // group names under their bars
  for (std::size_t b = 0; b < bars.size();) {
    std::size_t e = b;
    while (e < bars.size() && bars[e].group == bars[b].group) ++e;
    canvas.Text(bars[b].group,
                (layout.bar_x[b] + layout.bar_x[e - 1] + OutcomeLayout::kBarWidth) / 2,
                layout.group_y, 12, 0.5, true);
    b = e;
  }
  canvas.Text("share of episodes per outcome; below a bar: its episodes, its failures by cause",
              width / 2.0, layout.height - 14, 11, 0.5);
  canvas.Save(path);
}

namespace {

// What the learning curves show: the panels (cases) and series (agents) in order of
// appearance, the number of trials and the top of the moves axis (the largest upper bound of a
// point with episodes, at least 1, rounded up).
struct CurveSet {
  std::vector<std::string> panels;
  std::vector<std::string> series;
  int trials = 1;
  double moves_top = 1.0;
};

CurveSet CollectCurves(const std::vector<LearningPoint>& points) {
  CurveSet set;
  double most_moves = 1.0;
  for (const LearningPoint& p : points) {
    if (std::find(set.panels.begin(), set.panels.end(), p.panel) == set.panels.end())
      set.panels.push_back(p.panel);
    if (std::find(set.series.begin(), set.series.end(), p.series) == set.series.end())
      set.series.push_back(p.series);
    set.trials = std::max(set.trials, p.trial);
    if (p.episodes > 0) most_moves = std::max(most_moves, p.moves_high);
  }
  set.moves_top = std::ceil(most_moves);
  return set;
}

// The geometry of the learning curves, in px: panels across from kLeft, each a rate plot (from
// kTop, kRateHeight high) above a moves plot (kBetween lower, kMovesHeight high).
constexpr double kCurvesLeft = 60.0, kCurvesTop = 78.0, kPanelWidth = 210.0, kPanelGap = 30.0;
constexpr double kRateHeight = 150.0, kMovesHeight = 110.0, kBetween = 44.0;
constexpr double kMovesTopY = kCurvesTop + kRateHeight + kBetween;

// The x of a trial in the panel whose left edge is x0: centred for a single trial, else spread
// 10 px in from the panel's edges.
double TrialX(double x0, int trials, int trial) {
  return trials == 1 ? x0 + kPanelWidth / 2
                     : x0 + 10 + (kPanelWidth - 20) * (trial - 1) / (trials - 1);
}

// A panel's axes: guide lines of the rates at 0, 50, 100 % and of the moves at 0, half and
// `moves_top` (labelled in the first panel only), the panel's name, and the trials under the
// moves.
void CurveAxes(const Canvas& canvas, const std::string& panel, double x0, bool first,
               const CurveSet& set) {
  for (int tick = 0; tick <= 2; ++tick) {
    const double y = kCurvesTop + kRateHeight * (1.0 - tick / 2.0);
    canvas.GuideLine(y, x0, x0 + kPanelWidth);
    const double ym = kMovesTopY + kMovesHeight * (1.0 - tick / 2.0);
    canvas.GuideLine(ym, x0, x0 + kPanelWidth);
    if (!first) continue;
    canvas.SetColour(kInk);
    canvas.Text(std::to_string(tick * 50) + "%", x0 - 6, y, 11, 1.0);
    char label[32];
    std::snprintf(label, sizeof label, "%g", set.moves_top * tick / 2.0);
    canvas.Text(label, x0 - 6, ym, 11, 1.0);
  }
  canvas.SetColour(kInk);
  canvas.Text(panel, x0 + kPanelWidth / 2, kCurvesTop - 12, 12, 0.5, true);
  for (int trial = 1; trial <= set.trials; ++trial) {
    canvas.Text(std::to_string(trial), TrialX(x0, set.trials, trial),
                kMovesTopY + kMovesHeight + 12, 11, 0.5);
  }
  canvas.Text("trial", x0 + kPanelWidth / 2, kMovesTopY + kMovesHeight + 28, 11, 0.5);
}

// One series in one plot of a panel: its line through the trials with episodes, then a whisker
// (the interval) and a dot at each. `rates` picks the rate plot, else the moves plot; `shift`
// (px) sets the series beside the others.
void CurveLine(const Canvas& canvas, const std::vector<LearningPoint>& points,
               const std::string& panel, const std::string& series, std::size_t colour, double x0,
               double shift, bool rates, const CurveSet& set) {
  cairo_t* cr = canvas.cr();
  const double plot_top = rates ? kCurvesTop : kMovesTopY;
  const double plot_height = rates ? kRateHeight : kMovesHeight;
  const double scale = rates ? 1.0 : set.moves_top;
  const auto y_of = [&](double v) { return plot_top + plot_height * (1.0 - v / scale); };
  const auto shown = [&](const LearningPoint& pt) {
    return pt.panel == panel && pt.series == series && pt.episodes != 0;
  };
  canvas.SetColour(kSeries[colour % kSeriesColours]);
  cairo_set_line_width(cr, 2.0);
  bool started = false;
  for (const LearningPoint& pt : points) {
    if (!shown(pt)) continue;
    const double x = TrialX(x0, set.trials, pt.trial) + shift;
    const double v = rates ? pt.rate : pt.moves;
    if (started) {
      cairo_line_to(cr, x, y_of(v));
    } else {
      cairo_move_to(cr, x, y_of(v));
      started = true;
    }
  }
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.2);
  for (const LearningPoint& pt : points) {
    if (!shown(pt)) continue;
    const double x = TrialX(x0, set.trials, pt.trial) + shift;
    const double v = rates ? pt.rate : pt.moves;
    const double lo = rates ? pt.low : pt.moves_low;
    const double hi = rates ? pt.high : pt.moves_high;
    cairo_move_to(cr, x, y_of(lo));
    cairo_line_to(cr, x, y_of(hi));
    cairo_stroke(cr);
    cairo_arc(cr, x, y_of(v), 3.0, 0, 2 * M_PI);
    cairo_fill(cr);
  }
}

}  // namespace

void WriteLearningCurves(const std::string& title, const std::vector<LearningPoint>& points,
                         const std::filesystem::path& path) {
  const CurveSet set = CollectCurves(points);
  const auto panels = static_cast<double>(set.panels.size());
  const int width =
      std::max(460, static_cast<int>(kCurvesLeft + kPanelWidth * panels +
                                     kPanelGap * static_cast<double>(set.panels.size() - 1) + 30));
  const int height = static_cast<int>(kCurvesTop + kRateHeight + kBetween + kMovesHeight + 84);
  Canvas canvas(width, height);
  canvas.SetColour(kInk);
  canvas.Title(title, width / 2.0, 20, 16, width - 16.0);
  Legend(canvas, set.series, kCurvesLeft, 36, 130);
  for (std::size_t p = 0; p < set.panels.size(); ++p) {
    const double x0 = kCurvesLeft + static_cast<double>(p) * (kPanelWidth + kPanelGap);
    CurveAxes(canvas, set.panels[p], x0, p == 0, set);
    // one line per series in each plot, whiskers at each trial (series side by side)
    for (std::size_t k = 0; k < set.series.size(); ++k) {
      const double shift =
          (static_cast<double>(k) - 0.5 * static_cast<double>(set.series.size() - 1)) * 4.0;
      CurveLine(canvas, points, set.panels[p], set.series[k], k, x0, shift, true, set);
      CurveLine(canvas, points, set.panels[p], set.series[k], k, x0, shift, false, set);
    }
  }
  canvas.SetColour(kInk);
  canvas.Text("above: success rate (95% Wilson interval)", width / 2.0, height - 30, 11, 0.5);
  canvas.Text("below: sent moves per episode (mean, 95% interval)", width / 2.0, height - 14, 11,
              0.5);
  canvas.Save(path);
}

}  // namespace ecaif::bench
