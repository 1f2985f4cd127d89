#include "sim/render.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <png.h>

#include "sim/simulation.h"

#if defined(ECAIF_WITH_OSMESA)
#include <GL/osmesa.h>
#endif

namespace ecaif::sim {

#if defined(ECAIF_WITH_OSMESA)
struct Renderer::Impl {
  const mjModel* model = nullptr;
  int width = 0;
  int height = 0;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext mjr;
  // ids of the geoms the renders leave out, sorted
  std::vector<int> hidden_geoms;

  ~Impl() {
    mjr_freeContext(&mjr);
    mjv_freeScene(&scene);
    if (context != nullptr) {
      OSMesaDestroyContext(context);
    }
  }
};

namespace {

// Throws SimError for a size or quality the Renderer cannot render at (see its constructor).
void CheckRenderArguments(const mjModel& model, int width, int height,
                          const RenderQuality& quality) {
  if (quality.samples < -1) {
    throw SimError("render samples must be -1 (the model's) or >= 0, got " +
                   std::to_string(quality.samples));
  }
  // MuJoCo divides by slices and by stacks / 2 when it builds the shapes
  if (quality.slices != -1 && quality.slices < 3) {
    throw SimError("render slices must be -1 (the model's) or >= 3, got " +
                   std::to_string(quality.slices));
  }
  if (quality.stacks != -1 && quality.stacks < 2) {
    throw SimError("render stacks must be -1 (the model's) or >= 2, got " +
                   std::to_string(quality.stacks));
  }
  if (width <= 0 || height <= 0 || width > model.vis.global.offwidth ||
      height > model.vis.global.offheight) {
    throw SimError("render size " + std::to_string(width) + "x" + std::to_string(height) +
                   " must be positive and within the model's offscreen buffer " +
                   std::to_string(model.vis.global.offwidth) + "x" +
                   std::to_string(model.vis.global.offheight));
  }
}

}  // namespace

Renderer::Renderer(const mjModel& model, int width, int height, const RenderQuality& quality) {
  // before the Impl, whose destructor frees the MuJoCo structs that only the code below makes
  CheckRenderArguments(model, width, height, quality);
  impl_ = std::make_unique<Impl>();
  InstallMujocoHandlers();
  Impl& impl = *impl_;
  impl.model = &model;
  impl.width = width;
  impl.height = height;
  mjv_defaultScene(&impl.scene);
  mjv_defaultCamera(&impl.camera);
  mjv_defaultOption(&impl.option);
  mjr_defaultContext(&impl.mjr);
  // the OSMesa context must be current before mjr_makeContext
  impl.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (impl.context == nullptr) {
    throw SimError("OSMesa context creation failed");
  }
  impl.buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(impl.context, impl.buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    throw SimError("OSMesa make current failed");
  }
  mjv_makeScene(&model, &impl.scene, 2000);
  impl.scene.flags[mjRND_SHADOW] = quality.shadows ? 1 : 0;
  // the context's buffers and built-in shapes follow the model's visual settings: a copy of its
  // top-level struct (the arrays shared, only read) carries another sample count and
  // tessellation, and an offscreen buffer of the render's size rather than the model's largest
  // (the rasteriser bins and clears all of it; the viewport, and so every pixel, is the same)
  mjModel settings = model;
  if (quality.samples >= 0) settings.vis.quality.offsamples = quality.samples;
  if (quality.slices >= 0) settings.vis.quality.numslices = quality.slices;
  if (quality.stacks >= 0) settings.vis.quality.numstacks = quality.stacks;
  settings.vis.global.offwidth = width;
  settings.vis.global.offheight = height;
  mjr_makeContext(&settings, &impl.mjr, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl.mjr);
  if (impl.mjr.currentBuffer != mjFB_OFFSCREEN) {
    throw SimError("MuJoCo offscreen buffer is not available");
  }
}

Image Renderer::Render(const mjData& data, const std::string& camera) {
  Image image;
  Render(data, camera, &image);
  return image;
}

void Renderer::Render(const mjData& data, const std::string& camera, Image* image) {
  Impl& impl = *impl_;
  const int camera_id = mj_name2id(impl.model, mjOBJ_CAMERA, camera.c_str());
  if (camera_id < 0) {
    throw SimError("no camera '" + camera + "' in the model");
  }
  OSMesaMakeCurrent(impl.context, impl.buffer.data(), GL_UNSIGNED_BYTE, impl.width, impl.height);
  impl.camera.type = mjCAMERA_FIXED;
  impl.camera.fixedcamid = camera_id;
  // mjv_updateScene only reads the data
  mjv_updateScene(impl.model, const_cast<mjData*>(&data), &impl.option, nullptr, &impl.camera,
                  mjCAT_ALL, &impl.scene);
  if (!impl.hidden_geoms.empty()) {
    int kept = 0;
    for (int i = 0; i < impl.scene.ngeom; ++i) {
      const mjvGeom& geom = impl.scene.geoms[i];
      if (geom.objtype == mjOBJ_GEOM &&
          std::binary_search(impl.hidden_geoms.begin(), impl.hidden_geoms.end(), geom.objid)) {
        continue;
      }
      impl.scene.geoms[kept++] = geom;
    }
    impl.scene.ngeom = kept;
  }
  const mjrRect viewport = {0, 0, impl.width, impl.height};
  mjr_render(viewport, &impl.scene, &impl.mjr);
  image->width = impl.width;
  image->height = impl.height;
  image->rgb.resize(static_cast<size_t>(impl.width) * impl.height * 3);
  std::uint8_t* rgb = image->rgb.data();
  mjr_readPixels(rgb, nullptr, viewport, &impl.mjr);
  // OpenGL rows run bottom to top: swap them in place
  const size_t row = static_cast<size_t>(impl.width) * 3;
  for (int y = 0; y < impl.height / 2; ++y) {
    std::swap_ranges(rgb + y * row, rgb + (y + 1) * row, rgb + (impl.height - 1 - y) * row);
  }
}

void Renderer::set_show_sites(bool show) {
  mjvOption defaults;
  mjv_defaultOption(&defaults);
  for (int g = 0; g < mjNGROUP; ++g) impl_->option.sitegroup[g] = show ? defaults.sitegroup[g] : 0;
}

void Renderer::set_hidden_geoms(const std::vector<std::string>& names) {
  std::vector<int> ids;
  for (const std::string& name : names) {
    const int id = mj_name2id(impl_->model, mjOBJ_GEOM, name.c_str());
    if (id >= 0) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  impl_->hidden_geoms = std::move(ids);
}
#else
struct Renderer::Impl {};

Renderer::Renderer(const mjModel&, int, int, const RenderQuality&) {
  throw SimError("offscreen rendering needs OSMesa: configure with -DECAIF_WITH_OSMESA=ON");
}

Image Renderer::Render(const mjData&, const std::string&) { return {}; }

void Renderer::Render(const mjData&, const std::string&, Image*) {}

void Renderer::set_show_sites(bool) {}

void Renderer::set_hidden_geoms(const std::vector<std::string>&) {}
#endif

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void WritePng(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw SimError("WritePng: image is empty or its buffer does not match its size");
  }
  FILE* file = std::fopen(path.string().c_str(), "wb");
  if (file == nullptr) {
    throw SimError("cannot open '" + path.string() + "' for writing");
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    throw SimError("libpng failed writing '" + path.string() + "'");
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgb.data() + static_cast<size_t>(y) * image.width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

}  // namespace ecaif::sim
