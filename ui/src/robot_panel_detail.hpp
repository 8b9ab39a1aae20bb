#pragma once
// RobotPanel's helpers shared by its source files (robot_panel*.cpp): the colours of its log lines and
// messages.
#include <QString>

namespace needlesteer::ui::detail {

inline const QString kRed = QStringLiteral("#c62828");
inline const QString kAmber = QStringLiteral("#b26a00");
inline const QString kGrey = QStringLiteral("#616161");

}  // namespace needlesteer::ui::detail
