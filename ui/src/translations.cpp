#include "needlesteer/ui/translations.hpp"

#include <QCoreApplication>
#include <QLibraryInfo>
#include <QSettings>
#include <QTranslator>

static void initNeedleSteerTranslations() { Q_INIT_RESOURCE(i18n); }

namespace needlesteer::ui {

QString installTranslation(QCoreApplication& app, const QLocale& locale) {
  initNeedleSteerTranslations();
  if (locale.language() == QLocale::English) return {};
  auto* translator = new QTranslator(&app);
  if (!translator->load(locale, QStringLiteral("needlesteer"), QStringLiteral("_"), QStringLiteral(":/i18n"))) {
    delete translator;
    return {};
  }
  app.installTranslator(translator);
  // Qt's own strings (standard dialog buttons, file dialogs) in the same language, where the system has them
  // (Debian: qttranslations5-l10n).
  auto* qtTranslator = new QTranslator(&app);
  if (qtTranslator->load(locale, QStringLiteral("qtbase"), QStringLiteral("_"),
                         QLibraryInfo::location(QLibraryInfo::TranslationsPath))) {
    app.installTranslator(qtTranslator);
  } else {
    delete qtTranslator;
  }
  return locale.name().section(QLatin1Char('_'), 0, 0);
}

QLocale preferredLocale() {
  const QString choice = QSettings().value(QStringLiteral("ui/language"), QStringLiteral("system")).toString();
  if (choice == QLatin1String("system")) return QLocale::system();
  return QLocale(choice);
}

}  // namespace needlesteer::ui
