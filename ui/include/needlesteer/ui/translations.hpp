#pragma once
// User-interface language: English (the source strings) or one of the embedded translations.
#include <QLocale>
#include <QString>

class QCoreApplication;

namespace needlesteer::ui {

// Installs the translation for `locale` (e.g. fr_FR → needlesteer_fr.qm) into the application and
// returns its language code, or an empty string when the language is English or not available. Qt's own
// translation (qtbase_<lang>.qm from Qt's translations folder) is installed with it when present.
QString installTranslation(QCoreApplication& app, const QLocale& locale);

// The language chosen in the settings (key "ui/language": "system", "en" or "fr"), as a locale.
QLocale preferredLocale();

}  // namespace needlesteer::ui
