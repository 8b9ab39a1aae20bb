#include "needlesteer/ui/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QToolBar>

#include "needlesteer/engine/version.hpp"
#include "needlesteer/io/library_versions.hpp"
#include "needlesteer/ui/scene_view.hpp"

// Resources of a static library must be registered explicitly, from outside any namespace.
static void initNeedleSteerResources() { Q_INIT_RESOURCE(needlesteer); }

namespace needlesteer::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  initNeedleSteerResources();
  setWindowTitle(tr("NeedleSteer"));
  setWindowIcon(QIcon(QStringLiteral(":/needlesteer/icon.svg")));
  sceneView_ = new SceneView(this);
  setCentralWidget(sceneView_);
  createActions();
  createMenusAndToolbar();
  statusBar()->showMessage(tr("Ready. File → Open demo case shows the paper's foam block and needle."));
  resize(1100, 720);
}

void MainWindow::createActions() {
  openDemoAction_ = new QAction(tr("Open &demo case"), this);
  openDemoAction_->setShortcut(QKeySequence(tr("Ctrl+D")));
  openDemoAction_->setToolTip(tr("Open the built-in demo: the paper's foam block and 21-gauge needle"));
  connect(openDemoAction_, &QAction::triggered, this, &MainWindow::openDemoCase);

  resetCameraAction_ = new QAction(tr("&Reset camera"), this);
  resetCameraAction_->setShortcut(QKeySequence(Qt::Key_R));
  resetCameraAction_->setToolTip(tr("Show the whole scene"));
  connect(resetCameraAction_, &QAction::triggered, sceneView_, &SceneView::resetCamera);

  quitAction_ = new QAction(tr("&Quit"), this);
  quitAction_->setShortcut(QKeySequence::Quit);
  connect(quitAction_, &QAction::triggered, this, &QWidget::close);

  aboutAction_ = new QAction(tr("&About NeedleSteer"), this);
  aboutAction_->setShortcut(QKeySequence::HelpContents);
  connect(aboutAction_, &QAction::triggered, this, &MainWindow::showAbout);
}

void MainWindow::createMenusAndToolbar() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(openDemoAction_);
  file->addSeparator();
  file->addAction(quitAction_);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(resetCameraAction_);
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(aboutAction_);

  QToolBar* toolbar = addToolBar(tr("Main"));
  toolbar->setObjectName(QStringLiteral("mainToolbar"));
  toolbar->addAction(openDemoAction_);
  toolbar->addAction(resetCameraAction_);
  toolbar->addAction(aboutAction_);
}

void MainWindow::openDemoCase() {
  sceneView_->showDemoScene();
  statusBar()->showMessage(tr("Demo case: foam 120 × 60 × 10 mm, 21-gauge needle 120 mm."));
}

QString MainWindow::aboutText() {
  QString libs;
  for (const auto& lib : io::libraryVersions()) {
    libs += QStringLiteral("<li>%1 %2</li>").arg(QString::fromStdString(lib.name), QString::fromStdString(lib.version));
  }
  return tr("<h3>NeedleSteer %1</h3>"
            "<p>Planning and guidance of robotic flexible-needle insertion into deformable structures, "
            "driven by an inverse finite-element simulation.</p>"
            "<p>Licensed under the GNU General Public License, version 3 or later.</p>"
            "<p>Built with:</p><ul>%2</ul>")
      .arg(QString::fromUtf8(engine::version().data(), static_cast<int>(engine::version().size())), libs);
}

void MainWindow::showAbout() { QMessageBox::about(this, tr("About NeedleSteer"), aboutText()); }

}  // namespace needlesteer::ui
