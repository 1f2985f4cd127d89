#include "sim/render.h"

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "sim/simulation.h"
#include "tests/sim/mujoco_fixture.h"
#include "tests/sim/test_cell.h"

namespace ecaif::sim {
namespace {

using RenderTest = MujocoTest;

// Number of pixels whose colour is near `rgb` (each channel within 40 of 255-scaled rgb).
int CountNear(const Image& image, int r, int g, int b) {
  int count = 0;
  for (size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
    if (std::abs(image.rgb[i] - r) < 40 && std::abs(image.rgb[i + 1] - g) < 40 &&
        std::abs(image.rgb[i + 2] - b) < 40) {
      ++count;
    }
  }
  return count;
}

TEST_F(RenderTest, OverheadFrameShowsTableRobotsAndObject) {
  const TestCell cell = LoadTestCell();
  const Simulation& simulation = *cell.simulation;
  Renderer renderer(simulation.model(), 640, 480);
  const Image image = renderer.Render(simulation.data(), "overhead");
  ASSERT_EQ(image.rgb.size(), 640u * 480u * 3u);
  // table (wood), UR5e (blue joints), COBOTTA (white) and the red box are all in view
  EXPECT_GT(CountNear(image, 158, 128, 92), 8000) << "table";
  EXPECT_GT(CountNear(image, 64, 140, 204), 300) << "UR5e blue";
  EXPECT_GT(CountNear(image, 235, 235, 230), 300) << "COBOTTA white";
  EXPECT_GT(CountNear(image, 217, 31, 26), 10) << "object red";  // the 40 mm box: about 19
  const std::filesystem::path png = std::filesystem::temp_directory_path() / "ecaif_render.png";
  WritePng(png, image);
  if (const char* out = std::getenv("ECAIF_RENDER_OUT")) WritePng(out, image);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  EXPECT_THROW(renderer.Render(simulation.data(), "no_such_camera"), SimError);
}

// The tessellation of the round shapes (RenderQuality::slices and stacks): -1 is the model's
// <visual><quality numslices/numstacks>, fewer segments draw other pixels, and too few for MuJoCo
// to build a shape are refused.
TEST_F(RenderTest, TessellationIsTheModelsUnlessGivenAndChecked) {
  const TestCell cell = LoadTestCell();
  const Simulation& simulation = *cell.simulation;
  const mjModel& model = simulation.model();
  RenderQuality model_quality;
  model_quality.slices = model.vis.quality.numslices;
  model_quality.stacks = model.vis.quality.numstacks;
  RenderQuality coarse;
  coarse.slices = 3;
  coarse.stacks = 2;
  const Image by_default = Renderer(model, 320, 240).Render(simulation.data(), "overhead");
  const Image explicit_model =
      Renderer(model, 320, 240, model_quality).Render(simulation.data(), "overhead");
  const Image coarsest = Renderer(model, 320, 240, coarse).Render(simulation.data(), "overhead");
  EXPECT_EQ(by_default.rgb, explicit_model.rgb);
  EXPECT_NE(by_default.rgb, coarsest.rgb);
  for (const auto& [slices, stacks] : {std::pair{2, -1}, std::pair{0, -1}, std::pair{-2, -1},
                                       std::pair{-1, 1}, std::pair{-1, 0}, std::pair{-1, -3}}) {
    RenderQuality bad;
    bad.slices = slices;
    bad.stacks = stacks;
    try {
      Renderer renderer(model, 320, 240, bad);
      ADD_FAILURE() << "slices " << slices << ", stacks " << stacks << " accepted";
    } catch (const SimError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(slices != -1 ? "slices" : "stacks"), std::string::npos) << what;
      EXPECT_NE(what.find(std::to_string(slices != -1 ? slices : stacks)), std::string::npos)
          << what;
    }
  }
}

}  // namespace
}  // namespace ecaif::sim
