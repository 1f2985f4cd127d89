#include "bench/output/frames.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include <cairo.h>

#include "bench/output/output_files.h"

namespace ecaif::bench {
namespace {

constexpr int kMargin = 16;       // px around the sheet and between frames
constexpr int kTitleHeight = 40;  // px of the title line
constexpr int kLabelHeight = 28;  // px of the label line under a frame

// owns a cairo surface and its context
class Canvas {
 public:
  Canvas(int width, int height)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)),
        cr_(cairo_create(surface_)) {}
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  cairo_surface_t* surface() const { return surface_; }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

// copies an RGB frame into a cairo RGB24 surface (one native-endian 0x00RRGGBB word per pixel)
cairo_surface_t* FrameSurface(const scenarios::WorldFrame& image) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    const std::uint8_t* rgb = image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3;
    for (int x = 0; x < image.width; ++x) {
      row[x] = (static_cast<std::uint32_t>(rgb[3 * x]) << 16) |
               (static_cast<std::uint32_t>(rgb[3 * x + 1]) << 8) | rgb[3 * x + 2];
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

void CheckFrames(const std::vector<scenarios::WorldFrame>& frames) {
  if (frames.empty()) {
    throw std::invalid_argument("WriteMotionSequence: expected at least one frame, got none");
  }
  const scenarios::WorldFrame& first = frames.front();
  for (const scenarios::WorldFrame& frame : frames) {
    if (frame.width <= 0 || frame.height <= 0 ||
        frame.rgb.size() != static_cast<std::size_t>(frame.width) * frame.height * 3) {
      throw std::invalid_argument("WriteMotionSequence: frame '" + frame.label +
                                  "' is empty or its pixels do not match its size");
    }
    if (frame.width != first.width || frame.height != first.height) {
      throw std::invalid_argument("WriteMotionSequence: expected every frame to be " +
                                  std::to_string(first.width) + "x" + std::to_string(first.height) +
                                  ", frame '" + frame.label + "' is " +
                                  std::to_string(frame.width) + "x" + std::to_string(frame.height));
    }
  }
}

}  // namespace

void WriteMotionSequence(const std::vector<scenarios::WorldFrame>& frames,
                         const std::filesystem::path& path, const std::string& title) {
  CheckFrames(frames);
  const int count = static_cast<int>(frames.size());
  const int columns = count <= 5 ? count : 4;
  const int rows = (count + columns - 1) / columns;
  const int frame_w = frames.front().width;
  const int frame_h = frames.front().height;
  const int cell_h = frame_h + kLabelHeight;
  const int width = kMargin + columns * (frame_w + kMargin);
  const int height = kTitleHeight + kMargin + rows * (cell_h + kMargin);

  // white sheet, title
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 20);
  cairo_move_to(cr, kMargin, kMargin + 18);
  cairo_show_text(cr, title.c_str());

  // the frames in reading order, each with its border and label
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 16);
  for (int i = 0; i < count; ++i) {
    // frame i's cell in reading order (integer division: its row)
    const int row = i / columns;
    const int column = i % columns;
    const double x = kMargin + column * (frame_w + kMargin);
    const double y = kTitleHeight + kMargin + row * (cell_h + kMargin);
    cairo_surface_t* image = FrameSurface(frames[i]);
    cairo_set_source_surface(cr, image, x, y);
    cairo_paint(cr);
    cairo_surface_destroy(image);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x - 0.5, y - 0.5, frame_w + 1, frame_h + 1);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x + 2, y + frame_h + 20);
    cairo_show_text(cr, frames[i].label.c_str());
  }

  // the file, atomically
  cairo_surface_flush(canvas.surface());
  const std::filesystem::path temporary = TemporaryPathFor(path);
  if (cairo_surface_write_to_png(canvas.surface(), temporary.c_str()) != CAIRO_STATUS_SUCCESS) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot write '" + path.string() + "'");
  }
  RenameAtomically(temporary, path);
}

}  // namespace ecaif::bench
