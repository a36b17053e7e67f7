#include "offscreen_renderer.hpp"

#include <string>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

constexpr int kChannelsRgb = 3;
constexpr int kChannelsRgba = 4;
constexpr GLint kDepthBits = 24;
constexpr GLint kStencilBits = 8;
constexpr int kMaxSceneGeoms = 4000;
constexpr int kByteBits = 8;

// Copies bottom-up GL rows into a top-row-first buffer.
template <typename T>
void flipRows(const std::vector<T>& src, std::vector<T>& dst, int width, int height, int channels) {
  const auto stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  dst.resize(src.size());
  for (int row = 0; row < height; ++row) {
    const auto from = src.begin() + static_cast<std::ptrdiff_t>(
                                        static_cast<std::size_t>(height - 1 - row) * stride);
    std::copy(from, from + static_cast<std::ptrdiff_t>(stride),
              dst.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(row) * stride));
  }
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(mjModel* model, int width, int height)
    : width_(width), height_(height) {
  if (model->vis.global.offwidth < width || model->vis.global.offheight < height) {
    throw SimError(
        "scene's off-screen buffer (visual/global offwidth, offheight) is smaller than " +
        std::to_string(width) + "x" + std::to_string(height));
  }
  // Multisampling would blend the id colours of neighbouring geoms at their edges into ids of
  // unrelated geoms; a depth camera does not anti-alias either.
  model->vis.quality.offsamples = 0;
  gl_context_ = OSMesaCreateContextExt(OSMESA_RGBA, kDepthBits, kStencilBits, 0, nullptr);
  if (gl_context_ == nullptr) throw SimError("OSMesa: cannot create a GL context");
  gl_buffer_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                    kChannelsRgba);
  makeCurrent();
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultCamera(&camera_);
  mjv_makeScene(model, &scene_, kMaxSceneGeoms);
  mjr_makeContext(model, &context_, mjFONTSCALE_100);
  if (context_.offFBO == 0) {
    mjv_freeScene(&scene_);
    mjr_freeContext(&context_);
    OSMesaDestroyContext(gl_context_);
    throw SimError("MuJoCo could not create its off-screen framebuffer on OSMesa");
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
}

OffscreenRenderer::~OffscreenRenderer() {
  makeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  OSMesaDestroyContext(gl_context_);
}

void OffscreenRenderer::makeCurrent() {
  if (OSMesaMakeCurrent(gl_context_, gl_buffer_.data(), GL_UNSIGNED_BYTE, width_, height_) == 0) {
    throw SimError("OSMesa: cannot make the GL context current");
  }
}

void OffscreenRenderer::renderScene(const mjModel* model, mjData* data, int camera_id) {
  makeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id;
  mjv_updateScene(model, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
}

void OffscreenRenderer::renderColorDepth(const mjModel* model, mjData* data, int camera_id,
                                         std::vector<std::uint8_t>& rgb,
                                         std::vector<float>& depth) {
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  scene_.flags[mjRND_SHADOW] = shadows_ ? 1 : 0;
  renderScene(model, data, camera_id);
  const auto pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  scratch_rgb_.resize(pixels * kChannelsRgb);
  scratch_depth_.resize(pixels);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_readPixels(scratch_rgb_.data(), scratch_depth_.data(), viewport, &context_);
  flipRows(scratch_rgb_, rgb, width_, height_, kChannelsRgb);
  flipRows(scratch_depth_, depth, width_, height_, 1);
}

void OffscreenRenderer::renderGeomIds(const mjModel* model, mjData* data, int camera_id,
                                      std::vector<int>& geom_ids) {
  scene_.flags[mjRND_SEGMENT] = 1;
  scene_.flags[mjRND_IDCOLOR] = 1;
  scene_.flags[mjRND_SHADOW] = 0;  // ids only: shading is not read
  renderScene(model, data, camera_id);
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  const auto pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  scratch_rgb_.resize(pixels * kChannelsRgb);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_readPixels(scratch_rgb_.data(), nullptr, viewport, &context_);
  // mjr_render may reorder scene_.geoms (transparency sorting), so map by segid, not index.
  std::vector<int> segment_geom(static_cast<std::size_t>(scene_.ngeom), -1);
  for (int i = 0; i < scene_.ngeom; ++i) {
    const mjvGeom& geom = scene_.geoms[i];
    if (geom.segid >= 0 && geom.segid < scene_.ngeom && geom.objtype == mjOBJ_GEOM) {
      segment_geom[static_cast<std::size_t>(geom.segid)] = geom.objid;
    }
  }
  geom_ids.assign(pixels, -1);
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const auto src =
          (static_cast<std::size_t>(height_ - 1 - row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(col)) *
          kChannelsRgb;
      // IDCOLOR encodes segid + 1 in the colour; 0 is the background.
      const int id = scratch_rgb_[src] | (scratch_rgb_[src + 1] << kByteBits) |
                     (scratch_rgb_[src + 2] << (2 * kByteBits));
      const int segid = id - 1;
      if (segid < 0 || segid >= scene_.ngeom) continue;
      geom_ids[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
               static_cast<std::size_t>(col)] = segment_geom[static_cast<std::size_t>(segid)];
    }
  }
}

}  // namespace pats::sim
