#pragma once
// Private to pats::ui: rasterising selections and tree nodes into what the views paint.

#include <QImage>
#include <QPainterPath>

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

/// A square thumbnail (side `size` px) of `node`: the snapshot image around the node's bounding
/// box, the node tinted green and the rest dimmed. Works on a subsampled grid, O(size²).
QImage nodeThumbnail(const session::Snapshot& snapshot, vision::NodeId node, int size);

}  // namespace pats::ui::detail
