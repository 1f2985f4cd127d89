// The camera observer's pure parts (sim/camera_observer.h), without a cell or a render: the
// camera model (the look-at rotation, projection and back-projection) and the colour
// segmentation of images. The observer on renders of the assembled cell is in
// camera_observer_test.cc.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "sim/camera_observer.h"
#include "sim/render.h"

namespace ecaif::sim {
namespace {

// --- the camera model: pure ------------------------------------------------------------------

CameraModel ObliqueCamera() {
  CameraModel camera;
  camera.name = "oblique";
  camera.p_WC = Eigen::Vector3d(0.3, -1.1, 0.9);
  camera.R_WC = LookAtRotation(camera.p_WC, Eigen::Vector3d(-0.1, 0.1, 0.0));
  camera.fovy = 50.0;
  camera.width = 640;
  camera.height = 480;
  return camera;
}

TEST(CameraModelTest, LookAtRotationIsARotationLookingAtThePoint) {
  const Eigen::Matrix3d down = LookAtRotation({0.1, 0.2, 1.4}, {0.1, 0.2, 0.0});
  EXPECT_TRUE(down.isApprox(Eigen::Matrix3d::Identity(), 1e-12)) << down;
  const Eigen::Vector3d position(0.3, -1.1, 0.9);
  const Eigen::Vector3d look_at(-0.1, 0.1, 0.0);
  const Eigen::Matrix3d R = LookAtRotation(position, look_at);
  EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // -z looks at the point, x is horizontal, y points up
  EXPECT_TRUE((-R.col(2)).isApprox((look_at - position).normalized(), 1e-12));
  EXPECT_NEAR(R(2, 0), 0.0, 1e-12);
  EXPECT_GT(R(2, 1), 0.0);
  EXPECT_THROW(LookAtRotation(position, position), std::invalid_argument);
}

TEST(CameraModelTest, ProjectionAndBackProjectionAreInverseOnAPlane) {
  const CameraModel camera = ObliqueCamera();
  // the point looked at is the image centre
  const std::optional<Eigen::Vector2d> centre =
      ProjectToPixel(camera, Eigen::Vector3d(-0.1, 0.1, 0.0));
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 320.0, 1e-9);
  EXPECT_NEAR(centre->y(), 240.0, 1e-9);
  // pixels to the plane and back
  for (double u = 0.5; u < 640; u += 91.3) {
    for (double v = 0.5; v < 480; v += 67.9) {
      const std::optional<Eigen::Vector3d> p = BackProjectToPlane(camera, {u, v}, 0.01);
      ASSERT_TRUE(p) << u << " " << v;
      EXPECT_DOUBLE_EQ(p->z(), 0.01);
      const std::optional<Eigen::Vector2d> back = ProjectToPixel(camera, *p);
      ASSERT_TRUE(back);
      EXPECT_NEAR(back->x(), u, 1e-8);
      EXPECT_NEAR(back->y(), v, 1e-8);
    }
  }
  // points of the plane to pixels and back
  for (double x = -0.5; x <= 0.3; x += 0.1) {
    for (double y = -0.2; y <= 0.3; y += 0.1) {
      const std::optional<Eigen::Vector2d> pixel = ProjectToPixel(camera, {x, y, 0.01});
      ASSERT_TRUE(pixel);
      const std::optional<Eigen::Vector3d> p = BackProjectToPlane(camera, *pixel, 0.01);
      ASSERT_TRUE(p);
      EXPECT_NEAR(p->x(), x, 1e-9);
      EXPECT_NEAR(p->y(), y, 1e-9);
    }
  }
  // the image's top is farther away: v decreases along +y of W for this camera
  EXPECT_LT(ProjectToPixel(camera, {0.0, 0.3, 0.0})->y(),
            ProjectToPixel(camera, {0.0, 0.0, 0.0})->y());
  EXPECT_GT(ProjectToPixel(camera, {0.2, 0.1, 0.0})->x(),
            ProjectToPixel(camera, {0.0, 0.1, 0.0})->x());
  // behind the camera, and a plane above it that the ray meets behind
  EXPECT_FALSE(ProjectToPixel(camera, Eigen::Vector3d(0.3, -1.5, 1.2)));
  EXPECT_FALSE(BackProjectToPlane(camera, {320, 240}, 2.0));
  // a ray parallel to the plane: a camera looking horizontally, the horizon row
  CameraModel level = camera;
  level.R_WC = LookAtRotation(camera.p_WC, camera.p_WC + Eigen::Vector3d(0, 1, 0));
  EXPECT_FALSE(BackProjectToPlane(level, {320, 240}, 0.0));
  EXPECT_NEAR(level.FocalPixels(), 240.0 / std::tan(25.0 * M_PI / 180.0), 1e-9);
}

// --- colour segmentation ---------------------------------------------------------------------

const std::array<double, 3> kRed{0.85, 0.12, 0.10};
const std::array<double, 3> kBlue{0.10, 0.30, 0.85};

TEST(ColourSegmentationTest, HueAndChroma) {
  const HueChroma red = ToHueChroma(0.85, 0.12, 0.10);
  EXPECT_NEAR(red.hue, 60.0 * 0.02 / 0.75, 1e-12);
  EXPECT_NEAR(red.chroma, 0.75, 1e-12);
  EXPECT_NEAR(ToHueChroma(0.1, 0.3, 0.85).hue, 60.0 * (4.0 - 0.2 / 0.75), 1e-12);
  EXPECT_NEAR(ToHueChroma(0.2, 0.9, 0.2).hue, 120.0, 1e-12);
  EXPECT_NEAR(ToHueChroma(0.9, 0.1, 0.3).hue, 345.0, 1e-12);
  EXPECT_EQ(ToHueChroma(0.5, 0.5, 0.5).chroma, 0.0);
}

TEST(ColourSegmentationTest, MatchesShadedColoursOnly) {
  const ColourSegmentation s;
  auto match = [&](double r, double g, double b, const std::array<double, 3>& target) {
    return MatchesColour(static_cast<std::uint8_t>(std::lround(255 * r)),
                         static_cast<std::uint8_t>(std::lround(255 * g)),
                         static_cast<std::uint8_t>(std::lround(255 * b)), target, s);
  };
  EXPECT_TRUE(match(0.85, 0.12, 0.10, kRed));
  // shading scales it, ambient and specular light add white
  EXPECT_TRUE(match(0.42, 0.06, 0.05, kRed));
  EXPECT_TRUE(match(0.95, 0.42, 0.40, kRed));
  // too dark to have a hue, too washed out, other hues
  EXPECT_FALSE(match(0.08, 0.01, 0.01, kRed));
  EXPECT_FALSE(match(0.95, 0.80, 0.78, kRed));
  EXPECT_FALSE(match(0.62, 0.50, 0.36, kRed)) << "table";
  EXPECT_FALSE(match(0.90, 0.60, 0.10, kRed)) << "grid marker";
  EXPECT_FALSE(match(0.5, 0.5, 0.5, kRed)) << "grey";
  EXPECT_TRUE(match(0.10, 0.30, 0.85, kBlue));
  EXPECT_FALSE(match(0.25, 0.55, 0.80, kBlue)) << "UR5e blue";
  EXPECT_FALSE(match(0.85, 0.12, 0.10, kBlue));
  // a grey target has no hue
  EXPECT_FALSE(MatchesColour(128, 128, 128, {0.5, 0.5, 0.5}, s));
}

Image Blank(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.assign(static_cast<std::size_t>(width) * height * 3, 100);
  return image;
}

void Paint(Image* image, int u0, int v0, int u1, int v1) {
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      std::uint8_t* p = image->rgb.data() + 3 * (static_cast<std::size_t>(v) * image->width + u);
      p[0] = 217;
      p[1] = 31;
      p[2] = 26;
    }
  }
}

