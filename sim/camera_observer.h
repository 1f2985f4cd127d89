#pragma once

// Object observations from rendered images (docs/models.md, "The camera observer"): each camera
// of the cell renders the state through OSMesa (sim/render.h), every object is found in the RGB
// image by its colour (FindColourBlob), the centre of its blob is back-projected onto the plane
// it rests on (BackProjectToPlane: the table top raised by the object's half height, or the
// height of the tool of the hand that holds it), the cameras that see an object average their
// estimates, and the estimate falls on a grid point by the ground-truth observer's rule
// (sim/observer.h). Hands are observed as Discretize observes them: a robot knows its joints.
// Everything here is deterministic: one state renders one image and gives one observation.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "sim/observer.h"
#include "sim/render.h"
#include "sim/simulation.h"

namespace ecaif::sim {

// A pinhole camera as MuJoCo renders it: the image plane in front of the optical centre, square
// pixels, the principal point at the image centre and the vertical field of view fovy; the
// horizontal one follows from the aspect ratio width / height.
//
// Pixel coordinates (u, v) are continuous: u to the right from the left edge, v down from the
// top edge (rows top to bottom, as sim::Image stores them), so that pixel (i, j) (column i, row
// j) covers [i, i + 1) x [j, j + 1) and its centre is (i + 0.5, j + 0.5).
struct CameraModel {
  // Name of the camera in the model (<camera name="...">).
  std::string name;
  // Optical centre in the world frame W, m.
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  // Orientation of the camera frame C in W; its columns are C's axes in W: x to the image's
  // right, y to the image's top, z backwards (the camera looks along -z), MuJoCo's convention.
  // A rotation matrix (orthonormal, determinant 1).
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();
  // Vertical field of view, degrees, in (0, 180).
  double fovy = 45.0;
  // Image size, pixels, each > 0.
  int width = 640;
  int height = 480;

