#include "overlay_painter.hpp"

#include <QPainter>
#include <QPen>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace pats::ui::detail {

namespace {

constexpr int kFillAlpha = 80;       ///< selected pixels: translucent green
constexpr int kSubtractAlpha = 70;   ///< subtracted pixels: translucent red
constexpr double kThumbDim = 0.35;   ///< brightness of the pixels outside a thumbnail's node

constexpr double kWidestPen = 5.0;   ///< the active outline's halo (widget pixels)

QPen cosmeticPen(const QColor& c, double width, Qt::PenStyle style = Qt::SolidLine) {
  QPen pen(c, width, style, Qt::RoundCap, Qt::RoundJoin);
  pen.setCosmetic(true);
  return pen;
}

/// Leaves of `node` as a lookup table over leaf ids.
std::vector<std::uint8_t> leafTable(const vision::PartitionTree& tree, vision::NodeId node) {
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(tree.leafCount()), 0);
  const auto [begin, end] = tree.leafRange(node);
  const auto& order = tree.leafOrder();
  for (int r = begin; r < end; ++r) inside[static_cast<std::size_t>(order[r])] = 1;
  return inside;
}

}  // namespace

QImage toQImage(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  // A plain loop on the calling thread (about 0.5 ms at 640×480): QImage::convertToFormat
  // splits an image this large over Qt's global thread pool and waits for it, and a paint of
  // the scene view then slept up to 11 ms while those threads waited for a core (demo, 2 cores).
  QImage out(bgr.cols, bgr.rows, QImage::Format_RGB32);
  if (out.isNull()) return {};
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* s = bgr.ptr<std::uint8_t>(y);
    auto* d = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < bgr.cols; ++x, s += 3) d[x] = qRgb(s[2], s[1], s[0]);
  }
  return out;
}

cv::Mat1b nodeMask(const vision::PartitionTree& tree, vision::NodeId node, cv::Rect& box) {
  box = tree.boundingBox(node) & cv::Rect(0, 0, tree.width(), tree.height());
  cv::Mat1b mask(box.size(), 0);
  const auto inside = leafTable(tree, node);
  const cv::Mat1i& labels = tree.leafLabels();
  for (int y = 0; y < box.height; ++y) {
    const int* l = labels.ptr<int>(box.y + y) + box.x;
    auto* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < box.width; ++x) m[x] = inside[static_cast<std::size_t>(l[x])] ? 255 : 0;
  }
  return mask;
}

QPainterPath contourPath(const cv::Mat1b& mask, cv::Point offset) {
  QPainterPath path;
  if (mask.empty()) return path;
  // The contour runs through the centres of the border pixels (+0.5 in continuous
  // coordinates); the one-pixel frame closes regions that touch the image border.
  cv::Mat1b padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(padded, contours, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  for (const auto& c : contours) {
    if (c.empty()) continue;
    QPolygonF poly;
    poly.reserve(static_cast<qsizetype>(c.size()) + 1);
    for (const auto& p : c) poly << QPointF(p.x - 1 + offset.x + 0.5, p.y - 1 + offset.y + 0.5);
    poly << poly.front();
    path.addPolygon(poly);
  }
  return path;
}

SelectionOverlay buildSelectionOverlay(const session::Selection& selection) {
  SelectionOverlay out;
  const auto& tree = selection.snapshot().tree;
  const cv::Mat1b selected = selection.mask();
  out.fill = QImage(tree.width(), tree.height(), QImage::Format_ARGB32_Premultiplied);
  out.fill.fill(Qt::transparent);
  const QRgb green = qPremultiply(qRgba(qRed(kSelectionGreen), qGreen(kSelectionGreen),
                                        qBlue(kSelectionGreen), kFillAlpha));
  const QRgb red = qPremultiply(
      qRgba(qRed(kSubtractRed), qGreen(kSubtractRed), qBlue(kSubtractRed), kSubtractAlpha));
  for (int y = 0; y < selected.rows; ++y) {
    const auto* m = selected.ptr<std::uint8_t>(y);
    auto* f = reinterpret_cast<QRgb*>(out.fill.scanLine(y));
    for (int x = 0; x < selected.cols; ++x)
      if (m[x]) f[x] = green;
  }
  const auto& parts = selection.parts();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& part = parts[i];
    if (!part.subtract) continue;
    cv::Rect box;
    cv::Mat1b cleared = nodeMask(tree, part.node, box);
    cleared.setTo(0, selected(box));  // re-added later: not shown as subtracted
    for (int y = 0; y < box.height; ++y) {
      const auto* m = cleared.ptr<std::uint8_t>(y);
      auto* f = reinterpret_cast<QRgb*>(out.fill.scanLine(box.y + y)) + box.x;
      for (int x = 0; x < box.width; ++x)
        if (m[x]) f[x] = red;
    }
    out.subtractedOutline.addPath(contourPath(cleared, box.tl()));
  }
  const cv::Rect all = selection.boundingBox();
  if (!all.empty()) out.selectionOutline = contourPath(selected(all), all.tl());
  if (const auto active = selection.activeIndex(); active && !parts[*active].subtract) {
    cv::Rect box;
    cv::Mat1b mask = nodeMask(tree, parts[*active].node, box);
    out.activeOutline = contourPath(mask, box.tl());
  }
  return out;
}

