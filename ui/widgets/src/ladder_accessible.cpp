#include "ladder_accessible.hpp"

#include "ladder_list.hpp"

namespace pats::ui::detail {

LadderListAccessible::LadderListAccessible(LadderList* list)
    : QAccessibleWidget(list, QAccessible::List) {}

LadderListAccessible::~LadderListAccessible() {
  for (const QAccessible::Id id : rows_) QAccessible::deleteAccessibleInterface(id);
}

LadderList* LadderListAccessible::list() const { return static_cast<LadderList*>(widget()); }

int LadderListAccessible::childCount() const { return static_cast<int>(list()->rungs().size()); }

QAccessibleInterface* LadderListAccessible::child(int index) const {
  if (index < 0 || index >= childCount()) return nullptr;
  // A row's interface reads its row live, so one per index serves every ladder shown.
  while (static_cast<int>(rows_.size()) <= index)
    rows_.push_back(QAccessible::registerAccessibleInterface(
        new LadderRowAccessible(list(), static_cast<int>(rows_.size()))));
  return QAccessible::accessibleInterface(rows_[static_cast<std::size_t>(index)]);
}

int LadderListAccessible::indexOfChild(const QAccessibleInterface* child) const {
  for (std::size_t i = 0; i < rows_.size() && static_cast<int>(i) < childCount(); ++i)
    if (QAccessible::accessibleInterface(rows_[i]) == child) return static_cast<int>(i);
  return -1;
}

QAccessibleInterface* LadderListAccessible::childAt(int x, int y) const {
  const QPoint local = list()->mapFromGlobal(QPoint(x, y));
  if (!list()->rect().contains(local)) return nullptr;
  const int row = list()->rowAt(local.y());
  return row < 0 ? nullptr : child(row);
}

QAccessibleInterface* LadderListAccessible::focusChild() const {
  return list()->hasFocus() ? child(list()->currentRow()) : nullptr;
}

LadderRowAccessible::LadderRowAccessible(LadderList* list, int row) : list_(list), row_(row) {}

bool LadderRowAccessible::isValid() const {
  return list_ && row_ < static_cast<int>(list_->rungs().size());
}

QWindow* LadderRowAccessible::window() const {
  return list_ ? list_->window()->windowHandle() : nullptr;
}

QAccessibleInterface* LadderRowAccessible::parent() const {
  return list_ ? QAccessible::queryAccessibleInterface(list_.data()) : nullptr;
}

QString LadderRowAccessible::text(QAccessible::Text t) const {
  if (!isValid()) return {};
  switch (t) {
    case QAccessible::Name:
      return list_->rungs()[static_cast<std::size_t>(row_)].description();
    case QAccessible::Description:
      return LadderList::tr("Jumps the active segment to this scale");
    default:
      return {};
  }
}

QRect LadderRowAccessible::rect() const {
  if (!isValid()) return {};
  const QRect r = LadderList::rowRect(row_, list_->width());
  return {list_->mapToGlobal(r.topLeft()), r.size()};
}

QAccessible::State LadderRowAccessible::state() const {
  QAccessible::State s;
  if (!isValid()) {
    s.invalid = true;
    return s;
  }
  s.selectable = true;
  s.focusable = true;
  s.selected = list_->rungs()[static_cast<std::size_t>(row_)].active;
  s.focused = list_->hasFocus() && list_->currentRow() == row_;
  s.invisible = !list_->isVisible();
  return s;
}

void* LadderRowAccessible::interface_cast(QAccessible::InterfaceType type) {
  return type == QAccessible::ActionInterface ? static_cast<QAccessibleActionInterface*>(this)
                                              : nullptr;
}

QStringList LadderRowAccessible::actionNames() const { return {pressAction()}; }

void LadderRowAccessible::doAction(const QString& actionName) {
  if (actionName == pressAction() && isValid()) list_->activate(row_);
}

QStringList LadderRowAccessible::keyBindingsForAction(const QString& actionName) const {
  return actionName == pressAction() ? QStringList{QStringLiteral("Return")} : QStringList{};
}

QAccessibleInterface* ladderAccessibleFactory(const QString& className, QObject* object) {
  if (className == QLatin1String(LadderList::staticMetaObject.className()) && object != nullptr &&
      object->isWidgetType())
    return new LadderListAccessible(static_cast<LadderList*>(object));
  return nullptr;
}

}  // namespace pats::ui::detail
