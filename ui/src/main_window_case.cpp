// MainWindow's case: the demo and the steps' commands that build it (import, segment, mesh, plan, dry
// run), and its files: open and save, the recent files, the autosave's recovery.
#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QUndoStack>

#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/mesh_panel.hpp"
#include "needlesteer/ui/plan_panel.hpp"
#include "needlesteer/ui/segment_panel.hpp"
#include "needlesteer/ui/slice_view.hpp"
#include "needlesteer/ui/task_runner.hpp"
#include "needlesteer/ui/trajectory_commands.hpp"
#include "needlesteer/ui/workflow_controller.hpp"

namespace needlesteer::ui {

namespace {

constexpr int kMaxRecentFiles = 8;
constexpr double kControlPointSpacingMm = 10.0;  // along the thread, for the trajectory from it
constexpr double kInsertToleranceMm = 3.0;       // a click this close to the path inserts a point into it

}  // namespace

// The demo ---------------------------------------------------------------------------------------------

void MainWindow::openDemoCase() {
  demoChain_ = true;
  importDemoPhantom();
}

void MainWindow::continueDemo() {
  if (!demoChain_) return;
  if (!lastError_.isEmpty()) {
    demoChain_ = false;
    return;
  }
  if (!document_->hasSegmentation()) {
    segmentNow();
  } else if (!document_->hasMesh()) {
    meshNow();
  } else {
    demoChain_ = false;
    planFromThread();
    goToStep(Step::Plan);
    statusBar()->showMessage(tr("Demo case: foam 120 × 60 × 10 mm, thread 80 mm, 25 markers, one obstacle; "
                                "trajectory from the thread."),
                             10000);
  }
}

void MainWindow::importDemoPhantom() {
  if (!workflow_->importDemoPhantom()) statusBar()->showMessage(tr("Busy: wait for the running task or cancel it."), 5000);
}

void MainWindow::importPath(const QString& path, const QString& seriesUid) { workflow_->importPath(path, seriesUid); }

void MainWindow::scanFolder(const QString& folder) { workflow_->scanFolder(folder); }

void MainWindow::segmentNow() { workflow_->segment(segmentPanel_->parameters(document_->data().parameters)); }

void MainWindow::previewThresholds() {
  auto volume = document_->volume();
  if (!volume || currentStep_ != Step::Segment) return;
  const io::CaseParameters p = segmentPanel_->parameters(document_->data().parameters);
  std::shared_ptr<const io::LabelImage> preview = thresholdPreview(*volume, p);
  for (SliceView* v : slices_) v->setLabels(preview);
}

void MainWindow::meshNow() { workflow_->mesh(meshPanel_->parameters(document_->data().parameters)); }

void MainWindow::planFromThread() {
  const auto& centerline = document_->data().threadCenterline;
  if (centerline.size() < 2) {
    showError(tr("No thread was found in the segmentation: place the points by hand."));
    return;
  }
  document_->undoStack()->push(new SetTrajectoryCommand(document_, controlPointsFromCenterline(centerline, kControlPointSpacingMm),
                                                        io::TrajectorySource::Thread, tr("Trajectory from the thread")));
}

void MainWindow::placePoint(const Eigen::Vector3d& p) {
  if (currentStep_ != Step::Plan || !planPanel_->placementMode()) return;
  const io::PointMm point{p.x(), p.y(), p.z()};
  const auto& cps = document_->data().trajectory.controlPoints;
  const int index = insertionIndex(cps, point, kInsertToleranceMm);
  if (index >= static_cast<int>(cps.size())) document_->undoStack()->push(new AddControlPointCommand(document_, point));
  else document_->undoStack()->push(new InsertControlPointCommand(document_, index, point));
  planPanel_->selectPoint(index);
}

void MainWindow::dryRun() { workflow_->dryRun(); }

// Files ------------------------------------------------------------------------------------------------

bool MainWindow::maybeSave() {
  if (!document_->isDirty()) return true;
  const auto answer = QMessageBox::question(this, tr("Save the case?"), tr("The case has changes that are not saved."),
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel,
                                            QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  return answer == QMessageBox::Discard || saveCase();
}

void MainWindow::openImageDialog() {
  if (!maybeSave()) return;
  const QString dir = QSettings().value(QStringLiteral("files/lastImageDir"), QDir::homePath()).toString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Open a CT image"), dir,
                                                    tr("Images (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.dcm);;All files (*)"));
  if (path.isEmpty()) return;
  QSettings().setValue(QStringLiteral("files/lastImageDir"), QFileInfo(path).absolutePath());
  importPath(path);
}

void MainWindow::openFolderDialog() {
  const QString dir = QSettings().value(QStringLiteral("files/lastImageDir"), QDir::homePath()).toString();
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Open a DICOM folder"), dir);
  if (folder.isEmpty()) return;
  QSettings().setValue(QStringLiteral("files/lastImageDir"), folder);
  scanFolder(folder);
}

void MainWindow::openCaseDialog() {
  if (!maybeSave()) return;
  const QString dir = QSettings().value(QStringLiteral("files/lastCaseDir"), QDir::homePath()).toString();
  QString path = QFileDialog::getOpenFileName(this, tr("Open a case: choose its case.json"), dir,
                                              tr("NeedleSteer case (case.json)"));
  if (path.isEmpty()) return;
  path = QFileInfo(path).absolutePath();
  QSettings().setValue(QStringLiteral("files/lastCaseDir"), QFileInfo(path).absolutePath());
  openCaseFrom(path);
}

bool MainWindow::saveCase() {
  if (document_->filePath().isEmpty()) return saveCaseAs();
  return saveCaseTo(document_->filePath());
}

bool MainWindow::saveCaseAs() {
  const QString dir = QSettings().value(QStringLiteral("files/lastCaseDir"), QDir::homePath()).toString();
  QString path = QFileDialog::getSaveFileName(this, tr("Save the case"), dir + QStringLiteral("/plan.nscase"),
                                              tr("NeedleSteer case folder (*.nscase)"));
  if (path.isEmpty()) return false;
  if (!path.endsWith(QStringLiteral(".nscase"))) path += QStringLiteral(".nscase");
  QSettings().setValue(QStringLiteral("files/lastCaseDir"), QFileInfo(path).absolutePath());
  return saveCaseTo(path);
}

bool MainWindow::saveCaseTo(const QString& folder) {
  const QString error = document_->save(folder);
  if (!error.isEmpty()) {
    showError(tr("The case was not saved: %1").arg(error));
    return false;
  }
  clearError();
  addRecentFile(folder);
  statusBar()->showMessage(tr("Saved %1.").arg(folder), 6000);
  return true;
}

bool MainWindow::openCaseFrom(const QString& folder) {
  if (tasks_->busy()) {
    showError(tr("Busy: wait for the running task or cancel it, then open the case."));
    return false;
  }
  const QString error = document_->open(folder);
  if (!error.isEmpty()) {
    showError(tr("The case was not opened: %1").arg(error));
    return false;
  }
  clearError();
  addRecentFile(folder);
  segmentPanel_->setParameters(document_->data().parameters);
  meshPanel_->setParameters(document_->data().parameters);
  goToStep(document_->hasMesh() ? Step::Plan : document_->hasSegmentation() ? Step::Mesh : Step::Import);
  workflow_->loadCaseImage();
  return true;
}

void MainWindow::addRecentFile(const QString& path) {
  QSettings settings;
  QStringList files = settings.value(QStringLiteral("files/recent")).toStringList();
  const QString absolute = QFileInfo(path).absoluteFilePath();
  files.removeAll(absolute);
  files.prepend(absolute);
  while (files.size() > kMaxRecentFiles) files.removeLast();
  settings.setValue(QStringLiteral("files/recent"), files);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList files = QSettings().value(QStringLiteral("files/recent")).toStringList();
  for (int i = 0; i < files.size(); ++i) {
    const QString path = files[i];
    QAction* a = recentMenu_->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()));
    a->setToolTip(path);
    connect(a, &QAction::triggered, this, [this, path] {
      if (!maybeSave()) return;
      if (QFileInfo::exists(path + QStringLiteral("/case.json"))) openCaseFrom(path);
      else if (QFileInfo(path).isDir()) scanFolder(path);
      else importPath(path);
    });
  }
  recentMenu_->setEnabled(!files.isEmpty());
}

void MainWindow::offerRecovery() {
  if (!CaseDocument::hasRecovery()) return;
  const QString origin = CaseDocument::recoveryOrigin();
  const auto answer = QMessageBox::question(
      this, tr("Restore the unsaved case?"),
      tr("NeedleSteer ended without saving the last case (%1). Restore it from the autosave?")
          .arg(origin.isEmpty() ? tr("never saved") : origin),
      QMessageBox::Yes | QMessageBox::Discard, QMessageBox::Yes);
  if (answer == QMessageBox::Yes) {
    if (openCaseFrom(CaseDocument::recoveryPath()))
      statusBar()->showMessage(tr("Restored from the autosave; save it to keep it."), 10000);
  } else {
    CaseDocument::discardRecovery();
  }
}

}  // namespace needlesteer::ui
