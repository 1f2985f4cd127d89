#include "bench/output/figure_canvas.h"

#include <algorithm>
#include <stdexcept>

#include "bench/output/output_files.h"

namespace ecaif::bench {

Canvas::Canvas(int width, int height)
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)),
      cr_(cairo_create(surface_)) {
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::SetColour(const Colour& c, double alpha) const {
  cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
}

void Canvas::Text(const std::string& text, double x, double y, double size, double align,
                  bool bold) const {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, text.c_str(), &extents);
  cairo_move_to(cr_, x - align * extents.x_advance, y - extents.y_bearing - extents.height / 2);
  cairo_show_text(cr_, text.c_str());
}

void Canvas::Title(const std::string& text, double x, double y, double size,
                   double max_width) const {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, text.c_str(), &extents);
  if (extents.x_advance > max_width) size = std::max(9.0, size * max_width / extents.x_advance);
  Text(text, x, y, size, 0.5, true);
}

void Canvas::GuideLine(double y, double x0, double x1) const {
  SetColour(kGridLine);
  cairo_set_line_width(cr_, 1.0);
  cairo_move_to(cr_, x0, y);
  cairo_line_to(cr_, x1, y);
  cairo_stroke(cr_);
}

void Canvas::Save(const std::filesystem::path& path) const {
  cairo_surface_flush(surface_);
  const std::filesystem::path temporary = TemporaryPathFor(path);
  if (cairo_surface_write_to_png(surface_, temporary.c_str()) != CAIRO_STATUS_SUCCESS) {
    std::filesystem::remove(temporary);
    throw std::runtime_error(path.string() + ": cannot be written (PNG)");
  }
  RenameAtomically(temporary, path);
}

Colour Heat(double share) {
  const double s = std::clamp(share, 0.0, 1.0);
  if (s < 0.5) return {1.0, 1.0 - 0.5 * s / 0.5 * 0.9, 1.0 - s / 0.5 * 0.85};
  const double t = (s - 0.5) / 0.5;
  return {1.0 - 0.45 * t, 0.55 - 0.5 * t, 0.15 - 0.1 * t};
}

void PercentAxis(const Canvas& canvas, double left, double top, double plot_height, int width) {
  for (int tick = 0; tick <= 4; ++tick) {
    const double y = top + plot_height * (1.0 - tick / 4.0);
    canvas.GuideLine(y, left, width - 20.0);
    canvas.SetColour(kInk);
    canvas.Text(std::to_string(tick * 25) + "%", left - 6, y, 11, 1.0);
  }
}

void Legend(const Canvas& canvas, const std::vector<std::string>& series, double x, double y,
            double step) {
  for (std::size_t k = 0; k < series.size(); ++k) {
    canvas.SetColour(kSeries[k % kSeriesColours]);
    cairo_rectangle(canvas.cr(), x, y, 12, 12);
    cairo_fill(canvas.cr());
    canvas.SetColour(kInk);
    canvas.Text(series[k], x + 16, y + 6, 12);
    x += step;
  }
}

}  // namespace ecaif::bench
