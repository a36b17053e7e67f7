#pragma once
/// \file
/// \brief The operator station's 3D view: the executor's cloud preview with the selection
/// highlighted, the proposed gripper pose (ghost gripper and approach line) and the place target,
/// drawn by VTK off the GUI thread.
///
/// Threading: construct, call and destroy CloudView on the thread that runs the QApplication.
/// VTK lives on one render thread shared by every CloudView of the process, with an offscreen
/// OpenGL context per view: the setters only post the change there (they copy what they need and
/// return at once), the render thread applies the changes in order, renders one frame for
/// everything that arrived meanwhile and hands back an image, which the widget (a plain QWidget,
/// so the window needs no GL composition) just draws. The GUI thread never waits for a render,
/// except in the query functions marked "waits" (tests and tools). The render thread (named
/// "pats-cloud-render") runs kRenderThreadNice nicer than the GUI thread that started it; Mesa
/// llvmpipe's rasteriser threads ("llvmpipe-N", started on the GUI thread when GL is set up)
/// are given the same nice value when a view's context is first made.
/// Geometry is in the robot's `base` frame (x forward, z up), metres.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>
#include <QImage>
#include <QPointF>
#include <QWidget>

class QTouchEvent;

#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"

namespace pats::ui {

/// Sets the default QSurfaceFormat VTK needs: OpenGL 3.2 core profile, RGBA8, depth 24,
/// stencil 8, no multisampling. Call before the QApplication exists.
void configureDefaultSurfaceFormat();

namespace detail {
class CloudRenderer;
}

class CloudView : public QWidget {
  Q_OBJECT

 public:
  /// Nice increment of the shared render thread over the thread that starts it (the GUI's).
  static constexpr int kRenderThreadNice = 10;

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

  /// Wall time the render thread took for the last frame shown (VTK render + read-back), ms; 0
  /// before the first frame.
  double lastFrameMs() const;
  /// GUI-thread time of the last paint (drawing the rendered image), ms.
  double lastPaintMs() const;
  /// Frames received from the render thread since construction.
  std::uint64_t framesRendered() const;
  /// True when the image shown was rendered after every change made through this view (and
  /// after its last resize): what a screenshot needs to wait for. False before the first frame.
  bool frameCurrent() const;

  /// Points drawn of the current cloud (finite ones) and of those, highlighted. Waits until the
  /// changes made so far are applied on the render thread (at most one frame's render).
  std::size_t visiblePoints() const;
  std::size_t highlightedPoints() const;

  /// The cloud's point size in the last frame rendered, pixels: 4, larger when the camera is
  /// close enough that neighbouring preview points would leave gaps (up to 10); the selection
  /// is drawn 3 px larger. 0 before the first frame. Waits like visiblePoints.
  float pointSize() const;

  /// Current VTK camera (base frame, metres). Waits like visiblePoints.
  std::array<double, 3> cameraPosition() const;
  std::array<double, 3> cameraFocalPoint() const;

 signals:
  /// Emitted on the GUI thread for every frame received from the render thread.
  void frameRendered(double milliseconds);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void showEvent(QShowEvent* event) override;
  bool event(QEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  bool handleTouch(QTouchEvent* event);
  void sendSize();
  /// Called (queued) on the GUI thread with each rendered frame.
  void onFrame(QImage image, double milliseconds, std::uint64_t generation);

  std::unique_ptr<detail::CloudRenderer> renderer_;
  /// Changes posted to the render thread, and the one the shown image includes.
  std::uint64_t posted_ = 0;
  std::uint64_t shownGeneration_ = 0;
  QImage image_;
  QSize sentSize_;
  Qt::MouseButton dragButton_ = Qt::NoButton;
  QPointF lastMouse_;
  double lastFrameMs_ = 0;
  double lastPaintMs_ = 0;
  std::uint64_t frames_ = 0;
  bool autoFrame_ = false;
  double wheelRemainder_ = 0;
  /// Touch gesture state: fingers down, the last two-finger distance, the last (centre) point.
  int touchPoints_ = 0;
  double pinchStartDistance_ = 0;
  std::array<double, 2> panStart_{};
};

}  // namespace pats::ui
