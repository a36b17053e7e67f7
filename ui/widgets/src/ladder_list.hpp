#pragma once
// The tree browser's rows, painted in one widget (no widget per row, see tree_browser.hpp):
// thumbnail, scale, area, saliency bar; a tap on a row, or Enter on the keyboard's row, jumps
// to its scale. Exposed to assistive technology as a list with one item per row
// (ladder_accessible.hpp). Private to pats::ui; GUI thread only.

#include <QString>
#include <QWidget>
#include <vector>

namespace pats::ui {

class TreeBrowser;

namespace detail {

/// What one rung of the ladder says (its node is the browser's ladder()[i]; the thumbnail is
/// made when the row is first painted).
struct Rung {
  QString title, detail;
  double saliency = 0;  ///< 0..1 of the snapshot's largest
  bool active = false, mostSalient = false;
  /// The row in one line: its tooltip and accessible name.
  QString description() const;
};

}  // namespace detail

class LadderList : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kRowHeight = 76;
  static constexpr int kRowSpacing = 6;
  static constexpr int kThumbnailSize = 64;

  explicit LadderList(TreeBrowser& browser);

  void setRungs(std::vector<detail::Rung> rungs);
  const std::vector<detail::Rung>& rungs() const { return rungs_; }

  static QRect rowRect(int i, int width);
  /// The row under `y`, or −1 (between rows, below the last).
  int rowAt(int y) const;
  /// The keyboard's row (−1 before the list had the focus): Up / Down move it, Enter jumps.
  int currentRow() const { return current_; }
  /// Jumps the active segment to row `row`'s scale.
  void activate(int row);

 protected:
  bool event(QEvent* event) override;
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void focusInEvent(QFocusEvent* event) override;
  void focusOutEvent(QFocusEvent* event) override;

 private:
  void setPressed(int row);
  void setCurrent(int row);
  void paintRung(QPainter& p, const QRect& row, const detail::Rung& rung, const QImage& thumb,
                 bool down, bool current) const;

  TreeBrowser& browser_;
  std::vector<detail::Rung> rungs_;
  int pressed_ = -1;  ///< the row pressed and not yet released, or −1
  int current_ = -1;
};

}  // namespace pats::ui
