#include "needlesteer/ui/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QFileInfo>
#include <QGridLayout>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "needlesteer/engine/model_geometry.hpp"
#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/import_panel.hpp"
#include "needlesteer/ui/mesh_panel.hpp"
#include "needlesteer/ui/plan_panel.hpp"
#include "needlesteer/ui/reslice_view.hpp"
#include "needlesteer/ui/scene_view.hpp"
#include "needlesteer/ui/segment_panel.hpp"
#include "needlesteer/ui/slice_view.hpp"
#include "needlesteer/ui/task_runner.hpp"
#include "needlesteer/ui/trajectory_commands.hpp"
#include "needlesteer/ui/workflow_controller.hpp"
#include "replay_stress.hpp"

// Resources of a static library must be registered explicitly, from outside any namespace.
static void initNeedleSteerResources() { Q_INIT_RESOURCE(needlesteer); }

namespace needlesteer::ui {

namespace {

const QColor kFoamColour(242, 201, 76);  // as the slice views' foam overlay (labelColour)

std::vector<Eigen::Vector3d> toEigen(const std::vector<io::PointMm>& ps) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ps.size());
  for (const auto& p : ps) out.emplace_back(p[0], p[1], p[2]);
  return out;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  initNeedleSteerResources();
  setWindowTitle(tr("NeedleSteer"));
  setWindowIcon(QIcon(QStringLiteral(":/needlesteer/icon.svg")));
  document_ = new CaseDocument(this);
  tasks_ = new TaskRunner(this);
  workflow_ = new WorkflowController(document_, tasks_, this);
  createViews();
  createPanels();
  createActions();
  createMenusAndToolbar();
  connectDocument();
  connectWorkflow();

