#include "pats/ui/cloud_view.hpp"

#include <chrono>
#include <cmath>

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QTouchEvent>
#include <QWheelEvent>
#include <QtDebug>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>

#include "cloud_scene.hpp"

namespace pats::ui {
namespace {

/// VTK asks the host window through events; these answer them for the widget's context.
/// "Make current" makes only the context current on the widget's surface: QOpenGLWidget's own
/// makeCurrent() would rebind Qt's framebuffer behind VTK's state cache (black frames).
void onMakeCurrent(vtkObject*, unsigned long, void* clientData, void*) {
  auto* widget = static_cast<CloudView*>(clientData);
  if (QOpenGLContext* context = widget->context()) {
    if (QOpenGLContext::currentContext() != context) context->makeCurrent(context->surface());
  }
}

void onIsCurrent(vtkObject*, unsigned long, void* clientData, void* callData) {
  auto* widget = static_cast<CloudView*>(clientData);
  *static_cast<bool*>(callData) =
      widget->context() != nullptr && QOpenGLContext::currentContext() == widget->context();
}

void onSupportsOpenGL(vtkObject*, unsigned long, void*, void* callData) {
  *static_cast<int*>(callData) = 1;
}

void onIsDirect(vtkObject*, unsigned long, void*, void* callData) {
  *static_cast<int*>(callData) = 1;
}

}  // namespace

CloudView::CloudView(QWidget* parent)
    : QOpenGLWidget(parent), scene_(std::make_unique<detail::CloudScene>()) {
  setAttribute(Qt::WA_AcceptTouchEvents);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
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
}

CloudView::~CloudView() {
  // Release VTK's GL resources while the context still exists.
  if (context() != nullptr) {
    makeCurrent();
    releaseGraphics();
    doneCurrent();
  }
  scene_->window()->RemoveAllObservers();
}

void CloudView::releaseGraphics() {
  if (initialised_) {
    scene_->window()->Finalize();
    initialised_ = false;
  }
}

void CloudView::initializeGL() {
  // A new context (first show or re-parenting): the old one's resources are gone with it.
  if (initialised_) releaseGraphics();
  if (QOpenGLContext* ctx = context(); ctx != nullptr && ctx != watchedContext_) {
    watchedContext_ = ctx;
    connect(ctx, &QOpenGLContext::aboutToBeDestroyed, this, [this] {
      makeCurrent();
      releaseGraphics();
      doneCurrent();
    });
  }
  auto* window = scene_->window();
  const double dpr = devicePixelRatioF();
  window->SetSize(std::max(1, static_cast<int>(std::lround(width() * dpr))),
                  std::max(1, static_cast<int>(std::lround(height() * dpr))));
  window->SetOwnContext(false);
  window->OpenGLInitContext();
  initialised_ = true;
}

void CloudView::resizeGL(int w, int h) {
  // w, h are device pixels already.
  scene_->window()->SetSize(std::max(1, w), std::max(1, h));
  // The default view frames the cloud for the window's aspect; keep it framed until the
  // operator moves the camera.
  if (scene_->defaultView()) scene_->resetView();
}

void CloudView::paintGL() {
  if (!initialised_) return;
  const auto start = std::chrono::steady_clock::now();
  auto* window = scene_->window();
  const double dpr = devicePixelRatioF();
  const int w = std::max(1, static_cast<int>(std::lround(width() * dpr)));
  const int h = std::max(1, static_cast<int>(std::lround(height() * dpr)));
  int* size = window->GetSize();
  if (size[0] != w || size[1] != h) {
    window->SetSize(w, h);
  }

  vtkOpenGLState* state = window->GetState();
  // Qt changed GL state since the last frame; VTK's cache must start from the real state.
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS, VTK expects GL_LEQUAL
  window->SetReadyForRendering(true);
  window->Render();
  window->SetReadyForRendering(false);

  // Copy VTK's display framebuffer into the widget's framebuffer.
  auto* f = context()->extraFunctions();
  state->PushFramebufferBindings();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  const GLenum drawBuffer = GL_COLOR_ATTACHMENT0;
  f->glDrawBuffers(1, &drawBuffer);
  if (vtkOpenGLFramebufferObject* display = window->GetDisplayFramebuffer()) {
    display->Bind(GL_READ_FRAMEBUFFER);
    display->ActivateReadBuffer(0);
  }
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglViewport(0, 0, w, h);
  f->glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  // Opaque result whatever VTK left in alpha (the compositor would blend otherwise).
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  state->vtkglClearColor(0, 0, 0, 1);
  f->glClear(GL_COLOR_BUFFER_BIT);
  state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->PopFramebufferBindings();
  state->Pop();
  f->glFinish();

  lastFrameMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++frames_;
  emit frameRendered(lastFrameMs_);
}

void CloudView::setCloud(std::shared_ptr<const session::PreviewCloud> cloud) {
  if (cloud && !cloud->consistent()) {
    qWarning("CloudView: inconsistent preview cloud (%dx%d, %zu xyz, %zu rgb values); view "
             "cleared",
             cloud->width, cloud->height, cloud->xyz.size(), cloud->rgb.size());
  }
  scene_->setCloud(std::move(cloud));
  update();
}

void CloudView::setHighlight(const cv::Mat1b& mask) {
  scene_->setHighlight(mask);
  update();
}

void CloudView::showProposal(const std::optional<session::Proposal>& proposal) {
  scene_->showProposal(proposal);
  update();
}

void CloudView::clearProposal() { showProposal(std::nullopt); }

void CloudView::setPlaceTarget(std::optional<std::array<double, 3>> point) {
  scene_->setPlaceTarget(point);
  update();
}

void CloudView::clearPlaceTarget() { setPlaceTarget(std::nullopt); }

void CloudView::setViewpoint(std::optional<std::array<double, 3>> eye) {
  scene_->setViewpoint(eye);
  if (scene_->defaultView()) resetView();
}

void CloudView::setAutoFrame(bool on) {
  scene_->setAutoFrame(on);
  update();
}

bool CloudView::autoFrame() const { return scene_->autoFrame(); }

void CloudView::resetView() {
  scene_->resetView();
  update();
}

double CloudView::lastFrameMs() const { return lastFrameMs_; }
std::uint64_t CloudView::framesRendered() const { return frames_; }
std::size_t CloudView::visiblePoints() const { return scene_->visiblePoints(); }
std::size_t CloudView::highlightedPoints() const { return scene_->highlightedPoints(); }
std::array<double, 3> CloudView::cameraPosition() const { return scene_->cameraPosition(); }
std::array<double, 3> CloudView::cameraFocalPoint() const { return scene_->cameraFocalPoint(); }

void CloudView::orbit(double dx, double dy) {
  scene_->orbit(dx, dy, height());
  update();
}

void CloudView::zoom(double factor) {
  scene_->dolly(factor);
  update();
}

void CloudView::pan(double dx, double dy) {
  scene_->pan(dx, dy, height());
  update();
}

// ---- input ---------------------------------------------------------------------------------
// Mouse: left drag orbits, right or middle drag (or shift + left) pans, wheel zooms, double
// click resets the view. Touch: one finger orbits, two fingers pinch-zoom and pan together.

void CloudView::mousePressEvent(QMouseEvent* event) {
  dragButton_ = event->button();
  if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier))
    dragButton_ = Qt::MiddleButton;
  lastMouse_ = event->position();
  event->accept();
}

