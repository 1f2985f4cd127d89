// manifest.json: the request that --resume reads back is the one the batch wrote, and a field
// that does not read back is an error naming the file and the field.

#include "bench/output/manifest.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/output/output_files.h"
#include "tests/bench/run_folders.h"
#include "tests/bench/test_files.h"

namespace ecaif::bench {
namespace {

using run_folders::FreshDir;

// A request with every field away from its default.
BatchRequest UnusualRequest() {
  BatchRequest request;
  request.scenario_path = testing_files::kPaper;
  request.overrides = {"agent.gamma=4"};
  request.cases = {"S1b", "S1a"};
  request.agents = {{"aif", ""}};
  request.backend = "symbolic";
  request.first_seed = 7;
  request.seeds = 3;
  request.threads = 2;
  request.shard = {2, 3};
  request.episode_time_limit_s = 5.5;
  request.video_seeds = 3;
  return request;
}

// Writes the manifest of `request`'s batch into a new folder `name` and returns the folder.
std::filesystem::path WriteManifest(const BatchRequest& request, const std::string& name) {
  std::filesystem::path dir = FreshDir(name);
  std::filesystem::create_directories(dir);
  const BatchInfo info = ResolveBatch(request);
  ManifestCounts counts;
  counts.status = "running";
  WriteFileAtomically(dir / "manifest.json", ManifestJson(info, nullptr, counts, "yaml"));
  return dir;
}

TEST(ManifestTest, TheRequestReadsBackAsItWasWritten) {
  const BatchRequest request = UnusualRequest();
  const std::filesystem::path dir = WriteManifest(request, "ecaif_manifest_round_trip");
  const RunManifest manifest = ReadRunManifest(dir);
  EXPECT_EQ(manifest.status, "running");
  const BatchRequest& back = manifest.request;
  EXPECT_EQ(back.scenario_path, std::filesystem::absolute(request.scenario_path).string());
  EXPECT_EQ(back.overrides, request.overrides);
  EXPECT_EQ(back.cases, request.cases);
  EXPECT_EQ(back.agents, request.agents);
  EXPECT_EQ(back.backend, request.backend);
  EXPECT_EQ(back.first_seed, request.first_seed);
  EXPECT_EQ(back.seeds, request.seeds);
  EXPECT_EQ(back.threads, request.threads);
  EXPECT_EQ(ShardText(back.shard), "2/3");
  EXPECT_EQ(back.sweep_path, "");
  EXPECT_EQ(back.episode_time_limit_s, request.episode_time_limit_s);
  EXPECT_EQ(back.frames, request.frames);
  EXPECT_EQ(back.video, request.video);
  EXPECT_EQ(back.video_seeds, 3);
  EXPECT_EQ(back.out_dir, dir.string());
}

TEST(ManifestTest, AManifestFromBeforeVideosReadsWithoutThem) {
  const std::filesystem::path dir = WriteManifest(UnusualRequest(), "ecaif_manifest_no_video");
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(ReadFileText(dir / "manifest.json"));
  ASSERT_EQ(json["request"].erase("video"), 1u);
  ASSERT_EQ(json["request"].erase("video_seeds"), 1u);
  WriteFileAtomically(dir / "manifest.json", json.dump(2));
  const RunManifest manifest = ReadRunManifest(dir);
  EXPECT_FALSE(manifest.request.video);
  EXPECT_EQ(manifest.request.video_seeds, 1);
}

TEST(ManifestTest, AnUnknownAgentIsAnErrorNotEcaif) {
  const std::filesystem::path dir = WriteManifest(UnusualRequest(), "ecaif_manifest_bad_agent");
  std::string text = ReadFileText(dir / "manifest.json");
  const std::string agents = "\"agents\": [\n      \"aif\"\n    ]";
  const std::size_t at = text.rfind(agents);  // the request's list, after the top-level one
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, agents.size(), "\"agents\": [\"kuka\"]");
  WriteFileAtomically(dir / "manifest.json", text);
  try {
    ReadRunManifest(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "manifest.json").string() +
                                         ": request.agents: expected an agent name (ecaif, aif, "
                                         "aif_every_robot, optimal) or NAME=exec:COMMAND, "
                                         "found 'kuka'");
  }
}

}  // namespace
}  // namespace ecaif::bench
