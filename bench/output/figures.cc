// The figures over a grid or a table of counts (figures.h): heatmaps, confusion matrices and
// action traces. The charts of rates, outcomes and learning curves are in charts.cc.

#include "bench/output/figures.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bench/output/figure_canvas.h"

namespace ecaif::bench {
namespace {

// Returns the rank of every value among the distinct values (within 1 mm), ascending.
std::vector<int> Ranks(const std::vector<double>& values, int& distinct) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> levels;
  for (double v : sorted) {
    if (levels.empty() || v - levels.back() > 1e-3) levels.push_back(v);
  }
  distinct = static_cast<int>(levels.size());
  std::vector<int> ranks;
  for (double v : values) {
    int r = 0;
    while (r + 1 < distinct && v - levels[static_cast<std::size_t>(r)] > 1e-3) ++r;
    ranks.push_back(r);
  }
  return ranks;
}

}  // namespace

void WriteHeatmap(const HeatmapFigure& figure, const std::filesystem::path& path) {
  const std::vector<scenarios::GridPoint>& points = figure.grid.points;
  if (points.size() != figure.counts.size()) {
    throw std::invalid_argument("heatmap: " + std::to_string(points.size()) + " cells but " +
                                std::to_string(figure.counts.size()) + " counts");
  }
  // rows by y; within a row, columns by x (a grid whose rows are offset, like the paper's,
  // keeps its 5 columns instead of one column per distinct x)
  std::vector<double> ys;
  ys.reserve(points.size());
  for (const scenarios::GridPoint& point : points) ys.push_back(point.xy[1]);
  int rows = 0;
  const std::vector<int> row = Ranks(ys, rows);
  std::vector<int> column(points.size(), 0);
  int columns = 0;
  for (int r = 0; r < rows; ++r) {
    std::vector<double> xs;
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (row[i] != r) continue;
      xs.push_back(points[i].xy[0]);
      members.push_back(i);
    }
    int distinct = 0;
    const std::vector<int> ranks = Ranks(xs, distinct);
    for (std::size_t k = 0; k < members.size(); ++k) column[members[k]] = ranks[k];
    columns = std::max(columns, distinct);
  }
  const double cell_size = 96.0, left = 40.0, top = 56.0;
  const int width = static_cast<int>(left * 2 + cell_size * columns);
  const int height = static_cast<int>(top + cell_size * rows + 40);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  const int max_count = std::max(1, *std::max_element(figure.counts.begin(), figure.counts.end()));

  canvas.SetColour(kInk);
  canvas.Title(figure.title, width / 2.0, 24, 16, width - 16.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = left + cell_size * column[i];
    const double y = top + cell_size * (rows - 1 - row[i]);
    const double share = static_cast<double>(figure.counts[i]) / max_count;
    const Colour fill = Heat(share);
    canvas.SetColour(fill);
    cairo_rectangle(cr, x + 2, y + 2, cell_size - 4, cell_size - 4);
    cairo_fill(cr);
    canvas.SetColour(kGridLine);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x + 2, y + 2, cell_size - 4, cell_size - 4);
    cairo_stroke(cr);
    if (std::find(figure.targets.begin(), figure.targets.end(), static_cast<int>(i)) !=
        figure.targets.end()) {
      canvas.SetColour(kSeries[1]);
      cairo_set_line_width(cr, 4.0);
      cairo_rectangle(cr, x + 5, y + 5, cell_size - 10, cell_size - 10);
      cairo_stroke(cr);
    }
    const Colour text = share > 0.6 ? Colour{1, 1, 1} : kInk;
    canvas.SetColour(text);
    canvas.Text(scenarios::PointLabel(figure.grid, static_cast<int>(i)), x + cell_size / 2,
                y + cell_size * 0.35, 14, 0.5, true);
    canvas.Text(std::to_string(figure.counts[i]), x + cell_size / 2, y + cell_size * 0.65, 18, 0.5);
  }
  canvas.SetColour(kInk);
  canvas.Text("object placements per point (outlined: target)", width / 2.0, height - 18, 12, 0.5);
  canvas.Save(path);
}

