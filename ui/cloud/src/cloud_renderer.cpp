#include "cloud_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include <QMetaObject>
#include <QObject>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QThread>
#include <QtDebug>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>

#include "cloud_scene.hpp"
#include "pats/common/thread_priority.hpp"
#include "pats/ui/cloud_view.hpp"

namespace pats::ui::detail {

/// The render thread: an event loop on which posted functions run in order. Shared by every
/// CloudView (VTK's process-wide helpers, e.g. its text renderer, are not thread-safe); it
/// exists while a view does. It runs at a lower CPU priority than the GUI (nice
/// +CloudView::kRenderThreadNice over the thread that starts it): on a shared machine a late 3D frame is
/// better than a late GUI. llvmpipe's rasteriser threads are lowered to it too
/// (lowerRasteriserThreads).
class RenderThread {
 public:
  RenderThread() {
    thread_.setObjectName("pats-cloud-render");
    anchor_.moveToThread(&thread_);
    const int base = common::currentThreadNice();
    thread_.start();
    // Before anything else runs there (the first context is made by a later post).
    post([base] { common::lowerCurrentThreadTo(base + pats::ui::CloudView::kRenderThreadNice); });
  }
  ~RenderThread() {
    thread_.quit();
    thread_.wait();
  }
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  void post(std::function<void()> f) {
    QMetaObject::invokeMethod(&anchor_, std::move(f), Qt::QueuedConnection);
  }
  void wait(std::function<void()> f) {
    QMetaObject::invokeMethod(&anchor_, std::move(f), Qt::BlockingQueuedConnection);
  }

  /// The shared thread (started on first use; GUI thread only).
  static std::shared_ptr<RenderThread> acquire() {
    static std::weak_ptr<RenderThread> shared;
    auto t = shared.lock();
    if (!t) {
      t = std::make_shared<RenderThread>();
      shared = t;
    }
    return t;
  }

