// The scene view's cached selection layer (overlay_painter: renderSelectionLayer) against the
// direct paint of the same overlay on a real segmented mOSD scene: a selection with an added
// and a subtracted part, at the fit-to-view scale and zoomed in with a fractional pan. The
// layer drawn at its offset must give the direct paint up to rounding, and a layer made for
// another view transform must not (so the comparison can fail).
#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QPainter>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "overlay_painter.hpp"
#include "pats/session/selection.hpp"
#include "scene_fixture.hpp"

namespace pats::ui::testing {
namespace {

constexpr QSize kTarget(900, 700);

struct Diff {
  int maxChannel = 0;
  long pixelsOver8 = 0;
};

Diff compare(const QImage& a, const QImage& b) {
  Diff d;
  for (int y = 0; y < a.height(); ++y) {
    const auto* pa = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    const auto* pb = reinterpret_cast<const QRgb*>(b.constScanLine(y));
    for (int x = 0; x < a.width(); ++x) {
      const int m = std::max({std::abs(qRed(pa[x]) - qRed(pb[x])),
                              std::abs(qGreen(pa[x]) - qGreen(pb[x])),
                              std::abs(qBlue(pa[x]) - qBlue(pb[x]))});
      d.maxChannel = std::max(d.maxChannel, m);
      if (m > 8) ++d.pixelsOver8;
    }
  }
  return d;
}

class WidgetsSelectionLayer : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = realScene();
    if (scene_ == nullptr) GTEST_SKIP() << "shared data absent: " PATS_SHARED_DATA_DIR;
    ASSERT_GE(scene_->labelled.objects.size(), 2u);
    selection_ = std::make_unique<session::Selection>(scene_->snapshot);
    const cv::Point a = scene_->objectCentre(scene_->labelled.objects[0]);
    const cv::Point b = scene_->objectCentre(scene_->labelled.objects[1]);
    // A coarse segment around object A with A subtracted (red, dashed), then B added (active).
    ASSERT_TRUE(selection_->select(a.x, a.y).ok());
    const double areaA = selection_->area();
    for (int i = 0; i < 6 && selection_->area() < 2.0 * areaA; ++i)
      ASSERT_TRUE(selection_->up().ok());
    ASSERT_GT(selection_->area(), 1.5 * areaA);
    ASSERT_TRUE(selection_->subtract(a.x, a.y).ok());
    ASSERT_TRUE(selection_->add(b.x, b.y).ok());
    for (int i = 0; i < 12 && selection_->contains(a.x, a.y); ++i)
      ASSERT_TRUE(selection_->down().ok());  // B's part must not re-add A
    ASSERT_FALSE(selection_->contains(a.x, a.y));
    overlay_ = detail::buildSelectionOverlay(*selection_);
    ASSERT_FALSE(overlay_.subtractedOutline.isEmpty());
    ASSERT_FALSE(overlay_.activeOutline.isEmpty());
    background_ = QImage(kTarget, QImage::Format_RGB32);
    background_.fill(QColor(0x0B, 0x0F, 0x14));
  }
  QImage withImage(const QTransform& t) const {
    QImage out = background_;
    QPainter p(&out);
    p.setTransform(t);
    p.drawImage(QPointF(0, 0), detail::toQImage(scene_->labelled.image));
    return out;
  }
  QImage direct(const QTransform& t) const {
    QImage out = withImage(t);
    QPainter p(&out);
    detail::paintSelectionOverlay(p, overlay_, t);
    return out;
  }
  QImage cached(const QTransform& t, const QTransform& layerTransform) const {
    QImage out = withImage(t);
    const auto layer = detail::renderSelectionLayer(overlay_, layerTransform, kTarget, 1.0);
    EXPECT_FALSE(layer.image.isNull());
    QPainter p(&out);
    p.drawImage(QPointF(layer.offset), layer.image);
    return out;
  }

  const RealScene* scene_ = nullptr;
  std::unique_ptr<session::Selection> selection_;
  detail::SelectionOverlay overlay_;
  QImage background_;
};

