// Videos of episodes: the MP4 writer decoded back with libavformat/libavcodec, the MuJoCo
// world's frames at a fixed rate of simulated time with their captions, and a batch with
// --video writing the same results as one without.

#include "bench/output/video.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include "bench/cli/run_command.h"
#include "scenarios/scenario.h"
#include "sim/render.h"
#include "tests/bench/run_folders.h"
#include "tests/sim/mujoco_fixture.h"
#include "worlds/mujoco_world.h"

namespace ecaif::bench {
namespace {

using run_folders::ExpectSameResults;
using run_folders::FreshDir;
using run_folders::RunInto;

// What a video file holds, decoded back frame by frame.
struct DecodedVideo {
  std::string codec;
  int width = 0;
  int height = 0;
  double fps = 0.0;
  int frames = 0;
  // the decoded frame `keep` (0-based) as RGB, rows top to bottom
  std::vector<std::uint8_t> kept_rgb;
};

// Decodes every frame of the video at `path`; throws std::runtime_error when it does not open.
DecodedVideo Decode(const std::filesystem::path& path, int keep = 0) {
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
    throw std::runtime_error(path.string() + ": libavformat cannot open it");
  }
  DecodedVideo video;
  const AVCodec* decoder = nullptr;
  const int stream = avformat_find_stream_info(format, nullptr) >= 0
                         ? av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0)
                         : -1;
  if (stream < 0 || decoder == nullptr) {
    avformat_close_input(&format);
    throw std::runtime_error(path.string() + ": no video stream");
  }
  AVCodecContext* codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(codec, format->streams[stream]->codecpar);
  avcodec_open2(codec, decoder, nullptr);
  video.codec = avcodec_get_name(codec->codec_id);
  video.width = codec->width;
  video.height = codec->height;
  video.fps = av_q2d(format->streams[stream]->avg_frame_rate);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(codec, frame) == 0) {
      if (video.frames == keep) {
        video.kept_rgb.resize(static_cast<std::size_t>(frame->width) * frame->height * 3);
        SwsContext* to_rgb = sws_getContext(
            frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
            frame->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
        std::uint8_t* out[1] = {video.kept_rgb.data()};
        const int stride[1] = {3 * frame->width};
        sws_scale(to_rgb, frame->data, frame->linesize, 0, frame->height, out, stride);
        sws_freeContext(to_rgb);
      }
      ++video.frames;
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == stream && avcodec_send_packet(codec, packet) >= 0) receive();
    av_packet_unref(packet);
  }
  avcodec_send_packet(codec, nullptr);  // drain
  receive();
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
  return video;
}

// a frame of a solid colour
std::vector<std::uint8_t> Solid(int width, int height, std::uint8_t r, std::uint8_t g,
                                std::uint8_t b) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
  return rgb;
}

TEST(VideoWriterTest, WritesADecodableH264Mp4WithEveryFrame) {
  const std::filesystem::path dir = FreshDir("ecaif_video_writer");
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "video.mp4";
  // an odd size: the last column and row are cropped
  VideoWriter writer(path, 65, 49, 25);
  EXPECT_EQ(writer.encoded_width(), 64);
  EXPECT_EQ(writer.encoded_height(), 48);
  for (int i = 0; i < 37; ++i) {
    writer.AddFrame(i < 20 ? Solid(65, 49, 200, 30, 30) : Solid(65, 49, 30, 30, 200));
  }
  EXPECT_EQ(writer.frames(), 37);
  // nothing at the path before Finish: only the temporary file beside it
  EXPECT_FALSE(std::filesystem::exists(path));
  writer.Finish();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);

  const DecodedVideo video = Decode(path, 30);
  EXPECT_EQ(video.codec, "h264");
  EXPECT_EQ(video.width, 64);
  EXPECT_EQ(video.height, 48);
  EXPECT_NEAR(video.fps, 25.0, 1e-9);
  EXPECT_EQ(video.frames, 37);
  // frame 30 is the blue one (lossy: within a few levels)
  ASSERT_EQ(video.kept_rgb.size(), 64u * 48 * 3);
  const std::size_t centre = (24 * 64 + 32) * 3;
  EXPECT_NEAR(video.kept_rgb[centre], 30, 12);
  EXPECT_NEAR(video.kept_rgb[centre + 2], 200, 12);
}

