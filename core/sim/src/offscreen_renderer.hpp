#pragma once

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

namespace pats::sim {

/// \brief MuJoCo's renderer on an OSMesa (software, display-free) GL context.
///
/// Owns the OSMesa context, its colour buffer and the MuJoCo render context. Not thread-safe:
/// one thread at a time (the context is made current on the calling thread at each render).
class OffscreenRenderer {
 public:
  /// \throws SimError if OSMesa cannot create a context or the model's off-screen buffer
  /// (visual/global offwidth × offheight) is smaller than width × height. Turns the model's
  /// off-screen multisampling off (segmentation ids must not be blended).
  OffscreenRenderer(mjModel* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
  OffscreenRenderer(OffscreenRenderer&&) = delete;
  OffscreenRenderer& operator=(OffscreenRenderer&&) = delete;

  /// \brief Renders from fixed camera `camera_id`: RGB (3 bytes per pixel) and raw depth buffer
  /// values (0..1), both row-major with the top row first.
  void renderColorDepth(const mjModel* model, mjData* data, int camera_id,
                        std::vector<std::uint8_t>& rgb, std::vector<float>& depth);
  /// \brief Renders from camera `camera_id` the id of the model geom seen in each pixel
  /// (-1 for none), row-major with the top row first.
  void renderGeomIds(const mjModel* model, mjData* data, int camera_id, std::vector<int>& geom_ids);
  /// \brief Whether colour renders cast the model's light shadows (on by default). The shadow
  /// pass renders the scene once more from the light: about half of a software-rendered frame.
  void setShadows(bool on) { shadows_ = on; }

 private:
  void makeCurrent();
  void renderScene(const mjModel* model, mjData* data, int camera_id);

  int width_;
  int height_;
  OSMesaContext gl_context_ = nullptr;
  std::vector<std::uint8_t> gl_buffer_;
  mjvScene scene_{};
  mjrContext context_{};
  mjvOption option_{};
  mjvCamera camera_{};
  std::vector<std::uint8_t> scratch_rgb_;
  std::vector<float> scratch_depth_;
  bool shadows_ = true;
};

}  // namespace pats::sim