  // Focal length in pixels: (height / 2) / tan(fovy / 2).
  double FocalPixels() const;
};

// The orientation (CameraModel::R_WC) of a camera at `position` that looks at `look_at` (both W,
// m) with the image's top towards +z of W: x = forward x z_W, normalised, y = x x forward, z =
// -forward. A camera that looks straight down (or up) has x = +x of W. Throws
// std::invalid_argument when the two points coincide (closer than 1e-9 m).
Eigen::Matrix3d LookAtRotation(const Eigen::Vector3d& position, const Eigen::Vector3d& look_at);

// The camera named `name` of a model as its data places it (the kinematics of `data` must be
// current: cam_xpos and cam_xmat are read), with the model's fovy and an image of width x
// height pixels. Throws SimError when the model has no such camera, std::invalid_argument for a
// non-positive size.
CameraModel CameraFromModel(const mjModel& model, const mjData& data, const std::string& name,
                            int width, int height);

// The pixel coordinates (see CameraModel) where the point p_W (W, m) appears, or nullopt when it
// lies behind the camera or on its focal plane (camera z >= -1e-12 m). The result may lie
// outside the image.
std::optional<Eigen::Vector2d> ProjectToPixel(const CameraModel& camera,
                                              const Eigen::Vector3d& p_W);

// The point (W, m) where the ray through pixel coordinates `pixel` meets the horizontal plane
// z = plane_z (W, m), or nullopt when the ray is parallel to it (|direction z| < 1e-12) or meets
// it behind the camera. Inverse of ProjectToPixel for points on that plane.
std::optional<Eigen::Vector3d> BackProjectToPlane(const CameraModel& camera,
                                                  const Eigen::Vector2d& pixel, double plane_z);

// Hue (degrees, [0, 360); 0 for a grey), chroma (max - min) and value (max) of an RGB colour with
// channels in [0, 1].
struct HueChroma {
  double hue = 0.0;
  double chroma = 0.0;
  double value = 0.0;
};
HueChroma ToHueChroma(double r, double g, double b);

// How a pixel matches an object's colour. Lighting scales a surface's colour (shading, shadows)
// and adds white to it (ambient and specular light): both keep its hue, scaling keeps its
// saturation chroma / value, added white lowers it. A pixel matches a target colour when
//   - its hue lies within hue_tolerance of the target's (circular distance, degrees),
//   - its saturation (chroma / value) is at least min_saturation_fraction times the target's, and
//   - its chroma is at least min_chroma (in [0, 1] units of a channel): darker pixels have no
//     reliable hue.
// The defaults tell the paper's red cube (hue 2 degrees) from the table (32), the grid markers
// (38), the UR5e's blue (207), a blue box (224) and the robots' greys and whites, on the renders
// of models/scene.xml's lights (tests/worlds/camera_observer_test.cc). Objects should differ in hue
// by more than twice hue_tolerance.
struct ColourSegmentation {
  // Degrees, in (0, 180].
  double hue_tolerance = 12.0;
  // In [0, 1].
  double min_saturation_fraction = 0.5;
  // In [0, 1].
  double min_chroma = 0.08;
  // Fewest pixels of a blob that counts as seeing the object (>= 1); smaller blobs are none.
  int min_pixels = 6;
};

// True when the 8-bit pixel (r, g, b) matches `target` (RGB in [0, 1]) by the rules of
// ColourSegmentation. A grey target (chroma < 1e-6) matches nothing.
bool MatchesColour(std::uint8_t r, std::uint8_t g, std::uint8_t b,
                   const std::array<double, 3>& target, const ColourSegmentation& segmentation);

// A connected region of matching pixels.
struct ColourBlob {
  // Number of pixels, >= 1.
  int pixels = 0;
  // Mean of the pixels' centres, in pixel coordinates (CameraModel).
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  // Bounding box of the pixels: columns min_u..max_u and rows min_v..max_v (inclusive).
  int min_u = 0;
  int min_v = 0;
  int max_u = 0;
  int max_v = 0;
};

// The largest 4-connected region of pixels of `image` that match `target` (RGB in [0, 1]),
// the first in row-major order of its first pixel on a tie; nullopt when it has fewer than
// segmentation.min_pixels pixels (or none matches). Throws std::invalid_argument for an image
// whose buffer does not hold width * height * 3 bytes.
std::optional<ColourBlob> FindColourBlob(const Image& image, const std::array<double, 3>& target,
                                         const ColourSegmentation& segmentation);
// The same with `scratch` as its working memory (resized as needed), so that repeated calls do
// not allocate.
std::optional<ColourBlob> FindColourBlob(const Image& image, const std::array<double, 3>& target,
                                         const ColourSegmentation& segmentation,
                                         std::vector<std::uint8_t>* scratch);

// One object seen by one camera.
struct CameraDetection {
  // Index of the camera (CameraObserver::cameras) and of the object (snapshot order).
  int camera = -1;
  int object = -1;
  // Its blob in that camera's image.
  ColourBlob blob;
  // Height (W, m) of the plane the blob's centroid was back-projected onto, and the point there.
  double plane_z = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

// What the cameras saw of the objects in one state.
struct CameraEstimates {
  // Per object (snapshot order): the mean x-y (W, m) of the back-projected points of the
  // cameras that see it, or nullopt when none does.
  std::vector<std::optional<Eigen::Vector2d>> objects;
  // Every detection, by camera, then by object.
  std::vector<CameraDetection> detections;
};

// Settings of a CameraObserver.
struct CameraObserverOptions {
  // How pixels match an object's colour.
  ColourSegmentation segmentation;
  // Whether the renders leave out every site (the grid markers above all), so that they do not
  // confuse the segmentation. On by default.
  bool hide_sites = true;
  // What the renders draw beyond geometry and lighting (sim::RenderQuality): by default no
  // shadows and no multisampling, which the segmentation does not need, and the round shapes
  // (the robots' capsules and cylinders) at 12 slices and 6 stacks instead of the model's 28 and
  // 16, half of what remained of a render's time (docs/performance.md, "The camera observer").
  // A coarser outline moves a round link's silhouette inwards by up to 3.4 % of its radius: it
  // can uncover a sliver of an object the link hides, on the paper's grid never a blob (fewer
  // pixels than ColourSegmentation::min_pixels) and never another observation.
  RenderQuality quality{false, 0, 12, 6};
  // Geoms (by name) the renders leave out (sim::Renderer::set_hidden_geoms; a name the model
  // lacks is ignored). By default the scene's floor (models/scene.xml), half of a render's time
  // (docs/performance.md, "The camera observer"): it lies below the table and everything on it
  // and matches no object's colour, so without shadows and reflections its pixels, now the
  // black background's, are the only ones that change, and no match does. An object below the
  // floor's top would be seen through it.
  std::vector<std::string> hidden_geoms{"floor"};
};

// The object observer of a set of cameras of one model. It renders through one sim::Renderer
// per distinct image size, made at the first render and used on the calling thread (OSMesa);
// the model must outlive it. Movable, not copyable.
class CameraObserver {
 public:
  // `cameras`: at least one, each with a name of a camera of `model`, positive size within the
  // model's offscreen buffer (checked when it first renders: SimError). `object_rgb`: the colour
  // (RGB in [0, 1]) of each object, in snapshot order; `object_half_heights`: half the height of
  // each (m, >= 0), the same length. Throws std::invalid_argument for no camera, lists of
  // different lengths, a grey object colour (chroma < 0.05) or invalid segmentation settings,
  // SimError for a camera the model lacks.
  CameraObserver(const mjModel& model, std::vector<CameraModel> cameras,
                 std::vector<std::array<double, 3>> object_rgb,
                 std::vector<double> object_half_heights,
                 const CameraObserverOptions& options = CameraObserverOptions());
  ~CameraObserver();
  CameraObserver(CameraObserver&&) noexcept;
  CameraObserver& operator=(CameraObserver&&) noexcept;
  CameraObserver(const CameraObserver&) = delete;
  CameraObserver& operator=(const CameraObserver&) = delete;