TEST(ColourSegmentationTest, FindsTheLargestBlobAndItsCentroid) {
  Image image = Blank(40, 30);
  ColourSegmentation s;
  EXPECT_FALSE(FindColourBlob(image, kRed, s));
  Paint(&image, 2, 3, 4, 5);      // 9 pixels
  Paint(&image, 20, 10, 27, 13);  // 32 pixels, centroid (24, 12)
  const std::optional<ColourBlob> blob = FindColourBlob(image, kRed, s);
  ASSERT_TRUE(blob);
  EXPECT_EQ(blob->pixels, 32);
  EXPECT_NEAR(blob->centroid.x(), 24.0, 1e-12);
  EXPECT_NEAR(blob->centroid.y(), 12.0, 1e-12);
  EXPECT_EQ(blob->min_u, 20);
  EXPECT_EQ(blob->max_u, 27);
  EXPECT_EQ(blob->min_v, 10);
  EXPECT_EQ(blob->max_v, 13);
  // diagonal neighbours are not connected
  Image diagonal = Blank(10, 10);
  for (int i = 0; i < 8; ++i) Paint(&diagonal, i, i, i, i);
  s.min_pixels = 2;
  EXPECT_FALSE(FindColourBlob(diagonal, kRed, s));
  s.min_pixels = 1;
  ASSERT_TRUE(FindColourBlob(diagonal, kRed, s));
  EXPECT_EQ(FindColourBlob(diagonal, kRed, s)->pixels, 1);
  // too few pixels
  s.min_pixels = 33;
  EXPECT_FALSE(FindColourBlob(image, kRed, s));
  image.rgb.pop_back();
  EXPECT_THROW(FindColourBlob(image, kRed, s), std::invalid_argument);
}

}  // namespace
}  // namespace ecaif::sim
