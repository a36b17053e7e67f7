#pragma once
/// \file
/// \brief The scene view: the camera image (live, or the frozen snapshot while selecting) with
/// the selection (green border around the active segment, translucent fill, subtracted parts in
/// red), the tap preview, grasp / place markers, the ghost gripper of the proposal, a frame-age
/// badge and a hint line. Tap to act; hover (mouse) or press-and-hold (touch) previews a tap;
/// pinch or wheel zooms, drag pans when zoomed. With the keyboard focus (Tab) a pixel cursor
/// shows: arrows move it (Shift: big steps), Enter taps there (Confirm keeps Enter while a
/// proposal is offered; tapAtCursor() taps in every state). A stale camera or a lost link greys
/// the live image and says so in the badge and the hint (StationStatus). GUI thread only (the
/// selection's overlay and the scaled camera image are made on private background threads, see
/// selectionOverlayCurrent).

#include <QElapsedTimer>
#include <QImage>
#include <QPainterPath>
#include <QTimer>
#include <QWidget>
#include <utility>
#include <cstdint>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "pats/ui/image_projection.hpp"

class QGestureEvent;

namespace pats::ui {

class OperatorController;

class SceneView : public QWidget {
  Q_OBJECT

 public:
  /// `controller` is borrowed and must outlive the view.
  explicit SceneView(OperatorController& controller, QWidget* parent = nullptr);
  ~SceneView() override;

  /// Widget position of image pixel `px` (its centre) under the current zoom and pan.
  QPointF widgetPointOf(cv::Point px) const;
  /// Image pixel under widget position `p`; nullopt off the image.
  std::optional<cv::Point> imagePixelAt(QPointF p) const;
  /// Back to the whole image in view.
  void fitToView();
  /// Zooms by `factor` about widget point `anchor`.
  void zoomBy(double factor, QPointF anchor);
  double zoom() const { return zoom_; }
  /// Size of the shown image (pixels); empty before the first frame.
  QSize imageSize() const { return shown_.size(); }

  /// True when the selection painted is the current one (its overlay has been built), or no
  /// selection is shown. A new selection or edit is built and painted once into a layer on a
  /// background thread; the GUI thread then only draws that layer (and, while the view is
  /// zoomed or panned away from the layer's transform, paints the overlay directly).
  bool selectionOverlayCurrent() const;

  /// Time spent in paintEvent (GUI thread), for the figures; how the selection was painted
  /// (its cached layer drawn, or painted directly because the view had moved).
  struct PaintStats {
    long paints = 0;
    double totalMs = 0, maxMs = 0;  ///< wall time
    double maxCpuMs = 0;            ///< GUI-thread CPU time of the costliest paint
    long layerBlits = 0, directPaints = 0;
    /// Paints that drew the camera image from its pre-scaled copy (the others scaled it).
    long imageBlits = 0;
    /// Of those, the paints of a new frame that drew the previous frame's copy while the new
    /// one was being scaled (same view, same image size).
    long previousFrameBlits = 0;
    /// Paints that scaled the camera image themselves (no copy for this view yet: the first
    /// frame, a zoom or pan, a resize), and the longest of those draws, ms wall.
    long imageDirectDraws = 0;
    double imageDirectMaxMs = 0;
  };
  const PaintStats& paintStats() const { return paintStats_; }
  void resetPaintStats() { paintStats_ = {}; }

  /// The keyboard's pixel cursor (image pixel; the image centre until moved or tapped).
  cv::Point cursorPixel() const;
  /// Taps at the keyboard cursor, as a tap of the pointer there would.
  void tapAtCursor();

  /// The badge at the top left: what the image is (LIVE, SNAPSHOT, STALE, LINK LOST).
  struct Badge {
    QString text;
    QColor colour;
  };
  Badge badge() const;
  /// The image age chip at the top right ("frame 40 ms", "camera 6.5 s old").
  QString ageText() const;
  /// The hint line at the bottom: what to do now.
  QString hintText() const;
  /// True while the live image is greyed out (stale camera or lost link).
  bool imageGreyed() const;

  QSize sizeHint() const override { return {720, 540}; }
  QSize minimumSizeHint() const override { return {320, 240}; }

 protected:
  bool event(QEvent* e) override;
  void paintEvent(QPaintEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void focusInEvent(QFocusEvent* e) override;
  void focusOutEvent(QFocusEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void leaveEvent(QEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  struct Preview;
  void refreshImage();
  void refreshOverlay();
  /// Draws the camera image from its pre-scaled copy when that was made for this transform
  /// and size (a plain blit); false when there is none yet (one is then asked for).
  bool drawScaledImage(QPainter& p, const QTransform& t);
  /// Starts scaling shown_ for this view on the frame thread (once the running job is done,
  /// if one is); the result replaces scaled_ and repaints.
  void requestScaledImage(const QTransform& t, qreal dpr, bool grey);
  void refreshProjection();
  void updatePreview(QPointF widgetPos);
  void clearPreview();
  bool gestureEvent(QGestureEvent* e);
  QTransform imageToWidget() const;
  void clampPan();

  void paintSelection(QPainter& p, const QTransform& t);
  void paintPreview(QPainter& p, const QTransform& t);
  void paintMarkers(QPainter& p, const QTransform& t);
  void paintGhostGripper(QPainter& p, const QTransform& t);
  void paintBadges(QPainter& p);
  void paintHint(QPainter& p);
  void paintCursor(QPainter& p, const QTransform& t);
  /// The hint's text and accent colour.
  std::pair<QString, QColor> hint() const;
  void moveCursor(int dx, int dy);
  /// Repaints when the stale / lost cues change (and, while greyed, as the age grows).
  void onHealthChanged();

  OperatorController& controller_;
  // What is shown, and the caches built from it.
  const void* shownSource_ = nullptr;  ///< data pointer of the Mat behind shown_
  QImage shown_;
  struct Overlay;
  std::unique_ptr<Overlay> overlay_;
  struct OverlayJobs;
  std::unique_ptr<OverlayJobs> jobs_;
  /// The shown image scaled to the view (made on the frame thread): drawn with no transform,
  /// so no paint scales a 640×480 image (Qt 6.4 splits such a draw over its global thread pool
  /// and the GUI thread sleeps until it is done).
  struct ScaledImage {
    QImage source;  ///< what it was made from (shares shown_'s pixels)
    QTransform transform;
    QSize size;
    qreal dpr = 1;
    bool grey = false;  ///< desaturated (stale camera, lost link)
    QImage image;   ///< the visible part of the image in widget pixels
    QPoint offset;  ///< its top left, widget coordinates
  };
  std::unique_ptr<ScaledImage> scaled_;
  const void* projectionCloud_ = nullptr;
  std::optional<ImageProjection> projection_;
  std::unique_ptr<Preview> preview_;
  // View transform: zoom_ ≥ 1 relative to fit, pan_ in widget pixels.
  double zoom_ = 1;
  QPointF pan_;
  // Pointer state.
  bool pressed_ = false;
  bool dragging_ = false;
  bool holding_ = false;
  bool gestureActive_ = false;
  QPointF pressPos_, lastPos_;
  QTimer holdTimer_;
  PaintStats paintStats_;
  std::optional<cv::Point> cursor_;  ///< keyboard cursor, image pixel
  QString cueKey_;                   ///< badge + age + hint last painted by onHealthChanged
};

}  // namespace pats::ui