  // The cameras, in the order given.
  const std::vector<CameraModel>& cameras() const;

  // Renders camera `camera` (an index of cameras()) of `data` (kinematics current), with the
  // sites and geoms hidden that the options say. Throws std::out_of_range for a bad index.
  Image Render(const mjData& data, int camera);

  // How far (m) below the tool site of hand h the centre of object o lies while h holds it in a
  // top-down grasp: depths[h][o] (hands in snapshot order). For slide fingers, whose pads are
  // level with the tool site, that is the robot's grasp height minus the object's half height.
  // Hands without an entry (the default: none) hold objects at their tool's height.
  void set_held_depths(std::vector<std::vector<double>> depths);

  // Renders every camera and finds every object in each image (FindColourBlob). The centroid of
  // a blob is back-projected onto z = table_z + the object's half height, or, for an object a
  // hand of `snapshot` holds, onto the height of that hand's tool site less the held depth
  // (set_held_depths: a robot knows where its gripper is and that it holds something); each
  // object's estimate is the mean of its cameras' points.
  // `snapshot` is the snapshot of `data` with one entry per object.
  // Throws std::invalid_argument when the snapshot has a different number of objects.
  CameraEstimates Estimate(const mjData& data, const WorldSnapshot& snapshot, double table_z);

  // The grid observation of `estimates` (from Estimate of the same snapshot): each object at the
  // nearest point within max(options.tolerance, options.object_radius) of its estimate (none
  // without an estimate), off-centre by options.centre_tolerance when no hand holds it; each hand
  // as Discretize observes it (noise off: options.noise_std must be 0). Throws
  // std::invalid_argument as Discretize does, or for options.noise_std > 0 or an estimate list
  // of the wrong size.
  static GridObservation DiscretizeEstimates(const CameraEstimates& estimates,
                                             const WorldSnapshot& snapshot,
                                             const std::vector<GridPoint>& grid,
                                             const std::vector<HandGridInfo>& hand_info,
                                             const ObserverOptions& options);

  // Estimate with options.table_z, then DiscretizeEstimates.
  GridObservation Observe(const mjData& data, const WorldSnapshot& snapshot,
                          const std::vector<GridPoint>& grid,
                          const std::vector<HandGridInfo>& hand_info,
                          const ObserverOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecaif::sim
