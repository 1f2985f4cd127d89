#include "sim/camera_observer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace ecaif::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double ToRadians(double degrees) { return degrees * kPi / 180.0; }

void CheckSegmentation(const ColourSegmentation& s) {
  if (!(s.hue_tolerance > 0.0 && s.hue_tolerance <= 180.0) ||
      !(s.min_saturation_fraction >= 0.0 && s.min_saturation_fraction <= 1.0) ||
      !(s.min_chroma >= 0.0 && s.min_chroma <= 1.0) || s.min_pixels < 1) {
    throw std::invalid_argument(
        "ColourSegmentation: expected hue_tolerance in (0, 180], min_saturation_fraction and "
        "min_chroma in [0, 1] and min_pixels >= 1");
  }
}

}  // namespace

double CameraModel::FocalPixels() const {
  return 0.5 * static_cast<double>(height) / std::tan(0.5 * ToRadians(fovy));
}

Eigen::Matrix3d LookAtRotation(const Eigen::Vector3d& position, const Eigen::Vector3d& look_at) {
  const Eigen::Vector3d offset = look_at - position;
  if (offset.norm() < 1e-9) {
    throw std::invalid_argument("LookAtRotation: the camera's position and look_at coincide");
  }
  const Eigen::Vector3d forward = offset.normalized();
  Eigen::Vector3d x = forward.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) {
    x = Eigen::Vector3d::UnitX();
  } else {
    x.normalize();
  }
  const Eigen::Vector3d y = x.cross(forward).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = -forward;
  return R;
}

CameraModel CameraFromModel(const mjModel& model, const mjData& data, const std::string& name,
                            int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("CameraFromModel: expected a positive image size, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  const int id = mj_name2id(&model, mjOBJ_CAMERA, name.c_str());
  if (id < 0) throw SimError("no camera '" + name + "' in the model");
  CameraModel camera;
  camera.name = name;
  camera.p_WC =
      Eigen::Vector3d(data.cam_xpos[3 * id], data.cam_xpos[3 * id + 1], data.cam_xpos[3 * id + 2]);
  // cam_xmat is row-major: its columns are the camera's axes in W
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) camera.R_WC(i, j) = data.cam_xmat[9 * id + 3 * i + j];
  }
  camera.fovy = model.cam_fovy[id];
  camera.width = width;
  camera.height = height;
  return camera;
}

std::optional<Eigen::Vector2d> ProjectToPixel(const CameraModel& camera,
                                              const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = camera.R_WC.transpose() * (p_W - camera.p_WC);
  if (p_C.z() >= -1e-12) return std::nullopt;
  const double f = camera.FocalPixels();
  const double depth = -p_C.z();
  return Eigen::Vector2d(0.5 * camera.width + f * p_C.x() / depth,
                         0.5 * camera.height - f * p_C.y() / depth);
}

std::optional<Eigen::Vector3d> BackProjectToPlane(const CameraModel& camera,
                                                  const Eigen::Vector2d& pixel, double plane_z) {
  const double f = camera.FocalPixels();
  const Eigen::Vector3d d_C((pixel.x() - 0.5 * camera.width) / f,
                            -(pixel.y() - 0.5 * camera.height) / f, -1.0);
  const Eigen::Vector3d d_W = camera.R_WC * d_C;
  if (std::abs(d_W.z()) < 1e-12) return std::nullopt;
  const double t = (plane_z - camera.p_WC.z()) / d_W.z();
  if (!(t > 0.0)) return std::nullopt;
  Eigen::Vector3d p = camera.p_WC + t * d_W;
  p.z() = plane_z;
  return p;
}

HueChroma ToHueChroma(double r, double g, double b) {
  const double max = std::max({r, g, b});
  const double min = std::min({r, g, b});
  HueChroma hc;
  hc.chroma = max - min;
  hc.value = max;
  if (hc.chroma <= 0.0) return hc;
  double hue = 0.0;
  if (max == r) {
    hue = std::fmod((g - b) / hc.chroma, 6.0);
  } else if (max == g) {
    hue = (b - r) / hc.chroma + 2.0;
  } else {
    hue = (r - g) / hc.chroma + 4.0;
  }
  hue *= 60.0;
  if (hue < 0.0) hue += 360.0;
  hc.hue = hue;
  return hc;
}