  progress_ = new QProgressBar(this);
  progress_->setMaximumWidth(220);
  progress_->setRange(0, 1000);
  progress_->hide();
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setToolTip(tr("Stop the running task (Esc)"));
  cancel_->setShortcut(QKeySequence(Qt::Key_Escape));
  cancel_->hide();
  hint_ = new QLabel(this);
  statusBar()->addWidget(hint_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
  connect(cancel_, &QPushButton::clicked, this, [this] {
    demoChain_ = false;
    tasks_->cancel();
  });
  connect(tasks_, &TaskRunner::started, this, [this](const QString& title) {
    hint_->setText(title);
    progress_->show();
    cancel_->show();
    cancel_->setEnabled(true);
    cancel_->setToolTip(tr("Stop the running task (Esc)"));
  });
  connect(tasks_, &TaskRunner::progressChanged, this,
          [this](double f) { progress_->setValue(static_cast<int>(std::lround(f * 1000))); });
  connect(tasks_, &TaskRunner::finished, this, [this](const QString& title, bool cancelled) {
    if (tasks_->busy()) return;  // the demo's chain started the next task
    progress_->hide();
    cancel_->hide();
    if (cancelled) {
      demoChain_ = false;
      statusBar()->showMessage(tr("%1: cancelled; nothing was changed.").arg(title), 8000);
    }
    refreshSteps();
  });
  connect(tasks_, &TaskRunner::failed, this, [this](const QString& m) { showError(m); });

  QSettings settings;
  document_->setAutosaveInterval(settings.value(QStringLiteral("autosave/intervalSeconds"), 120).toInt());
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  if (!settings.contains(QStringLiteral("window/geometry"))) resize(1500, 950);
  previewTimer_.setSingleShot(true);
  previewTimer_.setInterval(60);  // slider moves come in bursts: preview the last one
  connect(&previewTimer_, &QTimer::timeout, this, &MainWindow::previewThresholds);
  refreshSteps();
}

MainWindow::~MainWindow() {
  demoChain_ = false;
  tasks_->cancel();
  tasks_->waitForIdle();
}

// Layout ------------------------------------------------------------------------------------------------

void MainWindow::createViews() {
  auto* splitter = new QSplitter(Qt::Horizontal, this);
  auto* left = new QWidget(splitter);
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(4, 4, 4, 4);
  stepList_ = new QListWidget(left);
  stepList_->setObjectName(QStringLiteral("steps"));
  for (Step s : kSteps) stepList_->addItem(stepTitle(s));
  stepList_->setFixedHeight(6 * (stepList_->fontMetrics().height() + 8) + 2 * stepList_->frameWidth());
  stepList_->setSpacing(2);
  stepList_->setToolTip(tr("The workflow: each step needs the one before"));
  leftLayout->addWidget(stepList_);
  errorBanner_ = new QLabel(left);
  errorBanner_->setWordWrap(true);
  errorBanner_->setStyleSheet(QStringLiteral("QLabel { background: #fde2e1; color: #8a1111; padding: 6px; border: 1px solid #e0a0a0; }"));
  errorBanner_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errorBanner_->hide();
  leftLayout->addWidget(errorBanner_);
  panels_ = new QStackedWidget(left);
  leftLayout->addWidget(panels_, 1);

  auto* views = new QWidget(splitter);
  auto* grid = new QGridLayout(views);
  grid->setContentsMargins(2, 2, 2, 2);
  grid->setSpacing(3);
  slices_ = {new SliceView(SliceOrientation::Axial, views), new SliceView(SliceOrientation::Coronal, views),
             new SliceView(SliceOrientation::Sagittal, views)};
  sceneView_ = new SceneView(views);
  reslices_ = {new ResliceView(ResliceMode::InPlane, views), new ResliceView(ResliceMode::NeedlesEye, views)};
  const QStringList names{tr("Axial"), tr("Coronal"), tr("Sagittal"), tr("3D"), tr("Along the path"), tr("Needle's eye")};
  QWidget* all[6] = {slices_[0], slices_[1], slices_[2], sceneView_, reslices_[0], reslices_[1]};
  for (int i = 0; i < 6; ++i) {
    auto* box = new QWidget(views);
    auto* l = new QVBoxLayout(box);
    l->setContentsMargins(0, 0, 0, 0);
    l->setSpacing(0);
    auto* title = new QLabel(names[i], box);
    title->setStyleSheet(QStringLiteral("QLabel { background: #20242c; color: #d8dde6; padding: 1px 4px; }"));
    l->addWidget(title);
    all[i]->setMinimumSize(160, 140);
    l->addWidget(all[i], 1);
    grid->addWidget(box, i / 3, i % 3);
    viewBoxes_[static_cast<size_t>(i)] = box;
  }
  splitter->addWidget(left);
  splitter->addWidget(views);
  splitter->setStretchFactor(0, 0);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({400, 1100});
  setCentralWidget(splitter);

  for (SliceView* v : slices_) {
    connect(v, &SliceView::cursorMoved, this, [this, v](const Eigen::Vector3d& p) {
      for (SliceView* o : slices_)
        if (o != v) o->setCursor(p);
      sceneView_->setCrosshair(p);
    });
    connect(v, &SliceView::windowLevelChanged, this, [this, v](double w, double l) {
      for (SliceView* o : slices_)
        if (o != v) o->setWindowLevel(w, l);
      for (ResliceView* r : reslices_) r->setWindowLevel(w, l);
    });
    connect(v, &SliceView::pointClicked, this, &MainWindow::placePoint);
    connect(v, &SliceView::controlPointDragged, this, [this](int index, const Eigen::Vector3d& p) {
      if (currentStep_ != Step::Plan) return;
      document_->undoStack()->push(new MoveControlPointCommand(document_, index, {p.x(), p.y(), p.z()}));
      planPanel_->selectPoint(index);
    });
  }
  // The 3D view places points as the slices do: a click on the foam, the same undoable command.
  connect(sceneView_, &SceneView::pointClicked, this, &MainWindow::placePoint);
  connect(stepList_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row < 0 || row >= static_cast<int>(kSteps.size())) return;
    if (!goToStep(kSteps[static_cast<size_t>(row)])) {
      const QSignalBlocker block(stepList_);
      stepList_->setCurrentRow(static_cast<int>(currentStep_));
    }
  });
}