 private:
  QThread thread_;
  QObject anchor_;
};

namespace {

/// VTK asks the host window through events; these answer them for the renderer's context.
void onMakeCurrent(vtkObject*, unsigned long, void* clientData, void*) {
  auto* r = static_cast<CloudRenderer*>(clientData);
  if (QOpenGLContext* context = r->context(); context != nullptr) {
    if (QOpenGLContext::currentContext() != context) context->makeCurrent(r->surface());
  }
}

void onIsCurrent(vtkObject*, unsigned long, void* clientData, void* callData) {
  auto* r = static_cast<CloudRenderer*>(clientData);
  *static_cast<bool*>(callData) =
      r->context() != nullptr && QOpenGLContext::currentContext() == r->context();
}

void onSupportsOpenGL(vtkObject*, unsigned long, void*, void* callData) {
  *static_cast<int*>(callData) = 1;
}

void onIsDirect(vtkObject*, unsigned long, void*, void* callData) {
  *static_cast<int*>(callData) = 1;
}

/// Mesa's llvmpipe rasterises on threads of its own ("llvmpipe-N"), started when the GL
/// platform is set up — on the GUI thread, at its priority. They only work for our 3D view (the
/// rest of the window is painted without OpenGL), so they get the render thread's nice value.
/// Render thread only; a thread that is gone or not ours to renice is skipped.
void lowerRasteriserThreads() {
  const int nice = common::currentThreadNice();
  for (const common::ThreadInfo& t : common::processThreads()) {
    if (t.name.rfind("llvmpipe", 0) == 0) common::lowerThreadTo(t.tid, nice);
  }
}

}  // namespace

CloudRenderer::CloudRenderer(FrameCallback onFrame)
    : thread_(RenderThread::acquire()), onFrame_(std::move(onFrame)) {
  // The surface must be made on the GUI thread; the context is made on the render thread.
  surface_ = new QOffscreenSurface;
  surface_->setFormat(QSurfaceFormat::defaultFormat());
  surface_->create();
  if (!QOpenGLContext::supportsThreadedOpenGL()) {
    qWarning("CloudView: this platform cannot render OpenGL off the GUI thread; no 3D view");
    failed_ = true;
  }
  thread_->post([this] {
    scene_ = std::make_unique<CloudScene>();
    auto* window = scene_->window();
    window->SetReadyForRendering(false);
    window->SetFrameBlitModeToNoBlit();
    window->SetOwnContext(false);
    const std::pair<unsigned long, void (*)(vtkObject*, unsigned long, void*, void*)> hooks[] = {
        {vtkCommand::WindowMakeCurrentEvent, onMakeCurrent},
        {vtkCommand::WindowIsCurrentEvent, onIsCurrent},
        {vtkCommand::WindowSupportsOpenGLEvent, onSupportsOpenGL},
        {vtkCommand::WindowIsDirectEvent, onIsDirect},
    };
    for (const auto& [event, callback] : hooks) {
      auto command = vtkSmartPointer<vtkCallbackCommand>::New();
      command->SetCallback(callback);
      command->SetClientData(this);
      window->AddObserver(event, command);
    }
    publishState();
  });
}

CloudRenderer::~CloudRenderer() {
  thread_->wait([this] { release(); });
  // A render posted before the release ran may still be queued: let it find no scene.
  thread_->wait([] {});
  delete surface_;
}

void CloudRenderer::release() {
  if (context_ != nullptr && scene_) {
    if (context_->makeCurrent(surface_)) {
      if (glReady_) scene_->window()->Finalize();
      scene_.reset();
      context_->doneCurrent();
    }
  }
  if (scene_) scene_->window()->RemoveAllObservers();
  scene_.reset();
  delete context_;
  context_ = nullptr;
  glReady_ = false;
}

void CloudRenderer::post(std::uint64_t generation, std::function<void(CloudScene&)> change) {
  thread_->post([this, generation, change = std::move(change)] {
    if (!scene_) return;
    change(*scene_);
    applied_ = generation;
    publishState();
    scheduleRender();
  });
}

void CloudRenderer::setSize(std::uint64_t generation, int width, int height) {
  post(generation, [this, width, height](CloudScene& scene) {
    width_ = width;
    height_ = height;
    if (width > 0 && height > 0) {
      scene.window()->SetSize(width, height);
      // The default view frames the cloud for the window's aspect; keep it framed until the
      // operator moves the camera.
      if (scene.defaultView()) scene.resetView();
    }
  });
}

CloudRenderer::State CloudRenderer::sync() const {
  thread_->wait([] {});
  const std::lock_guard lock(stateMutex_);
  return state_;
}

void CloudRenderer::publishState() {
  State s;
  {
    const std::lock_guard lock(stateMutex_);
    s.pointSize = state_.pointSize;
  }
  if (scene_) {
    s.visiblePoints = scene_->visiblePoints();
    s.highlightedPoints = scene_->highlightedPoints();
    s.cameraPosition = scene_->cameraPosition();
    s.cameraFocalPoint = scene_->cameraFocalPoint();
  }
  const std::lock_guard lock(stateMutex_);
  state_ = s;
}

void CloudRenderer::scheduleRender() {
  // Changes queued behind this one run first: one render for all of them.
  if (renderPending_ || !scene_) return;
  renderPending_ = true;
  thread_->post([this] { render(); });
}

void CloudRenderer::render() {
  renderPending_ = false;
  if (!scene_ || failed_ || width_ <= 0 || height_ <= 0) return;
  const auto start = std::chrono::steady_clock::now();
  if (context_ == nullptr) {
    context_ = new QOpenGLContext;
    context_->setFormat(surface_->requestedFormat());
    if (!context_->create()) {
      qWarning("CloudView: no OpenGL context for the 3D view");
      failed_ = true;
      return;
    }
  }
  if (!context_->makeCurrent(surface_)) {
    qWarning("CloudView: cannot make the 3D view's OpenGL context current");
    failed_ = true;
    return;
  }
  auto* window = scene_->window();
  if (!glReady_) {
    window->SetSize(width_, height_);
    window->OpenGLInitContext();
    glReady_ = true;
    lowerRasteriserThreads();
  }
  const int w = width_, h = height_;

  vtkOpenGLState* state = window->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);
  const float pointSize = scene_->adaptPointSize();
  {
    const std::lock_guard lock(stateMutex_);
    state_.pointSize = pointSize;
  }
  window->SetReadyForRendering(true);
  window->Render();
  window->SetReadyForRendering(false);

  // Read VTK's display framebuffer back (bottom row first).
  QImage image(w, h, QImage::Format_RGBA8888);
  auto* f = context_->extraFunctions();
  state->PushFramebufferBindings();
  if (vtkOpenGLFramebufferObject* display = window->GetDisplayFramebuffer()) {
    display->Bind(GL_READ_FRAMEBUFFER);
    display->ActivateReadBuffer(0);
  }
  f->glPixelStorei(GL_PACK_ALIGNMENT, 4);
  f->glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.bits());
  state->PopFramebufferBindings();
  state->Pop();

  // Opaque whatever VTK left in alpha, top row first.
  for (int y = 0; y < h; ++y) {
    uchar* row = image.scanLine(y);
    for (int x = 0; x < w; ++x) row[4 * x + 3] = 255;
  }
  image = std::move(image).mirrored(false, true);
  image.reinterpretAsFormat(QImage::Format_RGBX8888);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  onFrame_(std::move(image), ms, applied_);
}

}  // namespace pats::ui::detail