namespace {

// MatchesColour's test with what depends on the target alone worked out once: the same
// arithmetic, so the same answer, and the hue (the dearest part) only of a pixel that passes
// the chroma and saturation tests.
class ColourMatcher {
 public:
  ColourMatcher(const std::array<double, 3>& target, const ColourSegmentation& segmentation)
      : segmentation_(segmentation), want_(ToHueChroma(target[0], target[1], target[2])) {
    grey_ = want_.chroma < 1e-6;
    if (!grey_) min_saturation_ = segmentation.min_saturation_fraction * (want_.chroma / want_.value);
  }

  bool operator()(std::uint8_t r8, std::uint8_t g8, std::uint8_t b8) const {
    if (grey_) return false;
    const std::array<double, 256>& channel = Channels();
    const double r = channel[r8];
    const double g = channel[g8];
    const double b = channel[b8];
    // ToHueChroma's chroma and value
    const double value = std::max({r, g, b});
    const double chroma = value - std::min({r, g, b});
    if (chroma < segmentation_.min_chroma || chroma <= 0.0) return false;
    if (chroma / value < min_saturation_) return false;
    const HueChroma have = ToHueChroma(r, g, b);
    double distance = std::abs(have.hue - want_.hue);
    distance = std::min(distance, 360.0 - distance);
    return distance <= segmentation_.hue_tolerance;
  }

 private:
  ColourSegmentation segmentation_;
  HueChroma want_;
  bool grey_ = false;
  double min_saturation_ = 0.0;

  // k / 255.0 for every 8-bit k, as MatchesColour gives ToHueChroma a channel
  static const std::array<double, 256>& Channels() {
    static const std::array<double, 256> channels = [] {
      std::array<double, 256> c{};
      for (int k = 0; k < 256; ++k) c[static_cast<std::size_t>(k)] = k / 255.0;
      return c;
    }();
    return channels;
  }
};

}  // namespace

bool MatchesColour(std::uint8_t r, std::uint8_t g, std::uint8_t b,
                   const std::array<double, 3>& target, const ColourSegmentation& segmentation) {
  return ColourMatcher(target, segmentation)(r, g, b);
}

std::optional<ColourBlob> FindColourBlob(const Image& image, const std::array<double, 3>& target,
                                         const ColourSegmentation& segmentation) {
  std::vector<std::uint8_t> scratch;
  return FindColourBlob(image, target, segmentation, &scratch);
}

std::optional<ColourBlob> FindColourBlob(const Image& image, const std::array<double, 3>& target,
                                         const ColourSegmentation& segmentation,
                                         std::vector<std::uint8_t>* scratch) {
  const std::size_t size = static_cast<std::size_t>(std::max(image.width, 0)) *
                           static_cast<std::size_t>(std::max(image.height, 0));
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * size) {
    throw std::invalid_argument("FindColourBlob: the image buffer does not match its size");
  }
  std::vector<std::uint8_t>& match = *scratch;
  match.resize(size);
  const ColourMatcher matches(target, segmentation);
  const std::uint8_t* rgb = image.rgb.data();
  for (std::size_t i = 0; i < size; ++i) {
    match[i] = matches(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]) ? 1 : 0;
  }
  // 4-connected regions by flood fill, in row-major order of their first pixel
  std::vector<int> stack;
  std::optional<ColourBlob> best;
  const int w = image.width;
  for (std::size_t start = 0; start < size; ++start) {
    if (match[start] != 1) continue;
    ColourBlob blob;
    blob.min_u = w;
    blob.min_v = image.height;
    blob.max_u = -1;
    blob.max_v = -1;
    double sum_u = 0.0;
    double sum_v = 0.0;
    match[start] = 2;
    stack.assign(1, static_cast<int>(start));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int u = i % w;
      const int v = i / w;
      ++blob.pixels;
      sum_u += u + 0.5;
      sum_v += v + 0.5;
      blob.min_u = std::min(blob.min_u, u);
      blob.max_u = std::max(blob.max_u, u);
      blob.min_v = std::min(blob.min_v, v);
      blob.max_v = std::max(blob.max_v, v);
      const int neighbours[4] = {u > 0 ? i - 1 : -1, u + 1 < w ? i + 1 : -1, v > 0 ? i - w : -1,
                                 v + 1 < image.height ? i + w : -1};
      for (int n : neighbours) {
        if (n >= 0 && match[static_cast<std::size_t>(n)] == 1) {
          match[static_cast<std::size_t>(n)] = 2;
          stack.push_back(n);
        }
      }
    }
    blob.centroid = Eigen::Vector2d(sum_u / blob.pixels, sum_v / blob.pixels);
    if (!best || blob.pixels > best->pixels) best = blob;
  }
  if (!best || best->pixels < segmentation.min_pixels) return std::nullopt;
  return best;
}

