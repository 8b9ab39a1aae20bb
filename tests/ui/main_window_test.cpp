// Opens the main window under Xvfb, opens the demo case and checks what the 3D view shows.
#include <QApplication>
#include <QDir>
#include <QMenuBar>
#include <QStandardPaths>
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

// Fraction of warm (amber) pixels: the foam's surface seen over the blue-grey background.
double warmFraction(const QImage& img) {
  long warm = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > c.blue() + 30 && c.green() > c.blue() + 20) ++warm;
    }
  return double(warm) / (double(img.width()) * img.height());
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
    QCOMPARE(warmFraction(frame), 0.0);
  }

  void demoCaseIsRendered() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openDemoCase();  // generated, imported, segmented, meshed and planned in the background
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    const QImage frame = w.sceneView()->grabFrame();
    QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
    frame.save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/main_window_demo_3d.png"));
    w.grab().save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/main_window_demo.png"));
    // Not blank: a gradient, a shaded translucent block, markers and the path give many colours.
    QVERIFY2(distinctColours(frame) > 200, qPrintable(QString::number(distinctColours(frame))));
    // The foam's translucent amber surface covers a good part of the view.
    const double foam = warmFraction(frame);
    QVERIFY2(foam > 0.05 && foam < 0.95, qPrintable(QString::number(foam)));
    // The planned path (magenta) and the markers (green) are drawn.
    int path = 0, markers = 0;
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x) {
        const QColor c = frame.pixelColor(x, y);
        if (c.red() > 200 && c.blue() > 150 && c.green() < 140) ++path;
        if (c.green() > c.red() + 60 && c.green() > c.blue() + 60) ++markers;
      }
    QVERIFY2(path > 30, qPrintable(QString::number(path)));
    QVERIFY2(markers > 30, qPrintable(QString::number(markers)));
  }

  void menusAndAboutAreThere() {
    MainWindow w;
    QStringList menus;
    for (QAction* a : w.menuBar()->actions()) menus << a->text();
    QCOMPARE(menus, (QStringList{"&File", "&Edit", "&View", "&Help"}));
    const QString about = MainWindow::aboutText();
    QVERIFY(about.contains(QStringLiteral("NeedleSteer")));
    QVERIFY(about.contains(QStringLiteral("VTK 9.1")));
    QVERIFY(about.contains(QStringLiteral("General Public License")));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);  // settings and the autosave away from the user's
  MainWindowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "main_window_test.moc"
