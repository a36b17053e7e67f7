// The stale / lost cues of the scene view: with the link lost the live image is greyed, its
// badge says LINK LOST in red (not a green LIVE), the age chip says how old the camera image
// is and the hint says what to do; a stale camera with the executor alive says STALE in amber.
// A new healthy frame brings the live look back.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "harness.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/test/golden.hpp"

namespace pats::ui::testing {
namespace {

int saturation(QRgb c) {
  return std::max({qRed(c), qGreen(c), qBlue(c)}) - std::min({qRed(c), qGreen(c), qBlue(c)});
}

class LinkCues : public OperatorWindowTest {
 protected:
  /// Pixels of the image's middle third where the camera shows colour (saturation > 40).
  std::vector<QPoint> colourfulPixels() {
    const QImage img = h_->window.sceneView().grab().toImage();
    std::vector<QPoint> out;
    for (int y = img.height() / 3; y < 2 * img.height() / 3; y += 7)
      for (int x = img.width() / 3; x < 2 * img.width() / 3; x += 7)
        if (saturation(img.pixel(x, y)) > 40) out.emplace_back(x, y);
    return out;
  }
  /// Largest saturation over `pixels` of the view as drawn now.
  int maxSaturationAt(const std::vector<QPoint>& pixels) {
    const QImage img = h_->window.sceneView().grab().toImage();
    int most = 0;
    for (const QPoint& p : pixels) most = std::max(most, saturation(img.pixel(p)));
    return most;
  }
  static constexpr QRgb kLiveGreen = 0x3FD07A;
};

TEST_F(LinkCues, LinkLostGreysTheImageAndSaysWhatToDo) {
  SceneView& view = h_->window.sceneView();
  test::settle(100);
  const std::vector<QPoint> colourful = colourfulPixels();
  ASSERT_GE(colourful.size(), 20u) << "the scene has colour to grey out";
  EXPECT_EQ(view.badge().text, "LIVE");
  EXPECT_FALSE(view.imageGreyed());

  h_->loseLink(6.5);
  EXPECT_TRUE(view.imageGreyed());
  EXPECT_EQ(view.badge().text, "LINK LOST");
  EXPECT_NE(view.badge().colour.rgb() & 0xFFFFFF, kLiveGreen);
  EXPECT_GT(view.badge().colour.red(), 200) << "an alarm colour";
  EXPECT_EQ(view.ageText(), "camera 6.5 s old");
  EXPECT_EQ(view.hintText(), "Link to the robot lost — waiting for it; check the robot / network");
  EXPECT_EQ(view.accessibleDescription(), view.hintText());
  EXPECT_TRUE(h_->window.statusStrip().executorText().startsWith("LINK LOST"));
  EXPECT_TRUE(test::waitUntil([&] { return maxSaturationAt(colourful) <= 6; }))
      << "greyed: max saturation " << maxSaturationAt(colourful);

  // The executor back and a new frame: live again, in colour.
  h_->controller.setLinkHealth(Harness::healthy());
  h_->controller.setLiveFrame({h_->clock.now() - 40 * kMs, "camera", scene_->labelled.image});
  EXPECT_FALSE(view.imageGreyed());
  EXPECT_EQ(view.badge().text, "LIVE");
  EXPECT_TRUE(test::waitUntil([&] { return maxSaturationAt(colourful) > 40; }));
}

TEST_F(LinkCues, AStaleCameraSaysStaleInAmber) {
  SceneView& view = h_->window.sceneView();
  LinkHealth h = Harness::healthy();
  h.topics[0].ageSeconds = 3.0;  // camera
  h.topics[0].stale = true;
  h.topics[0].rateHz = 0;
  h_->controller.setLinkHealth(h);
  h_->clock.advance(3000 * kMs);
  h_->window.update();
  EXPECT_TRUE(view.imageGreyed());
  EXPECT_EQ(view.badge().text, "STALE");
  EXPECT_NE(view.badge().colour.rgb() & 0xFFFFFF, kLiveGreen);
  EXPECT_EQ(view.ageText(), "camera 3.0 s old");
  EXPECT_TRUE(view.hintText().contains("check the camera")) << view.hintText().toStdString();
  EXPECT_EQ(h_->window.statusStrip().executorText(), "READY") << "the robot itself is fine";
  EXPECT_TRUE(test::matchesGolden(h_->grab(), "operator_camera_stale"));
}

}  // namespace
}  // namespace pats::ui::testing
