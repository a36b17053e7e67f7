#pragma once
/// \file
/// \brief The operator station's 3D view: the executor's cloud preview with the selection
/// highlighted, the proposed gripper pose (ghost gripper and approach line) and the place target,
/// drawn by VTK inside a Qt 6 QOpenGLWidget (OPERATOR_UI.md, "VTK inside Qt 6").
///
/// Everything here lives on the GUI thread: construct, call and destroy CloudView from the thread
/// that runs the QApplication; VTK is only touched there (and only renders inside paintGL).
/// Geometry is in the robot's `base` frame (x forward, z up), metres.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>
#include <QOpenGLWidget>
#include <QPointF>

class QOpenGLContext;
class QTouchEvent;

#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"

namespace pats::ui {

/// Sets the default QSurfaceFormat VTK needs: OpenGL 3.2 core profile, RGBA8, depth 24,
/// stencil 8, no multisampling. Call before the QApplication exists.
void configureDefaultSurfaceFormat();

namespace detail {
class CloudScene;
}

class CloudView : public QOpenGLWidget {
  Q_OBJECT

 public:
  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;
  CloudView(const CloudView&) = delete;
  CloudView& operator=(const CloudView&) = delete;

  /// Shows `cloud` (frame "base", metres; NaN points skipped; colours from its rgb, grey when it
  /// has none). The view keeps the pointer. nullptr or an inconsistent cloud (see
  /// PreviewCloud::consistent) clears the view; an inconsistent one also logs a warning. The
  /// first cloud shown sets the default camera (resetView); later clouds keep the operator's view.
  /// The current highlight mask is re-applied to the new cloud.
  void setCloud(std::shared_ptr<const session::PreviewCloud> cloud);

  /// Highlights the points under `mask` (camera-image size, nonzero = selected); preview point
  /// (row, col) maps to mask pixel (col · mask.cols / width, row · mask.rows / height). An empty
  /// mask clears the highlight. The mask is copied.
  void setHighlight(const cv::Mat1b& mask);

  /// Shows a feasible proposal as a translucent ghost gripper (hand frame: z = approach towards
  /// the object, y = finger opening; fingers gripperWidth apart, tips at pose.position) and its
  /// approach path: a line from pose.position back along -approach for approachLength. nullopt or
  /// an infeasible proposal (or one with a non-finite position or a zero quaternion) hides the
  /// ghost; gripperWidth is clamped to 0 … 0.3 m, approachLength to 2 m.
  void showProposal(const std::optional<session::Proposal>& proposal);
  void clearProposal();

  /// Marks the place target (metres, base frame) with a ring, pin and ball; nullopt or a
  /// non-finite point hides the marker.
  void setPlaceTarget(std::optional<std::array<double, 3>> point);
  void clearPlaceTarget();

  /// The robot camera's position in base (e.g. from /tf_static), used by resetView to look from
  /// the camera's side. Without it the default eye sits above the base origin (the robot's side).
  /// Re-frames at once unless the operator has moved the camera since the last reset.
  void setViewpoint(std::optional<std::array<double, 3>> eye);

  /// Auto-frame (off by default): while the operator has not moved the camera since the last
  /// reset, the default view frames the selection (20 points or more), the ghost gripper and the
  /// place target — at least 0.35 m tall at the focus — instead of the whole cloud, and follows
  /// them as they change. Without a selection the whole cloud is framed as usual.
  void setAutoFrame(bool on);
  bool autoFrame() const;

  /// Camera back to the default: from the viewpoint's direction, 99.5 % of the points in view,
  /// centred. A resize re-frames while the camera has not been moved since.
  void resetView();

  /// The camera moves the mouse and touch gestures make (also for keys or tests): orbit about
  /// the focal point by a drag of (dx, dy) logical pixels (a drag across the view's height turns
  /// 180°), zoom by `factor` (> 1 closer), pan so the content follows a drag of (dx, dy) (y up).
  /// Input: left drag orbits, right / middle / shift+left drag pans, wheel zooms (10 % a notch),
  /// double click resets; one finger orbits, two fingers pinch-zoom and pan.
  void orbit(double dx, double dy);
  void zoom(double factor);
  void pan(double dx, double dy);

  /// Wall time of the last frame in paintGL (VTK render + blit + glFinish), ms; 0 before the
  /// first frame.
  double lastFrameMs() const;
  /// Frames rendered since construction.
  std::uint64_t framesRendered() const;
  /// Points drawn of the current cloud (finite ones) and of those, highlighted.
  std::size_t visiblePoints() const;
  std::size_t highlightedPoints() const;

  /// Current VTK camera (base frame, metres).
  std::array<double, 3> cameraPosition() const;
  std::array<double, 3> cameraFocalPoint() const;

 signals:
  /// Emitted after every frame rendered in paintGL.
  void frameRendered(double milliseconds);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  bool event(QEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void releaseGraphics();
  bool handleTouch(QTouchEvent* event);

  std::unique_ptr<detail::CloudScene> scene_;
  bool initialised_ = false;  ///< VTK set up on the current GL context
  const QOpenGLContext* watchedContext_ = nullptr;  ///< whose destruction releases VTK's GL
  Qt::MouseButton dragButton_ = Qt::NoButton;
  QPointF lastMouse_;
  double lastFrameMs_ = 0;
  std::uint64_t frames_ = 0;
  double wheelRemainder_ = 0;
  /// Touch gesture state: fingers down, the last two-finger distance, the last (centre) point.
  int touchPoints_ = 0;
  double pinchStartDistance_ = 0;
  std::array<double, 2> panStart_{};
};

}  // namespace pats::ui
