#include "bench/output/video.h"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <cairo.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "bench/output/output_files.h"

namespace ecaif::bench {
namespace {

// FFmpeg's text for an error code
std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// the encoders print their settings at the info level: only errors reach stderr
void QuietLogs() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

// libx264, else FFmpeg's default H.264 encoder; nullptr when there is none
const AVCodec* H264Encoder() {
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  return encoder != nullptr ? encoder : avcodec_find_encoder(AV_CODEC_ID_H264);
}

}  // namespace

std::string H264EncoderDescription() {
  const AVCodec* encoder = H264Encoder();
  if (encoder == nullptr) return "";
  const unsigned version = avcodec_version();
  return std::string(encoder->name) + " (libavcodec " + std::to_string(version >> 16) + "." +
         std::to_string((version >> 8) & 0xff) + "." + std::to_string(version & 0xff) + ")";
}

// zero bytes after a frame's pixels for swscale's reads past the end (valgrind: 16-byte reads
// that start 12 bytes before the end of a 480 x 360 RGB frame)
constexpr std::size_t kSourceSlack = 64;

struct VideoWriter::Impl {
  std::filesystem::path path;
  std::filesystem::path temporary;
  int width = 0;  // of the frames given
  int height = 0;
  int encoded_width = 0;
  int encoded_height = 0;
  int frames = 0;
  bool open = false;      // the temporary file is open (avio)
  bool finished = false;  // renamed onto path
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scaler = nullptr;
  // the frame being converted, with kSourceSlack zero bytes past its end: swscale's vector code
  // reads up to 16 bytes beyond the last pixel it converts
  std::vector<std::uint8_t> source;

  [[noreturn]] void Fail(const std::string& what, int code) const {
    throw std::runtime_error(path.string() + ": cannot write the video: " + what +
                             (code < 0 ? " (" + AvError(code) + ")" : std::string()));
  }

  // sends `input` (nullptr: drain) and writes every packet the encoder returns
  void Encode(const AVFrame* input) {
    int code = avcodec_send_frame(codec, input);
    if (code < 0) Fail("encoding a frame", code);
    while (true) {
      code = avcodec_receive_packet(codec, packet);
      if (code == AVERROR(EAGAIN) || code == AVERROR_EOF) return;
      if (code < 0) Fail("encoding a frame", code);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      code = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (code < 0) Fail("writing a frame", code);
    }
  }

  void Release() {
    sws_freeContext(scaler);
    scaler = nullptr;
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (open) avio_closep(&format->pb);
      open = false;
      avformat_free_context(format);
      format = nullptr;
    }
  }

