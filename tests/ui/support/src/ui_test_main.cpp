// The main of the UI tests: the GL default surface format must be set before the QApplication
// exists (OPERATOR_UI.md, "VTK inside Qt 6"); listing the tests needs no application, so CTest's
// discovery works even where no X server would start.
#include <gtest/gtest.h>
#include <QApplication>

#ifdef PATS_UI_TEST_WITH_CLOUD
#include "pats/ui/cloud_view.hpp"
#endif

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (GTEST_FLAG_GET(list_tests)) return RUN_ALL_TESTS();
#ifdef PATS_UI_TEST_WITH_CLOUD
  pats::ui::configureDefaultSurfaceFormat();
#endif
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