// The camera image as the scene view draws it: BGR bytes to 0xffRRGGBB, row by row (also from
// a region of a larger image, whose rows are not contiguous).
TEST(ToQImage, ConvertsBgrRowsIncludingARegionOfALargerImage) {
  cv::Mat3b big(40, 50, cv::Vec3b(0, 0, 0));
  for (int y = 0; y < big.rows; ++y)
    for (int x = 0; x < big.cols; ++x) big(y, x) = cv::Vec3b(static_cast<uchar>(x), static_cast<uchar>(y), 200);
  const cv::Mat roi = big(cv::Rect(7, 5, 21, 13));
  const QImage out = detail::toQImage(roi);
  ASSERT_EQ(out.size(), QSize(21, 13));
  EXPECT_EQ(out.format(), QImage::Format_RGB32);
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{20, 12}, std::pair{9, 4}})
    EXPECT_EQ(out.pixel(x, y), qRgb(200, 5 + y, 7 + x)) << x << "," << y;
  EXPECT_TRUE(detail::toQImage(cv::Mat()).isNull());
  EXPECT_TRUE(detail::toQImage(cv::Mat1b(4, 4, uchar(0))).isNull()) << "not BGR";
}

TEST_F(WidgetsSelectionLayer, DrawnLayerEqualsTheDirectPaint) {
  const QTransform fit = QTransform::fromTranslate(10, 20.5).scale(1.3, 1.3);
  const QTransform zoomed = QTransform::fromTranslate(-310.25, -140.75).scale(3.1, 3.1);
  for (const QTransform& t : {fit, zoomed}) {
    const QImage d = direct(t);
    const QImage c = cached(t, t);
    const Diff overlayShown = compare(d, withImage(t));
    const Diff diff = compare(d, c);
    std::printf("scale %.1f: overlay changes %ld px; cached vs direct: max %d, %ld px > 8\n",
                t.m11(), overlayShown.pixelsOver8, diff.maxChannel, diff.pixelsOver8);
    EXPECT_GT(overlayShown.pixelsOver8, 2000) << "the overlay must be visible";
    EXPECT_LE(diff.maxChannel, 3);
  }
  // A layer made for another transform is not the direct paint: the comparison can fail.
  const Diff wrong = compare(direct(fit), cached(fit, QTransform(fit).translate(3, 0)));
  EXPECT_GT(wrong.pixelsOver8, 500);
}

TEST_F(WidgetsSelectionLayer, CoversOnlyTheOverlayAndNothingWhenOffScreen) {
  const QTransform fit = QTransform::fromTranslate(10, 20.5).scale(1.3, 1.3);
  // One object selected: the layer is about its bounding box, not the whole view.
  session::Selection one(scene_->snapshot);
  const cv::Point a = scene_->objectCentre(scene_->labelled.objects[0]);
  ASSERT_TRUE(one.select(a.x, a.y).ok());
  const auto small = detail::buildSelectionOverlay(one);
  const auto layer = detail::renderSelectionLayer(small, fit, kTarget, 1.0);
  ASSERT_FALSE(layer.image.isNull());
  const QRect box = fit.mapRect(QRectF(one.boundingBox().x, one.boundingBox().y,
                                       one.boundingBox().width, one.boundingBox().height))
                        .toAlignedRect();
  const QRect covered(layer.offset, layer.image.size());
  std::printf("object box %dx%d, layer %dx%d\n", box.width(), box.height(), covered.width(),
              covered.height());
  EXPECT_TRUE(covered.contains(box.intersected(QRect(QPoint(0, 0), kTarget))));
  EXPECT_LE(covered.width(), box.width() + 20);
  EXPECT_LE(covered.height(), box.height() + 20);
  EXPECT_TRUE(QRect(QPoint(0, 0), kTarget).contains(covered));
  const auto off = detail::renderSelectionLayer(
      overlay_, QTransform::fromTranslate(5000, 5000), kTarget, 1.0);
  EXPECT_TRUE(off.image.isNull());
  const auto hiDpi = detail::renderSelectionLayer(small, fit, kTarget, 2.0);
  EXPECT_EQ(hiDpi.image.width(), 2 * layer.image.width());
  EXPECT_EQ(hiDpi.image.devicePixelRatio(), 2.0);
}

}  // namespace
}  // namespace pats::ui::testing

int main(int argc, char** argv) {
  QGuiApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
