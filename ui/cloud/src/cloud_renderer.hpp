#pragma once
/// \file
/// \brief CloudView's render side (private to pats::ui_cloud): one render thread for every
/// CloudView of the process (VTK is used on it only), and per view an offscreen OpenGL context
/// and a CloudScene living on that thread. The GUI thread posts changes (post), which run in
/// order on the render thread, each followed by at most one render for every change that
/// arrived meanwhile; frames come back through the callback given to the constructor.

#include <QImage>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

class QOffscreenSurface;
class QOpenGLContext;
class QObject;

namespace pats::ui::detail {

class CloudScene;
class RenderThread;

class CloudRenderer {
 public:
  /// What the GUI may read without waiting for a render: refreshed after every change.
  struct State {
    std::size_t visiblePoints = 0;
    std::size_t highlightedPoints = 0;
    std::array<double, 3> cameraPosition{};
    std::array<double, 3> cameraFocalPoint{};
    float pointSize = 0;  ///< the cloud's point size in the last frame rendered, pixels
  };
  /// A rendered frame (RGBX, top row first), its render time, the last change it includes.
  using FrameCallback = std::function<void(QImage, double, std::uint64_t)>;

  /// GUI thread. `onFrame` is called on the render thread; it must only post to the GUI.
  explicit CloudRenderer(FrameCallback onFrame);
  /// GUI thread: releases the GL resources and the scene on the render thread (waits for it).
  ~CloudRenderer();
  CloudRenderer(const CloudRenderer&) = delete;
  CloudRenderer& operator=(const CloudRenderer&) = delete;

  /// Runs `change(scene)` on the render thread, then renders (coalesced). `generation` is the
  /// caller's count of changes, reported with the frames that include this one.
  void post(std::uint64_t generation, std::function<void(CloudScene&)> change);
  /// Sets the size (device pixels) frames are rendered at; 0 × 0: no frames.
  void setSize(std::uint64_t generation, int width, int height);
  /// Waits until every change posted so far is applied, then returns the state.
  State sync() const;

  /// Render thread only (the VTK window's hooks).
  QOpenGLContext* context() const { return context_; }
  QOffscreenSurface* surface() const { return surface_; }

 private:
  void scheduleRender();
  void render();
  void publishState();
  void release();

  std::shared_ptr<RenderThread> thread_;
  FrameCallback onFrame_;
  QOffscreenSurface* surface_ = nullptr;  ///< created and destroyed on the GUI thread
  // Render thread only:
  QOpenGLContext* context_ = nullptr;
  std::unique_ptr<CloudScene> scene_;
  bool glReady_ = false;
  bool renderPending_ = false;
  bool failed_ = false;
  int width_ = 0, height_ = 0;
  std::uint64_t applied_ = 0;
  // Shared:
  mutable std::mutex stateMutex_;
  State state_;
};

}  // namespace pats::ui::detail
