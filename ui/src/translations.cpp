#include "needlesteer/ui/translations.hpp"

#include <QCoreApplication>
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
  return locale.name().section(QLatin1Char('_'), 0, 0);
}

QLocale preferredLocale() {
  const QString choice = QSettings().value(QStringLiteral("ui/language"), QStringLiteral("system")).toString();
  if (choice == QLatin1String("system")) return QLocale::system();
  return QLocale(choice);
}

}  // namespace needlesteer::ui