TEST(VideoWriterTest, AVideoNotFinishedLeavesNoFile) {
  const std::filesystem::path dir = FreshDir("ecaif_video_unfinished");
  std::filesystem::create_directories(dir);
  {
    VideoWriter writer(dir / "video.mp4", 32, 32, 25);
    writer.AddFrame(Solid(32, 32, 0, 0, 0));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  VideoWriter writer(dir / "video.mp4", 32, 32, 25);
  EXPECT_THROW(writer.AddFrame(Solid(32, 30, 0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(writer.Finish(), std::logic_error);  // no frame
  EXPECT_THROW(VideoWriter(dir / "x.mp4", 1, 32, 25), std::invalid_argument);
  EXPECT_THROW(VideoWriter(dir / "x.mp4", 32, 32, 0), std::invalid_argument);
  EXPECT_THROW(VideoWriter(dir / "no_such_folder" / "x.mp4", 32, 32, 25), std::runtime_error);
}

// a frame of a colour gradient whose vector holds 64 more bytes past its end, each `past`
std::vector<std::uint8_t> GradientWithBytesPastTheEnd(int width, int height, int shift,
                                                      std::uint8_t past) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * height * 3 + 64, past);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
      rgb[i] = static_cast<std::uint8_t>((x + shift) % 256);
      rgb[i + 1] = static_cast<std::uint8_t>((y * 2 + shift) % 256);
      rgb[i + 2] = static_cast<std::uint8_t>((x + y) % 256);
    }
  }
  rgb.resize(rgb.size() - 64);  // the capacity, and the bytes past the end, stay
  return rgb;
}

TEST(VideoWriterTest, TheSameFramesGiveTheSameBytesWhateverLiesPastTheirEnd) {
  // the cell's frame size: swscale's vector code reads past the last pixel of such a frame
  const int width = 480, height = 360;
  const std::filesystem::path dir = FreshDir("ecaif_video_bytes");
  std::filesystem::create_directories(dir);
  for (const auto& [name, past] : {std::pair<const char*, std::uint8_t>{"zeros.mp4", 0x00},
                                   std::pair<const char*, std::uint8_t>{"ones.mp4", 0xff}}) {
    VideoWriter writer(dir / name, width, height, 25);
    for (int i = 0; i < 12; ++i)
      writer.AddFrame(GradientWithBytesPastTheEnd(width, height, 3 * i, past));
    writer.Finish();
  }
  EXPECT_EQ(testing_files::ReadAll(dir / "zeros.mp4"), testing_files::ReadAll(dir / "ones.mp4"));
}

TEST(VideoCaptionTest, DrawsTextOnADarkBoxAtTheTopLeft) {
  std::vector<std::uint8_t> rgb = Solid(200, 100, 0, 160, 0);
  DrawCaption(rgb, 200, 100, {"t=1  sim 0.04 s", "action: Move(UR5e,P7)"});
  int white = 0, dark = 0;
  for (int y = 0; y < 45; ++y) {
    for (int x = 0; x < 120; ++x) {
      const std::uint8_t* p = &rgb[(y * 200 + x) * 3];
      white += p[0] > 200 && p[1] > 200 && p[2] > 200;
      dark += p[1] < 100;
    }
  }
  EXPECT_GT(white, 50);   // the text
  EXPECT_GT(dark, 1000);  // the box
  // the bottom right corner is untouched
  EXPECT_EQ(rgb[(99 * 200 + 199) * 3 + 1], 160);
  EXPECT_THROW(DrawCaption(rgb, 201, 100, {"x"}), std::invalid_argument);

  scenarios::VideoFrame frame;
  frame.timestep = 2;
  frame.sim_time = 3.456;
  frame.activity = "Move(UR5e,P7)";
  frame.object_observed = "Int";
  EXPECT_EQ(VideoCaption("S1b EC-AIF, seed 0", frame),
            (std::vector<std::string>{"S1b EC-AIF, seed 0", "t=2  sim 3.46 s",
                                      "action: Move(UR5e,P7)", "object observed at: Int"}));
  frame.activity = "start";
  frame.object_observed.clear();
  EXPECT_EQ(VideoCaption("x", frame)[2], "start");
  EXPECT_EQ(VideoCaption("x", frame)[3], "object observed at: -");
}

