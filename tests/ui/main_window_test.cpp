// Opens the main window under Xvfb, renders the demo scene and checks what is on screen.
#include <QApplication>
#include <QDir>
#include <QMenuBar>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>
#include <set>

#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/scene_view.hpp"

using needlesteer::ui::MainWindow;

namespace {

// Fraction of pixels whose colour is the foam's: strongly yellow-orange (r > b + 80, g > b + 40).
double foamFraction(const QImage& img) {
  long foam = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > c.blue() + 80 && c.green() > c.blue() + 40) ++foam;
    }
  return double(foam) / (double(img.width()) * img.height());
}

int distinctColours(const QImage& img) {
  std::set<QRgb> colours;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) colours.insert(img.pixel(x, y));
  return int(colours.size());
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT
 private slots:
  void emptyViewShowsOnlyBackground() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QImage frame = w.sceneView()->grabFrame();
    QVERIFY(frame.width() > 100 && frame.height() > 100);
    QCOMPARE(foamFraction(frame), 0.0);
  }

  void demoSceneIsRendered() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openDemoCase();
    const QImage frame = w.sceneView()->grabFrame();
    QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
    frame.save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/main_window_demo_3d.png"));
    w.grab().save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/main_window_demo.png"));
    // Not blank: a gradient, a shaded block and a needle give many colours; the block fills a good part.
    QVERIFY2(distinctColours(frame) > 200, qPrintable(QString::number(distinctColours(frame))));
    const double foam = foamFraction(frame);
    QVERIFY2(foam > 0.05 && foam < 0.9, qPrintable(QString::number(foam)));
    // The needle (dark grey) lies left of the block: dark, unsaturated pixels exist in the left half.
    int needle = 0;
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width() / 2; ++x) {
        const QColor c = frame.pixelColor(x, y);
        if (std::abs(c.red() - c.blue()) < 20 && c.red() < 110 && c.red() > 40 && c.saturation() < 60) ++needle;
      }
    QVERIFY2(needle > 30, qPrintable(QString::number(needle)));
  }

  void menusAndAboutAreThere() {
    MainWindow w;
    QStringList menus;
    for (QAction* a : w.menuBar()->actions()) menus << a->text();
    QCOMPARE(menus, (QStringList{"&File", "&View", "&Help"}));
    const QString about = MainWindow::aboutText();
    QVERIFY(about.contains(QStringLiteral("NeedleSteer")));
    QVERIFY(about.contains(QStringLiteral("VTK 9.1")));
    QVERIFY(about.contains(QStringLiteral("General Public License")));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  MainWindowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "main_window_test.moc"
