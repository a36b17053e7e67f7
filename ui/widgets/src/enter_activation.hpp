#pragma once
// Enter / Return on a focused button clicks it. Space is the station's STOP everywhere, so the
// usual activation key of a focused button is Enter; the button takes the key before the
// window's Enter shortcut (Confirm) does. GUI thread only.

#include <QObject>

class QAbstractButton;

namespace pats::ui::detail {

class EnterActivation : public QObject {
 public:
  /// Makes `button` a tab stop that Enter / Return clicks (one shared filter for all buttons).
  static void install(QAbstractButton& button);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
};

}  // namespace pats::ui::detail
