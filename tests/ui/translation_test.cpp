// The French translation is embedded, loaded for a French locale and used by the main window.
#include <QApplication>
#include <QDialogButtonBox>
#include <QFileInfo>
#include <QLibraryInfo>
#include <QMenuBar>
#include <QPushButton>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>

#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/plan_panel.hpp"
#include "needlesteer/ui/segment_panel.hpp"
#include "needlesteer/ui/translations.hpp"

using needlesteer::ui::MainWindow;
using needlesteer::ui::Step;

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
    QCOMPARE(menus, (QStringList{QStringLiteral("&Fichier"), QStringLiteral("&Édition"), QStringLiteral("&Affichage"),
                                 QStringLiteral("&Aide")}));
    QVERIFY(MainWindow::aboutText().contains(QStringLiteral("licence publique générale GNU")));
    // The workflow's strings: the step a user cannot enter yet says why, in French; the panels too.
    QCOMPARE(w.stepToolTip(Step::Plan),
             QStringLiteral("Nécessite un maillage du tissu : maillez d'abord la segmentation (étape 3)."));
    QCOMPARE(needlesteer::ui::stepTitle(Step::Plan), QStringLiteral("4  Planifier"));
    QCOMPARE(w.planPanel()->fromThreadButton()->text(), QStringLiteral("Trajectoire issue du fil"));
    QCOMPARE(w.segmentPanel()->segmentButton()->text(), QStringLiteral("Segmenter la mousse, le fil et les marqueurs"));
  }
  // Qt's own standard buttons follow, from Qt's French translation (its text from Qt's translators, not ours).
  void qtStandardButtonsAreFrenchToo() {
    const QString qm = QLibraryInfo::location(QLibraryInfo::TranslationsPath) + QStringLiteral("/qtbase_fr.qm");
    if (!QFileInfo::exists(qm))
      QSKIP(qPrintable(QStringLiteral("%1 is not installed (Debian: qttranslations5-l10n)").arg(qm)));
    QCOMPARE(needlesteer::ui::installTranslation(*qApp, QLocale(QLocale::French, QLocale::France)), QStringLiteral("fr"));
    QDialogButtonBox box(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    // The platform theme decides whether the button has a mnemonic ("&Annuler" under GNOME).
    QCOMPARE(box.button(QDialogButtonBox::Cancel)->text().remove(QLatin1Char('&')), QStringLiteral("Annuler"));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  TranslationTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "translation_test.moc"