void CloudView::mouseMoveEvent(QMouseEvent* event) {
  if (dragButton_ == Qt::NoButton) return;
  const QPointF delta = event->position() - lastMouse_;
  lastMouse_ = event->position();
  if (dragButton_ == Qt::LeftButton) {
    orbit(delta.x(), delta.y());
  } else {
    pan(delta.x(), -delta.y());
  }
  event->accept();
}

void CloudView::mouseReleaseEvent(QMouseEvent* event) {
  dragButton_ = Qt::NoButton;
  event->accept();
}

void CloudView::mouseDoubleClickEvent(QMouseEvent* event) {
  resetView();
  event->accept();
}

void CloudView::wheelEvent(QWheelEvent* event) {
  // One notch (120 units) zooms by 10 %; high-resolution wheels send fractions of it.
  wheelRemainder_ += event->angleDelta().y();
  const double steps = wheelRemainder_ / 120.0;
  wheelRemainder_ = 0;
  if (steps != 0) zoom(std::pow(1.1, steps));
  event->accept();
}

bool CloudView::event(QEvent* event) {
  switch (event->type()) {
    case QEvent::TouchBegin:
    case QEvent::TouchUpdate:
    case QEvent::TouchEnd:
    case QEvent::TouchCancel:
      return handleTouch(static_cast<QTouchEvent*>(event));
    default:
      return QOpenGLWidget::event(event);
  }
}

bool CloudView::handleTouch(QTouchEvent* event) {
  event->accept();
  std::vector<QPointF> down;
  for (const QEventPoint& p : event->points())
    if (p.state() != QEventPoint::Released) down.push_back(p.position());
  if (event->type() == QEvent::TouchEnd || event->type() == QEvent::TouchCancel) down.clear();
  const int count = static_cast<int>(down.size());
  if (count != touchPoints_) {
    // Gesture changes (finger added or lifted): restart from the current fingers.
    touchPoints_ = count;
    if (count == 1) {
      panStart_ = {down[0].x(), down[0].y()};
    } else if (count >= 2) {
      pinchStartDistance_ = std::hypot(down[1].x() - down[0].x(), down[1].y() - down[0].y());
      panStart_ = {(down[0].x() + down[1].x()) / 2, (down[0].y() + down[1].y()) / 2};
    }
    return true;
  }
  if (count == 1) {
    orbit(down[0].x() - panStart_[0], down[0].y() - panStart_[1]);
    panStart_ = {down[0].x(), down[0].y()};
  } else if (count >= 2) {
    const double distance = std::hypot(down[1].x() - down[0].x(), down[1].y() - down[0].y());
    const std::array<double, 2> centre = {(down[0].x() + down[1].x()) / 2,
                                          (down[0].y() + down[1].y()) / 2};
    if (pinchStartDistance_ > 1 && distance > 1) zoom(distance / pinchStartDistance_);
    pan(centre[0] - panStart_[0], -(centre[1] - panStart_[1]));
    pinchStartDistance_ = distance;
    panStart_ = centre;
  }
  return true;
}

}  // namespace pats::ui