void WriteConfusionMatrix(const ConfusionFigure& figure, const std::filesystem::path& path) {
  const std::size_t rows = figure.row_labels.size();
  const std::size_t columns = figure.column_labels.size();
  bool consistent = figure.counts.size() == rows;
  for (const std::vector<long long>& row : figure.counts) {
    consistent = consistent && row.size() == columns;
  }
  if (!consistent) {
    throw std::invalid_argument("confusion matrix: expected " + std::to_string(rows) + " rows of " +
                                std::to_string(columns) + " counts");
  }
  const double cell = 30.0, left = 90.0, top = 92.0, right = 70.0;
  const int width = static_cast<int>(left + cell * columns + right);
  const int height = static_cast<int>(top + cell * rows + 30);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  canvas.SetColour(kInk);
  canvas.Title(figure.title, width / 2.0, 22, 15, width - 16.0);
  canvas.Text(figure.column_title, left + cell * columns / 2.0, 46, 12, 0.5);
  canvas.Text("total", left + cell * columns + right / 2.0, top - 12, 11, 0.5, true);
  for (std::size_t j = 0; j < columns; ++j) {
    canvas.Text(figure.column_labels[j], left + cell * (j + 0.5), top - 12, 10, 0.5, true);
  }
  cairo_save(cr);
  cairo_translate(cr, 16, top + cell * rows / 2.0);
  cairo_rotate(cr, -3.14159265358979323846 / 2);
  canvas.Text(figure.row_title, 0, 0, 12, 0.5);
  cairo_restore(cr);
  for (std::size_t i = 0; i < rows; ++i) {
    long long total = 0;
    for (const long long n : figure.counts[i]) total += n;
    const double y = top + cell * i;
    canvas.SetColour(kInk);
    canvas.Text(figure.row_labels[i], left - 8, y + cell / 2, 10, 1.0, true);
    for (std::size_t j = 0; j < columns; ++j) {
      const long long n = figure.counts[i][j];
      const double share = total > 0 ? static_cast<double>(n) / static_cast<double>(total) : 0.0;
      const double x = left + cell * j;
      canvas.SetColour(Heat(share));
      cairo_rectangle(cr, x + 1, y + 1, cell - 2, cell - 2);
      cairo_fill(cr);
      canvas.SetColour(i == j ? kInk : kGridLine);
      cairo_set_line_width(cr, i == j ? 1.5 : 1.0);
      cairo_rectangle(cr, x + 1, y + 1, cell - 2, cell - 2);
      cairo_stroke(cr);
      if (n == 0) continue;
      canvas.SetColour(share > 0.6 ? Colour{1, 1, 1} : kInk);
      canvas.Text(std::to_string(n), x + cell / 2, y + cell / 2, n >= 1000 ? 8 : 10, 0.5);
    }
    canvas.SetColour(kInk);
    canvas.Text(std::to_string(total), left + cell * columns + right / 2.0, y + cell / 2, 10, 0.5);
  }
  canvas.SetColour(kInk);
  canvas.Text("shade: share of the row; outlined: the diagonal", width / 2.0, height - 14, 11, 0.5);
  canvas.Save(path);
}

void WriteActionTrace(const ActionTraceFigure& figure, const std::filesystem::path& path) {
  const int timesteps = static_cast<int>(figure.counts.size());
  const auto num_actions = static_cast<int>(figure.actions.size());
  const double label_width = 150.0, row_height = 20.0, column_width = 44.0, top = 56.0;
  const int width =
      std::max(460, static_cast<int>(label_width + column_width * std::max(timesteps, 1) + 30));
  const int height = static_cast<int>(top + row_height * num_actions + 50);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  canvas.SetColour(kInk);
  canvas.Title(figure.title, width / 2.0, 24, 16, width - 16.0);

  // rows: one per action, with light guide lines
  for (int a = 0; a < num_actions; ++a) {
    const double y = top + row_height * (a + 0.5);
    canvas.GuideLine(y, label_width, width - 20.0);
    canvas.SetColour(kInk);
    canvas.Text(figure.actions[static_cast<std::size_t>(a)], label_width - 8, y, 11, 1.0);
  }
  // columns: timesteps
  for (int t = 0; t < timesteps; ++t) {
    const double x = label_width + column_width * (t + 0.5);
    canvas.SetColour(kInk);
    canvas.Text(std::to_string(t), x, top + row_height * num_actions + 14, 11, 0.5);
    for (int a = 0; a < num_actions; ++a) {
      const int count = figure.counts[static_cast<std::size_t>(t)][static_cast<std::size_t>(a)];
      if (count == 0) continue;
      const double share = figure.runs > 0 ? static_cast<double>(count) / figure.runs : 0.0;
      const double radius = std::max(2.0, 8.5 * std::sqrt(share));
      canvas.SetColour(kSeries[0], 0.85);
      cairo_arc(cr, x, top + row_height * (a + 0.5), radius, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  canvas.SetColour(kInk);
  canvas.Text("timestep (disc area: share of " + std::to_string(figure.runs) + " runs)",
              label_width + column_width * timesteps / 2.0, height - 14, 12, 0.5);
  canvas.Save(path);
}

}  // namespace ecaif::bench