void MainWindow::createPanels() {
  importPanel_ = new ImportPanel(panels_);
  segmentPanel_ = new SegmentPanel(panels_);
  meshPanel_ = new MeshPanel(panels_);
  planPanel_ = new PlanPanel(panels_);
  panels_->addWidget(importPanel_);
  panels_->addWidget(segmentPanel_);
  panels_->addWidget(meshPanel_);
  panels_->addWidget(planPanel_);
  createGuidance();  // the Guide and Replay panels, the AR view and the live plots
  connect(importPanel_, &ImportPanel::demoRequested, this, [this] {
    if (maybeSave()) importDemoPhantom();
  });
  connect(importPanel_, &ImportPanel::openFileRequested, this, &MainWindow::openImageDialog);
  connect(importPanel_, &ImportPanel::openFolderRequested, this, &MainWindow::openFolderDialog);
  connect(importPanel_, &ImportPanel::importSeriesRequested, this,
          [this](const QString& folder, const QString& uid) {
            if (maybeSave()) importPath(folder, uid);
          });
  connect(segmentPanel_, &SegmentPanel::thresholdsChanged, this, [this] { previewTimer_.start(); });
  connect(segmentPanel_, &SegmentPanel::opacityChanged, this, [this](double o) {
    for (SliceView* v : slices_) v->setLabelOpacity(o);
    for (ResliceView* r : reslices_) r->setLabelOpacity(o);
  });
  connect(segmentPanel_, &SegmentPanel::segmentRequested, this, &MainWindow::segmentNow);
  connect(meshPanel_, &MeshPanel::meshRequested, this, &MainWindow::meshNow);
  connect(meshPanel_, &MeshPanel::colouringChanged, this, &MainWindow::refreshScene);
  connect(planPanel_, &PlanPanel::fromThreadRequested, this, &MainWindow::planFromThread);
  connect(planPanel_, &PlanPanel::placementToggled, this, [this](bool on) {
    for (SliceView* v : slices_) v->setPlacementEnabled(on);
    sceneView_->setPlacementEnabled(on);
    statusBar()->showMessage(on ? tr("Placement: click in a slice or on the foam in 3D to add a point; drag a point in a slice to move it.")
                                : tr("Placement off: clicks move the cursor."),
                             6000);
  });
  connect(planPanel_, &PlanPanel::deleteRequested, this, [this](int index) {
    document_->undoStack()->push(new DeleteControlPointCommand(document_, index));
  });
  connect(planPanel_, &PlanPanel::clearRequested, this, [this] {
    document_->undoStack()->push(
        new SetTrajectoryCommand(document_, {}, io::TrajectorySource::None, tr("Clear the trajectory")));
  });
  connect(planPanel_, &PlanPanel::selectionChanged, this, [this] { refreshTrajectory(); });
  connect(planPanel_, &PlanPanel::arcPositionChanged, this, [this](double mm) {
    for (ResliceView* r : reslices_) r->setArcPosition(mm);
  });
  connect(planPanel_, &PlanPanel::dryRunRequested, this, &MainWindow::dryRun);
  connect(planPanel_, &PlanPanel::supportsChosen, this, [this](const engine::SupportSelector& selector) {
    io::CaseModel model = document_->data().model;
    model.supports = selector;
    document_->setModel(model);
  });
}

void MainWindow::connectDocument() {
  connect(document_, &CaseDocument::imageChanged, this, [this] {
    auto volume = document_->volume();
    for (SliceView* v : slices_) v->setVolume(volume);
    for (ResliceView* r : reslices_) r->setVolume(volume);
    for (SliceView* v : slices_) v->setLabels(document_->labels());
    for (ResliceView* r : reslices_) r->setLabels(document_->labels());
    refreshScene();
    refreshSteps();
  });
  connect(document_, &CaseDocument::segmentationChanged, this, [this] {
    for (SliceView* v : slices_) v->setLabels(document_->labels());
    for (ResliceView* r : reslices_) r->setLabels(document_->labels());
    segmentPanel_->setParameters(document_->data().parameters);
    segmentPanel_->showResults(document_->segmentation() ? &*document_->segmentation() : nullptr, document_->data());
    refreshScene();
    refreshSteps();
  });
  connect(document_, &CaseDocument::meshChanged, this, [this] {
    planPanel_->markDryRunOutOfDate(tr("the mesh changed"));
    meshPanel_->setParameters(document_->data().parameters);
    meshPanel_->showQuality(document_->meshQuality() ? &*document_->meshQuality() : nullptr);
    refreshScene();
    refreshSteps();
  });
  connect(document_, &CaseDocument::trajectoryChanged, this, [this] {
    planPanel_->markDryRunOutOfDate(tr("the trajectory changed"));
    refreshTrajectory();
    refreshSteps();
  });
  connect(document_, &CaseDocument::modelChanged, this, [this] {
    planPanel_->markDryRunOutOfDate(tr("the supports changed"));
    refreshScene();
    refreshSteps();
  });
  connect(document_, &CaseDocument::dirtyChanged, this, [this] { refreshSteps(); });
  connect(document_, &CaseDocument::fileChanged, this, [this] { refreshSteps(); });
}

