#pragma once
// The tree browser's painted rows as an accessible list: the LadderList (role List) has one
// child per row (role ListItem, named by the row's description, selected when it is the active
// scale, focused when it is the keyboard's row while the list has the focus; its press action
// jumps to the scale). Private to pats::ui; GUI thread only.

#include <QAccessibleWidget>
#include <QPointer>
#include <vector>

namespace pats::ui {

class LadderList;

namespace detail {

class LadderListAccessible : public QAccessibleWidget {
 public:
  explicit LadderListAccessible(LadderList* list);
  ~LadderListAccessible() override;

  int childCount() const override;
  QAccessibleInterface* child(int index) const override;
  int indexOfChild(const QAccessibleInterface* child) const override;
  QAccessibleInterface* childAt(int x, int y) const override;
  QAccessibleInterface* focusChild() const override;

 private:
  LadderList* list() const;
  /// Row interfaces made so far (registered with QAccessible, which owns them), by row.
  mutable std::vector<QAccessible::Id> rows_;
};

class LadderRowAccessible : public QAccessibleInterface, public QAccessibleActionInterface {
 public:
  LadderRowAccessible(LadderList* list, int row);

  bool isValid() const override;
  QObject* object() const override { return nullptr; }
  QWindow* window() const override;
  QAccessibleInterface* parent() const override;
  QAccessibleInterface* child(int) const override { return nullptr; }
  int childCount() const override { return 0; }
  int indexOfChild(const QAccessibleInterface*) const override { return -1; }
  QAccessibleInterface* childAt(int, int) const override { return nullptr; }
  QString text(QAccessible::Text t) const override;
  void setText(QAccessible::Text, const QString&) override {}
  QRect rect() const override;
  QAccessible::Role role() const override { return QAccessible::ListItem; }
  QAccessible::State state() const override;
  void* interface_cast(QAccessible::InterfaceType type) override;

  QStringList actionNames() const override;
  void doAction(const QString& actionName) override;
  QStringList keyBindingsForAction(const QString& actionName) const override;

 private:
  QPointer<LadderList> list_;
  int row_;
};

/// The QAccessible factory for LadderList (installed once by the tree browser).
QAccessibleInterface* ladderAccessibleFactory(const QString& className, QObject* object);

}  // namespace detail
}  // namespace pats::ui