struct CameraObserver::Impl {
  const mjModel* model = nullptr;
  std::vector<CameraModel> cameras;
  std::vector<std::array<double, 3>> object_rgb;
  std::vector<double> object_half_heights;
  CameraObserverOptions options;
  std::vector<std::vector<double>> held_depths;
  // one renderer per image size, made at the first render
  std::map<std::pair<int, int>, std::unique_ptr<Renderer>> renderers;
  // Estimate's image and segmentation memory, kept from one estimate to the next
  Image image;
  std::vector<std::uint8_t> scratch;

  Renderer& RendererOf(const CameraModel& camera) {
    std::unique_ptr<Renderer>& renderer = renderers[{camera.width, camera.height}];
    if (!renderer) {
      renderer = std::make_unique<Renderer>(*model, camera.width, camera.height, options.quality);
      renderer->set_show_sites(!options.hide_sites);
      renderer->set_hidden_geoms(options.hidden_geoms);
    }
    return *renderer;
  }
};

CameraObserver::CameraObserver(const mjModel& model, std::vector<CameraModel> cameras,
                               std::vector<std::array<double, 3>> object_rgb,
                               std::vector<double> object_half_heights,
                               const CameraObserverOptions& options)
    : impl_(new Impl) {
  if (cameras.empty()) throw std::invalid_argument("CameraObserver: expected at least one camera");
  if (object_rgb.size() != object_half_heights.size()) {
    throw std::invalid_argument("CameraObserver: expected one half height per object colour");
  }
  for (const std::array<double, 3>& rgb : object_rgb) {
    if (ToHueChroma(rgb[0], rgb[1], rgb[2]).chroma < 0.05) {
      throw std::invalid_argument(
          "CameraObserver: an object's colour is grey (chroma < 0.05): it has no hue to be "
          "found by");
    }
  }
  CheckSegmentation(options.segmentation);
  for (const CameraModel& camera : cameras) {
    if (mj_name2id(&model, mjOBJ_CAMERA, camera.name.c_str()) < 0) {
      throw SimError("no camera '" + camera.name + "' in the model");
    }
  }
  impl_->model = &model;
  impl_->cameras = std::move(cameras);
  impl_->object_rgb = std::move(object_rgb);
  impl_->object_half_heights = std::move(object_half_heights);
  impl_->options = options;
}

CameraObserver::~CameraObserver() = default;
CameraObserver::CameraObserver(CameraObserver&&) noexcept = default;
CameraObserver& CameraObserver::operator=(CameraObserver&&) noexcept = default;

const std::vector<CameraModel>& CameraObserver::cameras() const { return impl_->cameras; }

void CameraObserver::set_held_depths(std::vector<std::vector<double>> depths) {
  impl_->held_depths = std::move(depths);
}

Image CameraObserver::Render(const mjData& data, int camera) {
  const CameraModel& model = impl_->cameras.at(static_cast<std::size_t>(camera));
  return impl_->RendererOf(model).Render(data, model.name);
}

