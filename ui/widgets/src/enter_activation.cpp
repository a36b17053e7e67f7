#include "enter_activation.hpp"

#include <QAbstractButton>
#include <QKeyEvent>

namespace pats::ui::detail {

namespace {
bool isEnter(const QEvent* event) {
  const auto* k = static_cast<const QKeyEvent*>(event);
  return (k->key() == Qt::Key_Return || k->key() == Qt::Key_Enter) &&
         (k->modifiers() & ~Qt::KeypadModifier) == Qt::NoModifier;
}
}  // namespace

void EnterActivation::install(QAbstractButton& button) {
  static EnterActivation* const filter = new EnterActivation;  // lives as long as the program
  button.setFocusPolicy(Qt::TabFocus);
  button.installEventFilter(filter);
}

bool EnterActivation::eventFilter(QObject* watched, QEvent* event) {
  if ((event->type() == QEvent::ShortcutOverride || event->type() == QEvent::KeyPress) &&
      isEnter(event)) {
    auto* button = static_cast<QAbstractButton*>(watched);
    if (!button->isEnabled()) return false;
    event->accept();
    if (event->type() == QEvent::KeyPress && !static_cast<QKeyEvent*>(event)->isAutoRepeat())
      button->click();
    return true;
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace pats::ui::detail
