// needlesteer: the desktop application.
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>
#include <cstdio>

#include "needlesteer/engine/version.hpp"
#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/translations.hpp"

int main(int argc, char** argv) {
  // VTK needs its OpenGL format set before the application exists (see shared/BUILD-NOTES.md).
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication::setAttribute(Qt::AA_EnableHighDpiScaling);
  QApplication::setAttribute(Qt::AA_UseHighDpiPixmaps);
  // Fractional scale factors (150 %) as the system sets them, not rounded to 1 or 2.
  QGuiApplication::setHighDpiScaleFactorRoundingPolicy(Qt::HighDpiScaleFactorRoundingPolicy::PassThrough);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("NeedleSteer"));
  QApplication::setOrganizationName(QStringLiteral("NeedleSteer"));
  QApplication::setApplicationVersion(
      QString::fromUtf8(needlesteer::engine::version().data(), int(needlesteer::engine::version().size())));

  needlesteer::ui::installTranslation(app, needlesteer::ui::preferredLocale());

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QApplication::translate("main", "Planning and guidance of robotic flexible-needle insertion."));
  parser.addHelpOption();
  parser.addVersionOption();
  QCommandLineOption demo(QStringLiteral("demo"), QApplication::translate("main", "Open the demo case at start: the phantom imported, segmented, meshed and planned."));
  QCommandLineOption screenshot(QStringLiteral("screenshot"),
                                QApplication::translate("main", "Render the window, save it as PNG to <file> and quit."),
                                QStringLiteral("file"));
  parser.addOption(demo);
  parser.addOption(screenshot);
  parser.process(app);

  needlesteer::ui::MainWindow window;
  window.show();
  if (parser.isSet(demo) || parser.isSet(screenshot)) window.openDemoCase();
  else QTimer::singleShot(0, &window, [&window] { window.offerRecovery(); });
  if (parser.isSet(screenshot)) {
    const QString file = parser.value(screenshot);
    int status = 0;
    QTimer::singleShot(300, &window, [&window, &status, file] {
      window.waitForIdle();  // the demo is imported, segmented, meshed and planned in the background
      QApplication::processEvents();
      if (!window.grab().save(file, "PNG")) {
        std::fprintf(stderr, "needlesteer: cannot write the screenshot %s\n", qPrintable(file));
        status = 1;
      }
      QApplication::exit(status);
    });
  }
  return QApplication::exec();
}
