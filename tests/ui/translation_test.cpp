// The French translation is embedded, loaded for a French locale and used by the main window.
#include <QApplication>
#include <QMenuBar>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>

#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/translations.hpp"

using needlesteer::ui::MainWindow;

class TranslationTest : public QObject {
  Q_OBJECT
 private slots:
  void englishNeedsNoTranslation() {
    QCOMPARE(needlesteer::ui::installTranslation(*qApp, QLocale(QLocale::English)), QString());
  }
  void frenchIsLoadedAndUsed() {
    QCOMPARE(needlesteer::ui::installTranslation(*qApp, QLocale(QLocale::French, QLocale::France)), QStringLiteral("fr"));
    MainWindow w;
    QStringList menus;
    for (QAction* a : w.menuBar()->actions()) menus << a->text();
    QCOMPARE(menus, (QStringList{QStringLiteral("&Fichier"), QStringLiteral("&Affichage"), QStringLiteral("&Aide")}));
    QVERIFY(MainWindow::aboutText().contains(QStringLiteral("licence publique générale GNU")));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  TranslationTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "translation_test.moc"
