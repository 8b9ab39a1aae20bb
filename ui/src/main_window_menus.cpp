// MainWindow's actions (open, save, undo/redo, camera, quit, emergency stop, about), its menus and
// toolbars (the emergency stop's own, which cannot be hidden), the language setting and the About box.
#include <QAction>
#include <QActionGroup>
#include <QKeySequence>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>
#include <utility>

#include "needlesteer/engine/version.hpp"
#include "needlesteer/io/common/library_versions.hpp"
#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/scene_view.hpp"

namespace needlesteer::ui {

void MainWindow::createActions() {
  openDemoAction_ = new QAction(tr("Open &demo case"), this);
  openDemoAction_->setShortcut(QKeySequence(tr("Ctrl+D")));
  openDemoAction_->setToolTip(tr("Open the built-in demo: the phantom of the paper's foam block, imported, segmented, "
                                 "meshed and planned along its thread"));
  connect(openDemoAction_, &QAction::triggered, this, [this] {
    if (maybeSave()) openDemoCase();
  });

  openImageAction_ = new QAction(tr("Open &image…"), this);
  openImageAction_->setShortcut(QKeySequence(tr("Ctrl+I")));
  openImageAction_->setToolTip(tr("Import a CT: NRRD, MetaImage, NIfTI or DICOM file"));
  connect(openImageAction_, &QAction::triggered, this, &MainWindow::openImageDialog);
  openFolderAction_ = new QAction(tr("Open DICOM &folder…"), this);
  openFolderAction_->setShortcut(QKeySequence(tr("Ctrl+Shift+I")));
  openFolderAction_->setToolTip(tr("List the DICOM series of a folder"));
  connect(openFolderAction_, &QAction::triggered, this, &MainWindow::openFolderDialog);
  openCaseAction_ = new QAction(tr("&Open case…"), this);
  openCaseAction_->setShortcut(QKeySequence::Open);
  openCaseAction_->setToolTip(tr("Open a saved plan (a .nscase folder)"));
  connect(openCaseAction_, &QAction::triggered, this, &MainWindow::openCaseDialog);
  saveAction_ = new QAction(tr("&Save case"), this);
  saveAction_->setShortcut(QKeySequence::Save);
  saveAction_->setToolTip(tr("Save the plan: labels, meshes, trajectory and parameters"));
  connect(saveAction_, &QAction::triggered, this, [this] { saveCase(); });
  saveAsAction_ = new QAction(tr("Save case &as…"), this);
  saveAsAction_->setShortcut(QKeySequence::SaveAs);
  connect(saveAsAction_, &QAction::triggered, this, [this] { saveCaseAs(); });

  undoAction_ = document_->undoStack()->createUndoAction(this, tr("&Undo"));
  undoAction_->setShortcut(QKeySequence::Undo);
  redoAction_ = document_->undoStack()->createRedoAction(this, tr("&Redo"));
  redoAction_->setShortcut(QKeySequence::Redo);

  resetCameraAction_ = new QAction(tr("&Reset camera"), this);
  resetCameraAction_->setShortcut(QKeySequence(Qt::Key_R));
  resetCameraAction_->setToolTip(tr("Show the whole scene"));
  connect(resetCameraAction_, &QAction::triggered, sceneView_, &SceneView::resetCamera);

  quitAction_ = new QAction(tr("&Quit"), this);
  quitAction_->setShortcut(QKeySequence::Quit);
  connect(quitAction_, &QAction::triggered, this, &QWidget::close);

  emergencyStopAction_ = new QAction(tr("&Emergency stop"), this);
  emergencyStopAction_->setShortcut(QKeySequence(Qt::Key_Escape));
  emergencyStopAction_->setShortcutContext(Qt::ApplicationShortcut);
  emergencyStopAction_->setToolTip(tr("Stop the robot and the insertion now"));
  connect(emergencyStopAction_, &QAction::triggered, this, &MainWindow::emergencyStop);
  addAction(emergencyStopAction_);
  aboutAction_ = new QAction(tr("&About NeedleSteer"), this);
  aboutAction_->setShortcut(QKeySequence::HelpContents);
  connect(aboutAction_, &QAction::triggered, this, &MainWindow::showAbout);
}

void MainWindow::createMenusAndToolbar() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(openDemoAction_);
  file->addAction(openImageAction_);
  file->addAction(openFolderAction_);
  file->addSeparator();
  file->addAction(openCaseAction_);
  recentMenu_ = file->addMenu(tr("Open &recent"));
  file->addAction(saveAction_);
  file->addAction(saveAsAction_);
  file->addSeparator();
  file->addAction(quitAction_);
  rebuildRecentMenu();
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(undoAction_);
  edit->addAction(redoAction_);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(resetCameraAction_);
  QMenu* language = view->addMenu(tr("&Language"));
  auto* group = new QActionGroup(this);
  const QString current = QSettings().value(QStringLiteral("ui/language"), QStringLiteral("system")).toString();
  const std::pair<QString, QString> languages[] = {
      {QStringLiteral("system"), tr("System")}, {QStringLiteral("en"), QStringLiteral("English")}, {QStringLiteral("fr"), QStringLiteral("Français")}};
  for (const auto& [code, name] : languages) {
    QAction* a = language->addAction(name);
    a->setCheckable(true);
    a->setChecked(code == current);
    group->addAction(a);
    connect(a, &QAction::triggered, this, [this, code = code] { setLanguage(code); });
  }
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(aboutAction_);

  QToolBar* toolbar = addToolBar(tr("Main"));
  toolbar->setObjectName(QStringLiteral("mainToolbar"));
  toolbar->addAction(openDemoAction_);
  toolbar->addAction(openImageAction_);
  toolbar->addAction(openCaseAction_);
  toolbar->addAction(saveAction_);
  toolbar->addSeparator();
  toolbar->addAction(undoAction_);
  toolbar->addAction(redoAction_);
  toolbar->addAction(resetCameraAction_);
  toolbar->addAction(aboutAction_);
  // The emergency stop: its own toolbar, which cannot be hidden, moved or closed.
  QToolBar* safety = addToolBar(tr("Safety"));
  safety->setObjectName(QStringLiteral("safetyToolbar"));
  safety->setMovable(false);
  safety->setFloatable(false);
  safety->toggleViewAction()->setVisible(false);
  safety->toggleViewAction()->setEnabled(false);
  emergencyStopButton_ = new QPushButton(tr("EMERGENCY STOP"), safety);
  emergencyStopButton_->setObjectName(QStringLiteral("emergencyStop"));
  emergencyStopButton_->setToolTip(tr("Stop the robot and the insertion now (Esc)"));
  emergencyStopButton_->setFocusPolicy(Qt::NoFocus);
  emergencyStopButton_->setStyleSheet(QStringLiteral(
      "QPushButton { background: #c8102e; color: white; font-weight: bold; padding: 6px 18px; border: 2px solid #7a0a1c; "
      "border-radius: 4px; } QPushButton:pressed { background: #8a0b20; }"));
  connect(emergencyStopButton_, &QPushButton::clicked, emergencyStopAction_, &QAction::trigger);
  safety->addWidget(emergencyStopButton_);
  setContextMenuPolicy(Qt::NoContextMenu);  // no menu that could hide a toolbar
}

void MainWindow::setLanguage(const QString& code) {
  QSettings().setValue(QStringLiteral("ui/language"), code);
  statusBar()->showMessage(tr("The language changes when NeedleSteer starts again."), 8000);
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