class MujocoVideoTest : public sim::MujocoTest {
 protected:
  int P(const char* name) const { return scenarios::FindPoint(scenario_.grid, name); }
  int R(const char* name) const { return scenarios::FindRobot(scenario_, name); }
  static bool CanRender(const worlds::MujocoWorld& world) {
    try {
      sim::Renderer renderer(world.simulation().model(), 32, 24);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  scenarios::Scenario scenario_ =
      scenarios::LoadScenario(sim::RepoPath("scenarios/data/paper.yaml"));
};

TEST_F(MujocoVideoTest, FramesFollowSimulatedTimeAndChangeNothing) {
  worlds::MujocoWorld world(scenario_);
  if (!CanRender(world)) GTEST_SKIP() << "no offscreen rendering (OSMesa) here";
  std::vector<scenarios::VideoFrame> frames;
  // 5 frames per second keeps the test short (OSMesa renders in software)
  world.set_video_recorder(5.0, [&frames](const scenarios::VideoFrame& frame) {
    scenarios::VideoFrame copy = frame;
    copy.rgb.clear();  // the captions are what this test reads
    if (frames.size() == 4) copy.rgb = frame.rgb;
    frames.push_back(std::move(copy));
  });
  const scenarios::Case& s1a = scenarios::FindCase(scenario_, "S1a");
  world.Reset(s1a, 0);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].activity, "start");
  EXPECT_EQ(frames[0].sim_time, 0.0);
  world.BeginTimestep(0);
  world.Observe();
  ASSERT_EQ(world.Apply({R("UR5e"), P("P7")}).outcome, scenarios::Outcome::kGrasped);
  const double moved = world.sim_time();
  ASSERT_GT(moved, 1.0);
  // one frame per 1/5 s of simulated time, at k / 5 s
  EXPECT_EQ(frames.size(), 1u + static_cast<std::size_t>(std::floor(moved * 5 + 1e-9)));
  for (std::size_t k = 1; k < frames.size(); ++k) {
    EXPECT_NEAR(frames[k].sim_time, k / 5.0, world.simulation().model().opt.timestep + 1e-12);
    EXPECT_EQ(frames[k].activity, "Move(UR5e,P7)");
    EXPECT_EQ(frames[k].timestep, 0);
    EXPECT_EQ(frames[k].object_observed, "P7");
  }
  ASSERT_GT(frames.size(), 4u);
  EXPECT_EQ(frames[4].width, 480);
  EXPECT_EQ(frames[4].rgb.size(), 480u * 360 * 3);
  // an action without motion: half a second of still frames (round(2.5) = 3), the clock stands
  const std::size_t before = frames.size();
  world.BeginTimestep(1);
  ASSERT_EQ(world.Apply({R("COBOTTA"), -1}).outcome, scenarios::Outcome::kNothing);
  ASSERT_EQ(frames.size(), before + 3);
  EXPECT_EQ(frames.back().activity, "Stop(COBOTTA)");
  EXPECT_EQ(frames.back().timestep, 1);
  EXPECT_EQ(frames.back().sim_time, moved);
  const std::vector<double> recorded(
      world.simulation().data().qpos,
      world.simulation().data().qpos + world.simulation().model().nq);

  // the same physics without the recorder
  world.set_video_recorder(0.0, nullptr);
  const std::size_t total = frames.size();
  world.Reset(s1a, 0);
  world.Apply({R("UR5e"), P("P7")});
  world.Apply({R("COBOTTA"), -1});
  EXPECT_EQ(frames.size(), total);
  const std::vector<double> plain(world.simulation().data().qpos,
                                  world.simulation().data().qpos + world.simulation().model().nq);
  EXPECT_EQ(plain, recorded);
  EXPECT_THROW(world.set_video_recorder(0.0, [](const scenarios::VideoFrame&) {}),
               std::invalid_argument);
}

TEST(BatchVideoTest, FileNamesCarryTheSeedWhenSeveralAreRecorded) {
  EXPECT_EQ(VideoFileName("S1b", "ecaif", 0, 1), "video_S1b_ecaif.mp4");
  EXPECT_EQ(VideoFileName("S1b", "aif", 7, 2), "video_S1b_aif_seed7.mp4");
}

