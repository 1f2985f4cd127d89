#include "bench/cli/doctor_command.h"

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace ecaif::bench {
namespace {

// Returns the check named `name`; fails the test and returns an empty check when there is none.
DoctorCheck Find(const std::vector<DoctorCheck>& checks, const std::string& name) {
  const auto found = std::find_if(checks.begin(), checks.end(),
                                  [&](const DoctorCheck& check) { return check.name == name; });
  if (found == checks.end()) {
    ADD_FAILURE() << "no check named " << name;
    return {};
  }
  return *found;
}

TEST(DoctorTest, EveryCheckIsThereOnceByName) {
  const std::vector<DoctorCheck> checks = RunDoctor("scenarios/data/paper.yaml");
  std::vector<std::string> names;
  names.reserve(checks.size());
  for (const DoctorCheck& check : checks) names.push_back(check.name);
  EXPECT_EQ(names, (std::vector<std::string>{"version", "mujoco", "scene", "osmesa", "ompl",
                                             "video", "threads"}));
}

TEST(DoctorTest, ChecksReportWhatThisBuildLinks) {
  const std::vector<DoctorCheck> checks = RunDoctor("scenarios/data/paper.yaml");
  const DoctorCheck version = Find(checks, "version");
  EXPECT_TRUE(version.ok);
  EXPECT_EQ(version.detail, std::string("ecaif ") + ECAIF_VERSION);
  const DoctorCheck mujoco = Find(checks, "mujoco");
  EXPECT_TRUE(mujoco.ok) << mujoco.detail;
  EXPECT_EQ(mujoco.detail, "MuJoCo " + std::to_string(mj_version() / 100) + "." +
                               std::to_string(mj_version() / 10 % 10) + "." +
                               std::to_string(mj_version() % 10));
  const DoctorCheck scene = Find(checks, "scene");
  EXPECT_TRUE(scene.ok) << scene.detail;
  EXPECT_EQ(scene.detail.rfind("the cell of scenarios/data/paper.yaml: ", 0), 0u) << scene.detail;
  EXPECT_TRUE(Find(checks, "ompl").ok);
  // the video encoder of Debian's FFmpeg (scripts/setup installs it)
  const DoctorCheck video = Find(checks, "video");
  EXPECT_TRUE(video.ok) << video.detail;
  EXPECT_EQ(video.detail.rfind("H.264 encoder libx264 (libavcodec ", 0), 0u) << video.detail;
  // the machine's own answers: threads pass exactly when the hardware reports them, and a
  // rendering failure (no OSMesa) says why
  EXPECT_EQ(Find(checks, "threads").ok, std::thread::hardware_concurrency() > 0);
  const DoctorCheck osmesa = Find(checks, "osmesa");
  if (osmesa.ok) {
    EXPECT_EQ(osmesa.detail.rfind("rendered 320x240 from camera 'overhead' in ", 0), 0u)
        << osmesa.detail;
  } else {
    EXPECT_FALSE(osmesa.detail.empty());
  }
}

TEST(DoctorTest, AMissingSceneFailsItsChecksWithoutThrowing) {
  const std::vector<DoctorCheck> checks = RunDoctor("/nonexistent/scenario.yaml");
  const DoctorCheck scene = Find(checks, "scene");
  EXPECT_FALSE(scene.ok);
  EXPECT_NE(scene.detail.find("/nonexistent/scenario.yaml"), std::string::npos) << scene.detail;
  const DoctorCheck osmesa = Find(checks, "osmesa");
  EXPECT_FALSE(osmesa.ok);
  EXPECT_EQ(osmesa.detail, "needs the scene");
  EXPECT_TRUE(Find(checks, "ompl").ok);
  // the video encoder of Debian's FFmpeg (scripts/setup installs it)
  const DoctorCheck video = Find(checks, "video");
  EXPECT_TRUE(video.ok) << video.detail;
  EXPECT_EQ(video.detail.rfind("H.264 encoder libx264 (libavcodec ", 0), 0u) << video.detail;
  EXPECT_TRUE(Find(checks, "version").ok);
}

}  // namespace
}  // namespace ecaif::bench
