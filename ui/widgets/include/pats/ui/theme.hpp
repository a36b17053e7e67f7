#pragma once
/// \file
/// \brief The operator station's look: the shipped font (DejaVu Sans), the Fusion style, the
/// style sheet and the icons, all from the resources compiled into pats::ui. GUI thread only.

#include <QIcon>
#include <QString>

class QApplication;

namespace pats::ui {

/// Registers the shipped fonts and applies style, font and style sheet to `app`. Returns false
/// (and leaves Qt's defaults) when the resources are missing. Call once after QApplication.
bool applyTheme(QApplication& app);

/// An icon of the shipped set: ":/pats/ui/icons/<name>.svg".
QIcon themeIcon(const QString& name);

/// The application icon.
QIcon applicationIcon();

}  // namespace pats::ui