TEST(BatchVideoTest, VideoRecordsTheFirstSeedWithoutChangingTheResults) {
  RunRequest request;
  request.batch.scenario_path = testing_files::kPaper;
  request.batch.backend = "mujoco";
  request.batch.cases = {"S1a"};
  request.batch.agents = {{"ecaif", ""}};
  request.batch.overrides = {"cases.S1a.T=1"};  // one action: a short video
  request.batch.seeds = 2;
  request.batch.check_reach = false;  // what the video is about is the episodes
  const std::filesystem::path plain = FreshDir("ecaif_batch_video_off");
  const std::filesystem::path filmed = FreshDir("ecaif_batch_video_on");
  ASSERT_EQ(RunInto(request, plain, 1), 0);
  request.batch.video = true;
  ASSERT_EQ(RunInto(request, filmed, 1), 0);
  ExpectSameResults(plain, filmed);
  EXPECT_FALSE(std::filesystem::exists(plain / "figures" / "video_S1a_ecaif.mp4"));
  const std::filesystem::path mp4 = filmed / "figures" / "video_S1a_ecaif.mp4";
  ASSERT_TRUE(std::filesystem::exists(mp4));
  // nothing else of the video's is left in figures/
  int videos = 0;
  for (const auto& entry : std::filesystem::directory_iterator(filmed / "figures")) {
    const std::string name = entry.path().filename().string();
    videos += name.find("video") != std::string::npos;
  }
  EXPECT_EQ(videos, 1);

  // the frames cover the episode's simulated time at 25 per second, plus 0.5 s of stills for
  // each sent action that took no time
  const CsvTable episodes = ParseCsv(testing_files::ReadAll(filmed / "episodes.csv"), "episodes");
  const double sim_time = std::stod(episodes.rows.at(0).at(episodes.Column("sim_time_s")));
  const CsvTable decisions =
      ParseCsv(testing_files::ReadAll(filmed / "decisions.csv"), "decisions");
  int sent = 0;
  for (const auto& row : decisions.rows) sent += row.at(decisions.Column("sent")) == "1";
  const char* out = std::getenv("ECAIF_VIDEO_FRAME_OUT");
  const DecodedVideo video = Decode(mp4, 25);
  EXPECT_EQ(video.codec, "h264");
  EXPECT_EQ(video.width, 480);
  EXPECT_EQ(video.height, 360);
  const int moving = 1 + static_cast<int>(std::floor(sim_time * kVideoFps + 1e-6));
  EXPECT_GE(video.frames, moving - 1) << sim_time;
  EXPECT_LE(video.frames, moving + 1 + 13 * sent) << sim_time;
  if (out != nullptr) {
    sim::WritePng(out, {video.width, video.height, video.kept_rgb});
  }

  // bad input: no MuJoCo, no folder, no seeds
  RunRequest symbolic = request;
  symbolic.batch.backend = "symbolic";
  symbolic.batch.out_dir = FreshDir("ecaif_batch_video_symbolic").string();
  std::ostringstream o, e;
  EXPECT_EQ(RunScenarios(symbolic, o, e), 2);
  EXPECT_NE(e.str().find("--video: rendered videos need --backend mujoco"), std::string::npos)
      << e.str();
  RunRequest no_seeds = request;
  no_seeds.batch.video_seeds = 0;
  no_seeds.batch.out_dir = FreshDir("ecaif_batch_video_seeds").string();
  std::ostringstream o2, e2;
  EXPECT_EQ(RunScenarios(no_seeds, o2, e2), 2);
  EXPECT_NE(e2.str().find("--video-seeds: expected an integer >= 1, found 0"), std::string::npos)
      << e2.str();
  // the command line: --video-seeds implies --video, and is checked before anything runs
  const std::string binary = std::string(ECAIF_BINARY_DIR) + "/bin/ecaif run ";
  const std::filesystem::path cli = FreshDir("ecaif_batch_video_cli");
  int status =
      std::system((binary + testing_files::kPaper + " --video-seeds 0 --backend mujoco --out " +
                   cli.string() + " > /dev/null 2>&1")
                      .c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  status = std::system((binary + testing_files::kPaper + " --video-seeds 3 --out " + cli.string() +
                        " 2>&1 | grep -q 'video: rendered videos need --backend mujoco'")
                           .c_str());
  EXPECT_EQ(status, 0);
  EXPECT_FALSE(std::filesystem::exists(cli / "episodes.csv"));
}

}  // namespace
}  // namespace ecaif::bench