// What the workflow's background work hands back: shown in the panels, the error banner and the status bar.
void MainWindow::connectWorkflow() {
  connect(workflow_, &WorkflowController::succeeded, this, &MainWindow::clearError);
  connect(workflow_, &WorkflowController::failed, this, &MainWindow::showError);
  const auto stopDemo = [this](const QString& message) {  // a failed step ends the demo's chain
    demoChain_ = false;
    showError(message);
  };
  connect(workflow_, &WorkflowController::segmentationFailed, this, stopDemo);
  connect(workflow_, &WorkflowController::meshingFailed, this, stopDemo);
  connect(workflow_, &WorkflowController::statusMessage, this,
          [this](const QString& message, int timeoutMs) { statusBar()->showMessage(message, timeoutMs); });
  connect(workflow_, &WorkflowController::demoImported, this, [this](const QString& summary) {
    importPanel_->setSummary(summary);
    goToStep(Step::Segment);
    continueDemo();
  });
  connect(workflow_, &WorkflowController::imported, this, [this](const QString& path, const QString& summary) {
    importPanel_->setSummary(summary);
    addRecentFile(path);
    goToStep(Step::Segment);
  });
  connect(workflow_, &WorkflowController::seriesFound, this,
          [this](const QString& folder, const std::vector<io::DicomSeriesInfo>& series) {
            goToStep(Step::Import);
            importPanel_->setSeries(folder, series);
          });
  connect(workflow_, &WorkflowController::segmented, this, &MainWindow::continueDemo);
  connect(workflow_, &WorkflowController::meshed, this, [this] {
    if (!demoChain_) goToStep(Step::Mesh);
    continueDemo();
  });
  connect(workflow_, &WorkflowController::dryRunResult, planPanel_, &PlanPanel::setDryRunResult);
  // The dry run's plant in 3D while the Plan step is shown, its stress on a scale that grows with the run's
  // largest stress, as the Guide step's does.
  connect(workflow_, &WorkflowController::dryRunFrame, this,
          [this](std::shared_ptr<const DryRunFrame> f) {
            if (currentStep_ != Step::Plan || !f || !f->mesh) return;
            // The run's first frame: the deforming foam replaces the case's static view.
            if (!sceneView_->hasLiveState()) {
              sceneView_->clearCase();
              dryRunStressScale_ = 0.0;
            }
            for (double v : f->vonMises) dryRunStressScale_ = std::max(dryRunStressScale_, v);
            sceneView_->showLiveState(*f->mesh, f->tissue, f->vonMises, dryRunStressScale_, f->needle, f->trajectory,
                                      f->target);
          });
}

// Workflow ---------------------------------------------------------------------------------------------

bool MainWindow::stepEnabled(Step step) const { return stepAvailable(*document_, step); }

QString MainWindow::stepToolTip(Step step) const {
  return stepList_->item(static_cast<int>(step))->toolTip();
}

bool MainWindow::goToStep(Step step) {
  if (!stepEnabled(step)) {
    statusBar()->showMessage(stepRequirement(*document_, step), 8000);
    return false;
  }
  currentStep_ = step;
  panels_->setCurrentIndex(static_cast<int>(step));
  {
    const QSignalBlocker block(stepList_);
    stepList_->setCurrentRow(static_cast<int>(step));
  }
  const bool plan = step == Step::Plan;
  for (SliceView* v : slices_) v->setPlacementEnabled(plan && planPanel_->placementMode());
  sceneView_->setPlacementEnabled(plan && planPanel_->placementMode());
  if (step == Step::Segment && !document_->hasSegmentation()) previewThresholds();
  arrangeViews(step);
  refreshScene();
  refreshSteps();
  return true;
}

void MainWindow::refreshSteps() {
  for (Step s : kSteps) {
    QListWidgetItem* item = stepList_->item(static_cast<int>(s));
    const QString need = stepRequirement(*document_, s);
    item->setFlags(need.isEmpty() ? (Qt::ItemIsEnabled | Qt::ItemIsSelectable) : Qt::NoItemFlags);
    item->setToolTip(need.isEmpty() ? tr("Go to this step") : need);
  }
  const bool busy = tasks_->busy();
  const bool hasVolume = document_->hasImage();
  segmentPanel_->segmentButton()->setEnabled(!busy && hasVolume);
  segmentPanel_->segmentButton()->setToolTip(hasVolume ? tr("One click: the foam block, the thread's centerline, the markers and the obstacles (Ctrl+G)")
                                                       : tr("Needs the CT: this case's image was not found"));
  meshPanel_->meshButton()->setEnabled(!busy && document_->hasSegmentation());
  planPanel_->fromThreadButton()->setEnabled(!document_->data().threadCenterline.empty());
  planPanel_->fromThreadButton()->setToolTip(document_->data().threadCenterline.empty()
                                                 ? tr("No thread was found in the segmentation")
                                                 : tr("Control points along the segmented thread's centerline, one every 10 mm (Ctrl+T)"));
  planPanel_->dryRunButton()->setEnabled(!busy && document_->hasTrajectory() && document_->hasMesh());
  saveAction_->setEnabled(document_->hasImage() || document_->hasSegmentation());
  saveAsAction_->setEnabled(saveAction_->isEnabled());
  if (!busy) hint_->setText(nextAction(*document_));
  const QString name = document_->filePath().isEmpty() ? (document_->data().name.empty() ? tr("untitled")
                                                                                        : QString::fromStdString(document_->data().name))
                                                       : QFileInfo(document_->filePath()).fileName();
  setWindowTitle(tr("%1%2 — NeedleSteer").arg(name, document_->isDirty() ? QStringLiteral(" *") : QString()));
}