void paintSelectionOverlay(QPainter& p, const SelectionOverlay& o,
                           const QTransform& imageToTarget) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  p.setRenderHint(QPainter::SmoothPixmapTransform, false);
  p.setTransform(imageToTarget);
  p.drawImage(QPointF(0, 0), o.fill);
  p.setBrush(Qt::NoBrush);
  p.setPen(cosmeticPen(QColor(kSubtractRed), 2.0, Qt::DashLine));
  p.drawPath(o.subtractedOutline);
  p.setPen(cosmeticPen(QColor(63, 208, 122, 200), 1.5));
  p.drawPath(o.selectionOutline);
  // The active segment: a dark halo under a bright border reads on any background.
  p.setPen(cosmeticPen(QColor(0, 0, 0, 150), kWidestPen));
  p.drawPath(o.activeOutline);
  p.setPen(cosmeticPen(QColor(kSelectionGreen), 3.0));
  p.drawPath(o.activeOutline);
  p.restore();
}

SelectionLayer renderSelectionLayer(const SelectionOverlay& o, const QTransform& imageToTarget,
                                    QSize targetSize, qreal dpr) {
  SelectionLayer out;
  // The fill lies inside the selection's and the subtracted parts' outlines.
  const QRectF imageBounds = o.selectionOutline.boundingRect()
                                 .united(o.subtractedOutline.boundingRect())
                                 .united(o.activeOutline.boundingRect());
  if (imageBounds.isEmpty() || targetSize.isEmpty() || dpr <= 0) return out;
  const int pad = static_cast<int>(std::ceil(kWidestPen)) + 2;
  const QRect bounds = imageToTarget.mapRect(imageBounds).toAlignedRect()
                           .adjusted(-pad, -pad, pad, pad)
                           .intersected(QRect(QPoint(0, 0), targetSize));
  if (bounds.isEmpty()) return out;
  out.offset = bounds.topLeft();
  out.image = QImage(QSize(static_cast<int>(std::ceil(bounds.width() * dpr)),
                           static_cast<int>(std::ceil(bounds.height() * dpr))),
                     QImage::Format_ARGB32_Premultiplied);
  out.image.setDevicePixelRatio(dpr);
  out.image.fill(Qt::transparent);
  QPainter p(&out.image);
  paintSelectionOverlay(p, o, imageToTarget * QTransform::fromTranslate(-bounds.x(), -bounds.y()));
  return out;
}

QImage nodeThumbnail(const session::Snapshot& snapshot, vision::NodeId node, int size) {
  const auto& tree = snapshot.tree;
  QImage out(size, size, QImage::Format_RGB32);
  out.fill(qRgb(0x16, 0x1C, 0x24));
  if (!tree.valid(node) || size <= 0) return out;
  // A square window around the node's box (a little margin), clipped to the image.
  const cv::Rect box = tree.boundingBox(node);
  const int side = std::max(box.width, box.height) * 11 / 10 + 2;
  const cv::Point centre(box.x + box.width / 2, box.y + box.height / 2);
  const double step = static_cast<double>(side) / size;
  const auto inside = leafTable(tree, node);
  const cv::Mat1i& labels = tree.leafLabels();
  const bool hasImage = !snapshot.image.empty() && snapshot.image.type() == CV_8UC3;
  for (int ty = 0; ty < size; ++ty) {
    const int y = centre.y - side / 2 + static_cast<int>(ty * step);
    if (y < 0 || y >= tree.height()) continue;
    auto* row = reinterpret_cast<QRgb*>(out.scanLine(ty));
    for (int tx = 0; tx < size; ++tx) {
      const int x = centre.x - side / 2 + static_cast<int>(tx * step);
      if (x < 0 || x >= tree.width()) continue;
      const bool in = inside[static_cast<std::size_t>(labels(y, x))] != 0;
      int r = 128, g = 128, b = 128;
      if (hasImage) {
        const auto& p = snapshot.image.at<cv::Vec3b>(y, x);
        b = p[0];
        g = p[1];
        r = p[2];
      }
      if (in) {  // a green tint keeps the object recognisable
        r = (r * 3 + qRed(kSelectionGreen)) / 4;
        g = (g * 3 + qGreen(kSelectionGreen)) / 4;
        b = (b * 3 + qBlue(kSelectionGreen)) / 4;
      } else {
        r = static_cast<int>(r * kThumbDim);
        g = static_cast<int>(g * kThumbDim);
        b = static_cast<int>(b * kThumbDim);
      }
      row[tx] = qRgb(r, g, b);
    }
  }
  return out;
}

}  // namespace pats::ui::detail
