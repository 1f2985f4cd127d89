#pragma once

// The drawing pieces the figure writers share (internal to bench/output/: figures.cc and
// charts.cc): the palette, a white cairo canvas with text helpers and an atomic PNG save, the
// heat colour scale, and the percent axis and series legend of the charts. Coordinates are
// pixels from the canvas' top left corner.

#include <cairo.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace ecaif::bench {

// A colour, each channel in [0, 1].
struct Colour {
  double r, g, b;
};

// Text and axes.
inline constexpr Colour kInk{0.15, 0.15, 0.18};
// Guide lines and cell borders.
inline constexpr Colour kGridLine{0.85, 0.85, 0.88};
// The series colours, in order (a chart cycles through them: series k takes kSeries[k % 5]).
inline constexpr Colour kSeries[] = {{0.84, 0.37, 0.0},
                                     {0.0, 0.45, 0.70},
                                     {0.0, 0.62, 0.45},
                                     {0.80, 0.47, 0.65},
                                     {0.34, 0.71, 0.91}};
// How many colours kSeries holds.
inline constexpr std::size_t kSeriesColours = sizeof(kSeries) / sizeof(kSeries[0]);

// An ARGB32 image surface with its context, painted white, released together.
class Canvas {
 public:
  // A white canvas of `width` x `height` px with the sans-serif font selected.
  Canvas(int width, int height);
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  ~Canvas();

  // The cairo context, for the drawing the helpers below do not cover.
  cairo_t* cr() const { return cr_; }

  // Sets the source colour, `alpha` in [0, 1].
  void SetColour(const Colour& c, double alpha = 1.0) const;

  // Draws `text` at (x, y); `align` 0 left, 0.5 centre, 1 right; y is the text's middle;
  // `size` in px.
  void Text(const std::string& text, double x, double y, double size, double align = 0.0,
            bool bold = false) const;

  // Draws a bold title centred at (x, y), at `size` px or smaller (down to 9 px) so that it
  // fits in `max_width` px (long titles: a sweep's condition names).
  void Title(const std::string& text, double x, double y, double size, double max_width) const;

  // Draws a thin light guide line at height y from x0 to x1.
  void GuideLine(double y, double x0, double x1) const;

  // Writes the picture to `path` through a temporary file renamed into place; throws
  // std::runtime_error "PATH: cannot be written (PNG)" when it cannot.
  void Save(const std::filesystem::path& path) const;

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

// Returns white-to-orange-to-dark-red for a share in [0, 1] (clamped).
Colour Heat(double share);

// The vertical axis of a share chart: guide lines and labels at 0, 25, 50, 75 and 100 % of a
// plot `plot_height` px high from `top`, starting at x = `left` on a canvas `width` px wide.
void PercentAxis(const Canvas& canvas, double left, double top, double plot_height, int width);

// The legend of a chart's series: a swatch in each one's colour (in order) and its name, from
// (x, y) (the swatches' top) rightwards, `step` px apart.
void Legend(const Canvas& canvas, const std::vector<std::string>& series, double x, double y,
            double step);

}  // namespace ecaif::bench