void MainWindow::refreshScene() {
  const io::Case& c = document_->data();
  sceneView_->clearCase();
  // Guide and Replay show the simulation's live state (main_window_guidance.cpp), not the case.
  if (currentStep_ == Step::Guide || currentStep_ == Step::Replay) return;
  const bool meshStep = currentStep_ == Step::Mesh;
  if (c.mesh && meshStep) {
    if (meshPanel_->colourByQuality()) {
      const std::vector<double> q = minDihedralPerTet(*c.mesh);
      sceneView_->showTetMesh(*c.mesh, &q, tr("min dihedral (°)"));
    } else {
      sceneView_->showTetMesh(*c.mesh);
    }
  } else if (c.surface) {
    sceneView_->showSurface(*c.surface, kFoamColour, 0.35);
  } else if (document_->volume()) {
    sceneView_->showVolume(document_->volume());
  }
  if (!c.markers.empty()) sceneView_->showMarkers(toEigen(c.markers));
  if (c.mesh) showSupports(meshStep || currentStep_ == Step::Plan);
  if (c.trajectory.curve.size() >= 2) sceneView_->showTrajectory(toEigen(c.trajectory.curve), toEigen(c.trajectory.controlPoints));
  sceneView_->resetCamera();
}

// The model's supports resolved on the case's mesh: their count (or why they are unusable) in the Plan step's
// panel and, in 3D, the fixed nodes when `inScene`.
void MainWindow::showSupports(bool inScene) {
  const io::Case& c = document_->data();
  auto nodes = engine::selectSupports(*c.mesh, c.model.supports);
  planPanel_->showSupports(c.model.supports, nodes ? static_cast<int>(nodes->size()) : 0,
                           nodes ? QString() : QString::fromStdString(nodes.error()));
  if (!nodes || !inScene) return;
  const Eigen::Matrix3Xd x = c.mesh->restPositions();
  std::vector<Eigen::Vector3d> mm;
  mm.reserve(nodes->size());
  for (int n : *nodes) mm.push_back(x.col(n) * 1e3);
  sceneView_->showSupports(mm);
}

void MainWindow::refreshTrajectory() {
  const io::Case& c = document_->data();
  const auto curve = toEigen(c.trajectory.curve);
  const auto cps = toEigen(c.trajectory.controlPoints);
  const int selected = planPanel_->selectedPoint();
  for (SliceView* v : slices_) {
    v->setTrajectory(curve);
    v->setControlPoints(cps, selected);
  }
  for (ResliceView* r : reslices_) {
    r->setTrajectory(curve);
    r->setArcPosition(planPanel_->arcPosition());
  }
  planPanel_->showTrajectory(c, document_->metrics());
  if (curve.size() >= 2 || c.trajectory.controlPoints.empty()) {
    sceneView_->showTrajectory(curve, cps);
  }
}

void MainWindow::showError(const QString& message) {
  lastError_ = message;
  errorBanner_->setText(message);
  errorBanner_->show();
  statusBar()->showMessage(tr("Error: see the message above the panel."), 8000);
}

void MainWindow::clearError() {
  lastError_.clear();
  errorBanner_->hide();
}

void MainWindow::waitForIdle() {
  do {
    tasks_->waitForIdle();
    QCoreApplication::processEvents();
  } while (tasks_->busy());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  demoChain_ = false;
  tasks_->cancel();
  emergencyStop();  // nothing moves once the window is gone
  CaseDocument::discardRecovery();
  QSettings().setValue(QStringLiteral("window/geometry"), saveGeometry());
  event->accept();
}

}  // namespace needlesteer::ui