  ~Impl() {
    Release();
    if (!finished && !temporary.empty()) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
    }
  }
};

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height, int fps)
    : impl_(std::make_unique<Impl>()) {
  if (width < 2 || height < 2 || fps < 1) {
    throw std::invalid_argument(
        "VideoWriter: expected a size of at least 2 x 2 and fps >= 1, "
        "found " +
        std::to_string(width) + " x " + std::to_string(height) + " at " + std::to_string(fps));
  }
  QuietLogs();
  Impl& v = *impl_;
  v.path = path;
  v.width = width;
  v.height = height;
  v.encoded_width = width & ~1;
  v.encoded_height = height & ~1;

  const AVCodec* encoder = H264Encoder();
  if (encoder == nullptr) v.Fail("no H.264 encoder in this FFmpeg (libx264 missing)", 0);
  v.temporary = TemporaryPathFor(path);
  int code = avformat_alloc_output_context2(&v.format, nullptr, "mp4", v.temporary.c_str());
  if (code < 0 || v.format == nullptr) v.Fail("no MP4 muxer", code);
  v.stream = avformat_new_stream(v.format, nullptr);
  v.codec = avcodec_alloc_context3(encoder);
  v.frame = av_frame_alloc();
  v.packet = av_packet_alloc();
  if (v.stream == nullptr || v.codec == nullptr || v.frame == nullptr || v.packet == nullptr) {
    v.Fail("out of memory", 0);
  }
  v.codec->width = v.encoded_width;
  v.codec->height = v.encoded_height;
  v.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  v.codec->time_base = AVRational{1, fps};
  v.codec->framerate = AVRational{fps, 1};
  v.codec->gop_size = 2 * fps;
  v.codec->thread_count = 1;  // the batch already runs one worker per core
  if (v.format->oformat->flags & AVFMT_GLOBALHEADER) {
    v.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  if (std::string(encoder->name) == "libx264") {
    av_opt_set(v.codec->priv_data, "preset", "fast", 0);
    av_opt_set(v.codec->priv_data, "crf", "23", 0);
  }
  code = avcodec_open2(v.codec, encoder, nullptr);
  if (code < 0) v.Fail(std::string("opening the ") + encoder->name + " encoder", code);
  code = avcodec_parameters_from_context(v.stream->codecpar, v.codec);
  if (code < 0) v.Fail("setting the stream parameters", code);
  v.stream->time_base = v.codec->time_base;
  v.stream->avg_frame_rate = v.codec->framerate;

  v.frame->format = v.codec->pix_fmt;
  v.frame->width = v.encoded_width;
  v.frame->height = v.encoded_height;
  code = av_frame_get_buffer(v.frame, 0);
  if (code < 0) v.Fail("allocating a frame", code);
  v.scaler =
      sws_getContext(v.encoded_width, v.encoded_height, AV_PIX_FMT_RGB24, v.encoded_width,
                     v.encoded_height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (v.scaler == nullptr) v.Fail("no RGB to yuv420p conversion", 0);

  code = avio_open(&v.format->pb, v.temporary.c_str(), AVIO_FLAG_WRITE);
  if (code < 0) v.Fail("creating " + v.temporary.string(), code);
  v.open = true;
  code = avformat_write_header(v.format, nullptr);
  if (code < 0) v.Fail("writing the MP4 header", code);
}

VideoWriter::~VideoWriter() = default;
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;

void VideoWriter::AddFrame(const std::vector<std::uint8_t>& rgb) {
  Impl& v = *impl_;
  if (v.finished || !v.open) throw std::invalid_argument("VideoWriter::AddFrame after Finish");
  const std::size_t expected = static_cast<std::size_t>(v.width) * v.height * 3;
  if (rgb.size() != expected) {
    throw std::invalid_argument("VideoWriter::AddFrame: expected " + std::to_string(expected) +
                                " bytes (" + std::to_string(v.width) + " x " +
                                std::to_string(v.height) + " RGB), found " +
                                std::to_string(rgb.size()));
  }
  int code = av_frame_make_writable(v.frame);
  if (code < 0) v.Fail("reusing a frame", code);
  // the rows of the full width; an odd last column or row is left out by the encoded size
  v.source.resize(rgb.size() + kSourceSlack, 0);
  std::copy(rgb.begin(), rgb.end(), v.source.begin());
  const std::uint8_t* source[1] = {v.source.data()};
  const int source_stride[1] = {3 * v.width};
  sws_scale(v.scaler, source, source_stride, 0, v.encoded_height, v.frame->data, v.frame->linesize);
  v.frame->pts = v.frames;
  v.Encode(v.frame);
  ++v.frames;
}

void VideoWriter::Finish() {
  Impl& v = *impl_;
  if (v.finished || !v.open) throw std::logic_error("VideoWriter::Finish called twice");
  if (v.frames == 0) throw std::logic_error("VideoWriter::Finish: no frame was added");
  v.Encode(nullptr);
  const int code = av_write_trailer(v.format);
  if (code < 0) v.Fail("writing the MP4 trailer", code);
  v.Release();
  RenameAtomically(v.temporary, v.path);
  v.finished = true;
}

int VideoWriter::frames() const { return impl_->frames; }
int VideoWriter::encoded_width() const { return impl_->encoded_width; }
int VideoWriter::encoded_height() const { return impl_->encoded_height; }

std::vector<std::string> VideoCaption(const std::string& title,
                                      const scenarios::VideoFrame& frame) {
  char clock[64];
  std::snprintf(clock, sizeof clock, "t=%d  sim %.2f s", frame.timestep, frame.sim_time);
  const bool action = frame.activity.find('(') != std::string::npos;
  return {title, clock, (action ? "action: " : "") + frame.activity,
          "object observed at: " +
              (frame.object_observed.empty() ? std::string("-") : frame.object_observed)};
}

std::string VideoFileName(const std::string& case_name, const std::string& agent,
                          std::uint64_t seed, int video_seeds) {
  const std::string suffix = video_seeds > 1 ? "_seed" + std::to_string(seed) : "";
  return "video_" + case_name + "_" + agent + suffix + ".mp4";
}

void DrawCaption(std::vector<std::uint8_t>& rgb, int width, int height,
                 const std::vector<std::string>& lines, double font_size) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * height * 3) {
    throw std::invalid_argument("DrawCaption: the pixels do not match " + std::to_string(width) +
                                " x " + std::to_string(height) + " RGB");
  }
  if (lines.empty()) return;
  // the frame in a cairo RGB24 surface (one native-endian 0x00RRGGBB word per pixel) and back
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    const std::uint8_t* in = rgb.data() + static_cast<std::size_t>(y) * width * 3;
    for (int x = 0; x < width; ++x) {
      row[x] = (static_cast<std::uint32_t>(in[3 * x]) << 16) |
               (static_cast<std::uint32_t>(in[3 * x + 1]) << 8) | in[3 * x + 2];
    }
  }
  cairo_surface_mark_dirty(surface);

  cairo_t* cr = cairo_create(surface);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, font_size);
  const double line_height = 1.35 * font_size;
  const double pad = 0.5 * font_size;
  double text_width = 0.0;
  for (const std::string& line : lines) {
    cairo_text_extents_t extents;
    cairo_text_extents(cr, line.c_str(), &extents);
    text_width = std::max(text_width, extents.x_advance);
  }
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.55);
  cairo_rectangle(cr, 0, 0, text_width + 2 * pad, lines.size() * line_height + pad);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cairo_move_to(cr, pad, pad + font_size * 0.9 + i * line_height);
    cairo_show_text(cr, lines[i].c_str());
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);

  for (int y = 0; y < height; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    std::uint8_t* out = rgb.data() + static_cast<std::size_t>(y) * width * 3;
    for (int x = 0; x < width; ++x) {
      out[3 * x] = static_cast<std::uint8_t>(row[x] >> 16);
      out[3 * x + 1] = static_cast<std::uint8_t>(row[x] >> 8);
      out[3 * x + 2] = static_cast<std::uint8_t>(row[x]);
    }
  }
  cairo_surface_destroy(surface);
}

}  // namespace ecaif::bench
