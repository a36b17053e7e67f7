// The operator window's accessibility tree, walked from the main window down with
// QAccessible::queryAccessibleInterface as an assistive technology would: every control
// (buttons, the lists, anything that takes the keyboard focus) has a name and a description,
// and the tree browser's painted rows are a list with one item per row, named by the row,
// the active scale selected and the keyboard's row focused.
#include <gtest/gtest.h>

#include <QAccessible>
#include <QAccessibleInterface>
#include <functional>
#include <string>
#include <vector>

#include "harness.hpp"
#include "pats/ui/tree_browser.hpp"

namespace pats::ui::testing {
namespace {

bool isControl(const QAccessibleInterface* iface) {
  switch (iface->role()) {
    case QAccessible::PushButton:
    case QAccessible::CheckBox:
    case QAccessible::RadioButton:
    case QAccessible::List:
    case QAccessible::ListItem:
    case QAccessible::ComboBox:
    case QAccessible::SpinBox:
    case QAccessible::Slider:
      return true;
    default:
      break;
  }
  const QObject* o = iface->object();
  return o != nullptr && o->isWidgetType() &&
         (static_cast<const QWidget*>(o)->focusPolicy() & Qt::TabFocus) != 0;
}

std::string describe(const QAccessibleInterface* iface) {
  const QObject* o = iface->object();
  return std::string(o ? o->metaObject()->className() : "(no object)") + " '" +
         (o ? o->objectName().toStdString() : std::string()) + "' role " +
         std::to_string(iface->role());
}

struct Walk {
  int controls = 0;
  std::vector<const QAccessibleInterface*> listItems;
  std::vector<std::string> unnamed, undescribed;
};

void walk(QAccessibleInterface* iface, Walk& w, int depth = 0) {
  ASSERT_NE(iface, nullptr);
  ASSERT_LT(depth, 40) << "the tree has a cycle";
  if (!iface->isValid() || iface->state().invisible) return;
  if (isControl(iface)) {
    ++w.controls;
    if (iface->text(QAccessible::Name).trimmed().isEmpty()) w.unnamed.push_back(describe(iface));
    if (iface->text(QAccessible::Description).trimmed().isEmpty())
      w.undescribed.push_back(describe(iface) + " '" +
                              iface->text(QAccessible::Name).toStdString() + "'");
    if (iface->role() == QAccessible::ListItem) w.listItems.push_back(iface);
  }
  for (int i = 0; i < iface->childCount(); ++i) {
    QAccessibleInterface* child = iface->child(i);
    ASSERT_NE(child, nullptr) << describe(iface) << " child " << i;
    EXPECT_EQ(child->parent(), iface) << describe(child);
    walk(child, w, depth + 1);
  }
}

class Accessibility : public OperatorWindowTest {};

TEST_F(Accessibility, EveryControlHasANameAndTheLadderRowsAreAList) {
  selectA();
  test::settle(50);
  activate();
  TreeBrowser& tree = h_->window.treeBrowser();
  const auto ladder = tree.ladder();
  ASSERT_GE(ladder.size(), 3u);
  tree.rows()->setFocus(Qt::TabFocusReason);
  test::settle(20);

  QAccessibleInterface* root = QAccessible::queryAccessibleInterface(&h_->window);
  ASSERT_NE(root, nullptr);
  EXPECT_FALSE(root->text(QAccessible::Name).isEmpty());
  Walk w;
  walk(root, w);
  EXPECT_GE(w.controls, 20);
  for (const auto& u : w.unnamed) ADD_FAILURE() << "no accessible name: " << u;
  for (const auto& u : w.undescribed) ADD_FAILURE() << "no accessible description: " << u;

  // The rows, reached through the walk: one item per row, in order, named by the row.
  ASSERT_EQ(w.listItems.size(), ladder.size());
  QAccessibleInterface* list = QAccessible::queryAccessibleInterface(tree.rows());
  ASSERT_NE(list, nullptr);
  EXPECT_EQ(list->role(), QAccessible::List);
  ASSERT_EQ(list->childCount(), static_cast<int>(ladder.size()));
  const vision::NodeId active = h_->controller.workflow().selection()->activeNode();
  int selected = 0, focused = 0;
  for (int i = 0; i < list->childCount(); ++i) {
    QAccessibleInterface* row = list->child(i);
    EXPECT_EQ(row, w.listItems[static_cast<std::size_t>(i)]);
    EXPECT_EQ(list->indexOfChild(row), i);
    const QString name = row->text(QAccessible::Name);
    EXPECT_TRUE(name.contains(i + 1 == list->childCount() ? "Whole image"
                                                          : QString("Scale %1/").arg(i + 1)))
        << name.toStdString();
    EXPECT_TRUE(name.contains("% of image")) << name.toStdString();
    EXPECT_EQ(row->state().selected, ladder[static_cast<std::size_t>(i)] == active);
    selected += row->state().selected ? 1 : 0;
    focused += row->state().focused ? 1 : 0;
    EXPECT_TRUE(tree.rows()->rect().contains(tree.rows()->mapFromGlobal(row->rect().center())));
  }
  EXPECT_EQ(selected, 1);
  EXPECT_EQ(focused, 1) << "the keyboard's row, while the rows have the focus";
  EXPECT_EQ(list->focusChild(),
            list->child(static_cast<int>(std::find(ladder.begin(), ladder.end(), active) -
                                         ladder.begin())));

  // The press action of a row jumps to its scale, as a tap does.
  QAccessibleInterface* coarser = list->child(list->childCount() - 2);
  ASSERT_NE(coarser->actionInterface(), nullptr);
  coarser->actionInterface()->doAction(QAccessibleActionInterface::pressAction());
  EXPECT_EQ(h_->controller.workflow().selection()->activeNode(), ladder[ladder.size() - 2]);
}

}  // namespace
}  // namespace pats::ui::testing
