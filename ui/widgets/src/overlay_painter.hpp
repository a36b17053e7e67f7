#pragma once
// Private to pats::ui: rasterising selections and tree nodes into what the views paint.

#include <QImage>
#include <QPainterPath>
#include <QPoint>
#include <QTransform>

class QPainter;

#include <opencv2/core.hpp>

#include "pats/session/selection.hpp"
#include "pats/session/snapshot.hpp"

namespace pats::ui::detail {

/// Colours shared by the views (ARGB).
inline constexpr QRgb kSelectionGreen = 0xFF3FD07A;
inline constexpr QRgb kSubtractRed = 0xFFFF5C5C;
inline constexpr QRgb kGraspAmber = 0xFFF5B83D;
inline constexpr QRgb kPlaceBlue = 0xFF4EA8F7;

/// The image (CV_8UC3 BGR) as a QImage that owns its pixels.
QImage toQImage(const cv::Mat& bgr);

/// Pixels of `node` inside its bounding box (255 inside); `box` receives that box.
cv::Mat1b nodeMask(const vision::PartitionTree& tree, vision::NodeId node, cv::Rect& box);

/// Outer borders and holes of `mask` as a path in image coordinates (pixel (u, v) covers the
/// square [u, u+1) × [v, v+1)), `mask` sitting at `offset`.
QPainterPath contourPath(const cv::Mat1b& mask, cv::Point offset);

/// What the scene view paints for a selection, in image coordinates.
struct SelectionOverlay {
  QImage fill;                      ///< image-sized, premultiplied ARGB: selected + subtracted
  QPainterPath selectionOutline;    ///< border of the whole selection
  QPainterPath activeOutline;       ///< border of the active segment
  QPainterPath subtractedOutline;   ///< borders of subtracted parts (where still cleared)
};
SelectionOverlay buildSelectionOverlay(const session::Selection& selection);

/// Paints `o` as the scene view shows a selection: the fill, then the outlines with cosmetic
/// (widget-pixel), antialiased pens; `imageToTarget` maps image to target coordinates. Leaves
/// the painter's state as it found it. Any thread (QPainter on a QImage).
void paintSelectionOverlay(QPainter& p, const SelectionOverlay& o, const QTransform& imageToTarget);

/// `o` painted once, as paintSelectionOverlay would under `imageToTarget` on a target of
/// `targetSize` logical pixels at device pixel ratio `dpr`, into a transparent premultiplied
/// layer: only the part the overlay covers (its outlines' bounds plus the widest pen), `offset`
/// its top-left in target coordinates. Drawing `image` at `offset` (identity transform,
/// SourceOver) gives the direct paint up to rounding. Null image when nothing is visible.
/// Any thread.
struct SelectionLayer {
  QImage image;  ///< premultiplied ARGB, devicePixelRatio dpr
  QPoint offset;
};
SelectionLayer renderSelectionLayer(const SelectionOverlay& o, const QTransform& imageToTarget,
                                    QSize targetSize, qreal dpr);

/// A square thumbnail (side `size` px) of `node`: the snapshot image around the node's bounding
/// box, the node tinted green and the rest dimmed. Works on a subsampled grid, O(size²).
QImage nodeThumbnail(const session::Snapshot& snapshot, vision::NodeId node, int size);

}  // namespace pats::ui::detail
