#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace ecaif::sim {

// An RGB image, rows top to bottom, 3 bytes per pixel: size width * height * 3.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

// How much of MuJoCo's rendering a Renderer does beyond the scene's geometry and lighting.
struct RenderQuality {
  // Shadows of the lights that cast them (a depth pass per such light, of the model's
  // <visual><quality shadowsize> pixels square, before every render). On by default.
  bool shadows = true;
  // Multisamples per pixel of the offscreen buffer (0: none, no anti-aliasing), or -1 (the
  // default) for the model's <visual><quality offsamples> (4 unless the model says otherwise).
  int samples = -1;
  // How finely the renders tessellate MuJoCo's built-in round shapes (spheres, capsules,
  // cylinders, ellipsoids and their end caps; boxes and planes keep the model's <visual><quality
  // numquads>): the segments around a shape's axis (>= 3), or -1 (the default) for the model's
  // <visual><quality numslices> (28 unless the model says otherwise). Fewer segments draw a
  // polygon whose edges lie up to radius * (1 - cos(180 / slices degrees)) inside the true
  // circle (0.6 % of the radius at 28, 3.4 % at 12), and fewer vertices for the rasteriser to
  // light and transform.
  int slices = -1;
  // The segments along a shape's axis (>= 2), or -1 (the default) for the model's <visual>
  // <quality numstacks> (16 unless the model says otherwise): a cylinder's side has `stacks`
  // rings of quads; each half of a sphere, each capsule cap and each cylinder cap has stacks / 2
  // (rounded down, so at least 1).
  int stacks = -1;
};

// Offscreen renderer of one model through OSMesa (software OpenGL: no X server, EGL or GPU).
// It creates and makes current an OSMesa context before mjr_makeContext, as MuJoCo 2.2.2
// requires. The model must outlive the renderer; one renderer per thread. Movable, not copyable.
class Renderer {
 public:
  // Creates a renderer of `width` x `height` pixels for `model`. Throws SimError when OSMesa is
  // not available (built without ECAIF_WITH_OSMESA), the context cannot be created, or the size
  // is not positive or exceeds the model's <visual><global offwidth/offheight>, or the
  // quality's samples are below -1, its slices neither -1 nor >= 3 or its stacks neither -1 nor
  // >= 2.
  Renderer(const mjModel& model, int width, int height, const RenderQuality& quality = {});
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `data` (kinematics must be current) from the named fixed camera. Throws SimError
  // when the model has no such camera.
  Image Render(const mjData& data, const std::string& camera);
  // The same into `image`, reusing its buffer (no allocation when it already has this size).
  void Render(const mjData& data, const std::string& camera, Image* image);

  // Whether later renders draw sites in the groups MuJoCo shows by default (0, 1 and 2; true
  // when the renderer is made) or no site at all (false): a camera observer hides the grid
  // markers so that they do not confuse its colour segmentation.
  void set_show_sites(bool show);

  // Geoms (by name) that later renders leave out; none when the renderer is made. A name the
  // model lacks is ignored. Without shadows and reflections a geom changes no other pixel than
  // those it covers, so leaving one out only shows what lies behind it (the background where
  // nothing does).
  void set_hidden_geoms(const std::vector<std::string>& names);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes an image as an 8-bit RGB PNG with libpng. Throws SimError when the file cannot be
// written or the image is empty or inconsistent.
void WritePng(const std::filesystem::path& path, const Image& image);

}  // namespace ecaif::sim
