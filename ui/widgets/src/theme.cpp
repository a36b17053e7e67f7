#include "pats/ui/theme.hpp"

#include <QApplication>
#include <QFile>
#include <QFont>
#include <QFontDatabase>
#include <QStyleFactory>

// Q_INIT_RESOURCE must be used outside any namespace; the resources live in this static library.
static void initUiResources() { Q_INIT_RESOURCE(ui); }

namespace pats::ui {

namespace {
constexpr int kFontPixelSize = 14;
}

bool applyTheme(QApplication& app) {
  initUiResources();
  const int regular = QFontDatabase::addApplicationFont(":/pats/ui/fonts/DejaVuSans.ttf");
  QFontDatabase::addApplicationFont(":/pats/ui/fonts/DejaVuSans-Bold.ttf");
  QFile sheet(":/pats/ui/operator.qss");
  if (regular < 0 || !sheet.open(QIODevice::ReadOnly)) return false;
  app.setStyle(QStyleFactory::create("Fusion"));
  QFont font(QFontDatabase::applicationFontFamilies(regular).value(0, "DejaVu Sans"));
  font.setPixelSize(kFontPixelSize);
  font.setHintingPreference(QFont::PreferNoHinting);
  app.setFont(font);
  app.setStyleSheet(QString::fromUtf8(sheet.readAll()));
  app.setWindowIcon(applicationIcon());
  app.setEffectEnabled(Qt::UI_AnimateMenu, false);
  app.setEffectEnabled(Qt::UI_AnimateCombo, false);
  app.setEffectEnabled(Qt::UI_AnimateTooltip, false);
  app.setEffectEnabled(Qt::UI_FadeTooltip, false);
  return true;
}

QIcon themeIcon(const QString& name) {
  initUiResources();
  return QIcon(":/pats/ui/icons/" + name + ".svg");
}

QIcon applicationIcon() { return themeIcon("pats-operator"); }

}  // namespace pats::ui