CameraEstimates CameraObserver::Estimate(const mjData& data, const WorldSnapshot& snapshot,
                                         double table_z) {
  const std::size_t num_objects = impl_->object_rgb.size();
  if (snapshot.objects.size() != num_objects) {
    throw std::invalid_argument("CameraObserver::Estimate: expected " +
                                std::to_string(num_objects) + " objects in the snapshot, found " +
                                std::to_string(snapshot.objects.size()));
  }
  // the plane of each object: the table top under its centre, or the tool of its holder
  std::vector<double> plane_z(num_objects);
  for (std::size_t o = 0; o < num_objects; ++o) {
    plane_z[o] = table_z + impl_->object_half_heights[o];
    for (std::size_t h = 0; h < snapshot.hands.size(); ++h) {
      const HandSnapshot& hand = snapshot.hands[h];
      if (hand.held_object != static_cast<int>(o)) continue;
      const std::vector<std::vector<double>>& depths = impl_->held_depths;
      const double depth = h < depths.size() && o < depths[h].size() ? depths[h][o] : 0.0;
      plane_z[o] = hand.p_WT.z() - depth;
      break;
    }
  }
  CameraEstimates estimates;
  std::vector<Eigen::Vector2d> sum(num_objects, Eigen::Vector2d::Zero());
  std::vector<int> count(num_objects, 0);
  for (std::size_t c = 0; c < impl_->cameras.size(); ++c) {
    const CameraModel& camera = impl_->cameras[c];
    const Image& image = impl_->image;
    impl_->RendererOf(camera).Render(data, camera.name, &impl_->image);
    for (std::size_t o = 0; o < num_objects; ++o) {
      const std::optional<ColourBlob> blob = FindColourBlob(
          image, impl_->object_rgb[o], impl_->options.segmentation, &impl_->scratch);
      if (!blob) continue;
      const std::optional<Eigen::Vector3d> p_W =
          BackProjectToPlane(camera, blob->centroid, plane_z[o]);
      if (!p_W) continue;
      estimates.detections.push_back(
          {static_cast<int>(c), static_cast<int>(o), *blob, plane_z[o], *p_W});
      sum[o] += p_W->head<2>();
      ++count[o];
    }
  }
  for (std::size_t o = 0; o < num_objects; ++o) {
    if (count[o] > 0) {
      estimates.objects.emplace_back(sum[o] / count[o]);
    } else {
      estimates.objects.emplace_back(std::nullopt);
    }
  }
  return estimates;
}

GridObservation CameraObserver::DiscretizeEstimates(const CameraEstimates& estimates,
                                                    const WorldSnapshot& snapshot,
                                                    const std::vector<GridPoint>& grid,
                                                    const std::vector<HandGridInfo>& hand_info,
                                                    const ObserverOptions& options) {
  if (options.noise_std > 0.0) {
    throw std::invalid_argument("CameraObserver: expected noise_std 0 (the images are the noise)");
  }
  if (estimates.objects.size() != snapshot.objects.size()) {
    throw std::invalid_argument("CameraObserver: expected one estimate per snapshot object");
  }
  // the hands as the ground-truth observer sees them (it checks the arguments)
  GridObservation observation = sim::Discretize(snapshot, grid, hand_info, options, nullptr);
  const double object_radius = std::max(options.tolerance, options.object_radius);
  for (std::size_t o = 0; o < snapshot.objects.size(); ++o) {
    const std::optional<Eigen::Vector2d>& xy = estimates.objects[o];
    bool held = false;
    for (const HandSnapshot& hand : snapshot.hands)
      held = held || hand.held_object == static_cast<int>(o);
    std::optional<int> at;
    bool off_centre = false;
    if (xy) {
      at = NearestGridPoint(grid, xy->x(), xy->y(), object_radius);
      if (at && !held && options.centre_tolerance > 0.0) {
        const GridPoint& p = grid[static_cast<std::size_t>(*at)];
        off_centre = std::hypot(p.xy[0] - xy->x(), p.xy[1] - xy->y()) > options.centre_tolerance;
      }
    }
    observation.objects[o] = at;
    observation.objects_off_centre[o] = off_centre;
  }
  return observation;
}

GridObservation CameraObserver::Observe(const mjData& data, const WorldSnapshot& snapshot,
                                        const std::vector<GridPoint>& grid,
                                        const std::vector<HandGridInfo>& hand_info,
                                        const ObserverOptions& options) {
  return DiscretizeEstimates(Estimate(data, snapshot, options.table_z), snapshot, grid, hand_info,
                             options);
}

}  // namespace ecaif::sim
