#include "pats/ui/cloud_view.hpp"

#include <chrono>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>
#include <QTouchEvent>
#include <QWheelEvent>
#include <QtDebug>

#include "cloud_renderer.hpp"
#include "cloud_scene.hpp"

namespace pats::ui {

using detail::CloudScene;

CloudView::CloudView(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_AcceptTouchEvents);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
  // Frames arrive on the render thread; they are handed to the GUI thread through the event
  // queue (dropped with the widget if it is gone by then).
  renderer_ = std::make_unique<detail::CloudRenderer>(
      [this](QImage image, double ms, std::uint64_t generation) {
        QMetaObject::invokeMethod(
            this,
            [this, image = std::move(image), ms, generation]() mutable {
              onFrame(std::move(image), ms, generation);
            },
            Qt::QueuedConnection);
      });
}

CloudView::~CloudView() {
  // Waits for the render thread to release this view's GL resources and scene.
  renderer_.reset();
}

void CloudView::onFrame(QImage image, double milliseconds, std::uint64_t generation) {
  image_ = std::move(image);
  lastFrameMs_ = milliseconds;
  shownGeneration_ = generation;
  ++frames_;
  update();
  emit frameRendered(milliseconds);
}

void CloudView::sendSize() {
  const double dpr = devicePixelRatioF();
  const QSize size(std::max(1, static_cast<int>(std::lround(width() * dpr))),
                   std::max(1, static_cast<int>(std::lround(height() * dpr))));
  if (size == sentSize_) return;
  sentSize_ = size;
  renderer_->setSize(++posted_, size.width(), size.height());
}

void CloudView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  sendSize();
}

void CloudView::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  sendSize();
}

void CloudView::paintEvent(QPaintEvent*) {
  const auto start = std::chrono::steady_clock::now();
  QPainter painter(this);
  if (image_.isNull()) {
    // Before the first frame: the bottom colour of the view's backdrop.
    painter.fillRect(rect(), QColor(18, 20, 26));
  } else {
    // During a resize the last frame is stretched until the new size's frame arrives.
    image_.setDevicePixelRatio(devicePixelRatioF());
    if (image_.size() == sentSize_) {
      painter.drawImage(QPointF(0, 0), image_);
    } else {
      painter.drawImage(QRectF(rect()), image_);
    }
  }
  lastPaintMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void CloudView::setCloud(std::shared_ptr<const session::PreviewCloud> cloud) {
  if (cloud && !cloud->consistent()) {
    qWarning("CloudView: inconsistent preview cloud (%dx%d, %zu xyz, %zu rgb values); view "
             "cleared",
             cloud->width, cloud->height, cloud->xyz.size(), cloud->rgb.size());
  }
  renderer_->post(++posted_, [cloud = std::move(cloud)](CloudScene& s) mutable {
    s.setCloud(std::move(cloud));
  });
}

void CloudView::setHighlight(const cv::Mat1b& mask) {
  renderer_->post(++posted_, [mask = mask.empty() ? cv::Mat1b() : cv::Mat1b(mask.clone())](
                                 CloudScene& s) { s.setHighlight(mask); });
}

void CloudView::showProposal(const std::optional<session::Proposal>& proposal) {
  renderer_->post(++posted_, [proposal](CloudScene& s) { s.showProposal(proposal); });
}

void CloudView::clearProposal() { showProposal(std::nullopt); }

void CloudView::setPlaceTarget(std::optional<std::array<double, 3>> point) {
  renderer_->post(++posted_, [point](CloudScene& s) { s.setPlaceTarget(point); });
}

void CloudView::clearPlaceTarget() { setPlaceTarget(std::nullopt); }

void CloudView::setViewpoint(std::optional<std::array<double, 3>> eye) {
  renderer_->post(++posted_, [eye](CloudScene& s) {
    s.setViewpoint(eye);
    if (s.defaultView()) s.resetView();
  });
}

void CloudView::setAutoFrame(bool on) {
  autoFrame_ = on;
  renderer_->post(++posted_, [on](CloudScene& s) { s.setAutoFrame(on); });
}

bool CloudView::autoFrame() const { return autoFrame_; }

void CloudView::resetView() {
  renderer_->post(++posted_, [](CloudScene& s) { s.resetView(); });
}

double CloudView::lastFrameMs() const { return lastFrameMs_; }
double CloudView::lastPaintMs() const { return lastPaintMs_; }
std::uint64_t CloudView::framesRendered() const { return frames_; }
bool CloudView::frameCurrent() const { return frames_ > 0 && shownGeneration_ == posted_; }
std::size_t CloudView::visiblePoints() const { return renderer_->sync().visiblePoints; }
std::size_t CloudView::highlightedPoints() const { return renderer_->sync().highlightedPoints; }
float CloudView::pointSize() const { return renderer_->sync().pointSize; }
std::array<double, 3> CloudView::cameraPosition() const {
  return renderer_->sync().cameraPosition;
}
std::array<double, 3> CloudView::cameraFocalPoint() const {
  return renderer_->sync().cameraFocalPoint;
}

void CloudView::orbit(double dx, double dy) {
  const int h = height();
  renderer_->post(++posted_, [dx, dy, h](CloudScene& s) { s.orbit(dx, dy, h); });
}

void CloudView::zoom(double factor) {
  renderer_->post(++posted_, [factor](CloudScene& s) { s.dolly(factor); });
}

void CloudView::pan(double dx, double dy) {
  const int h = height();
  renderer_->post(++posted_, [dx, dy, h](CloudScene& s) { s.pan(dx, dy, h); });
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
      return QWidget::event(event);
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
