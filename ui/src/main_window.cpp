#include "needlesteer/ui/main_window.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/version.hpp"
#include "needlesteer/io/image_import.hpp"
#include "needlesteer/io/library_versions.hpp"
#include "needlesteer/io/meshing.hpp"
#include "needlesteer/io/phantom.hpp"
#include "needlesteer/io/segmentation.hpp"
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

// Resources of a static library must be registered explicitly, from outside any namespace.
static void initNeedleSteerResources() { Q_INIT_RESOURCE(needlesteer); }

namespace needlesteer::ui {

namespace {

constexpr int kMaxRecentFiles = 8;
constexpr double kControlPointSpacingMm = 10.0;  // along the thread, for the trajectory from it
constexpr double kInsertToleranceMm = 3.0;       // a click this close to the path inserts a point into it
const QColor kFoamColour(242, 201, 76);          // as the slice views' foam overlay (labelColour)

const char* kDemoFormat = "synthetic";
const char* kDemoDescription = "demo phantom (seed 1)";

std::vector<Eigen::Vector3d> toEigen(const std::vector<io::PointMm>& ps) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ps.size());
  for (const auto& p : ps) out.emplace_back(p[0], p[1], p[2]);
  return out;
}

io::CaseImage imageReference(const io::Volume& v) {
  io::CaseImage im;
  im.path = v.metadata.sourcePath;
  im.seriesUid = v.metadata.seriesUid;
  im.format = v.metadata.sourceFormat;
  im.description = v.metadata.seriesDescription;
  im.size = v.size;
  im.spacing = v.spacing;
  im.origin = v.origin;
  im.direction = v.direction;
  return im;
}

bool sameGeometry(const io::CaseImage& a, const io::CaseImage& b) {
  return a.size == b.size && a.spacing == b.spacing && a.origin == b.origin && a.direction == b.direction;
}

// The axis-aligned bounds (mm) of the foam's voxel faces, with everything inside it (thread, obstacles).
bool foamBounds(const io::LabelImage& l, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  std::array<int, 3> imin{l.size[0], l.size[1], l.size[2]}, imax{-1, -1, -1};
  for (int k = 0; k < l.size[2]; ++k)
    for (int j = 0; j < l.size[1]; ++j)
      for (int i = 0; i < l.size[0]; ++i) {
        const auto v = l.labels[static_cast<size_t>(i + l.size[0] * (j + l.size[1] * k))];
        if (v != io::kLabelFoam && v != io::kLabelThread && v != io::kLabelObstacle) continue;
        const std::array<int, 3> ijk{i, j, k};
        for (int a = 0; a < 3; ++a) {
          imin[static_cast<size_t>(a)] = std::min(imin[static_cast<size_t>(a)], ijk[static_cast<size_t>(a)]);
          imax[static_cast<size_t>(a)] = std::max(imax[static_cast<size_t>(a)], ijk[static_cast<size_t>(a)]);
        }
      }
  if (imax[0] < 0) return false;
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (int corner = 0; corner < 8; ++corner) {
    std::array<double, 3> idx{};
    for (int a = 0; a < 3; ++a)
      idx[static_cast<size_t>(a)] = ((corner >> a) & 1) ? imax[static_cast<size_t>(a)] + 0.5 : imin[static_cast<size_t>(a)] - 0.5;
    for (int r = 0; r < 3; ++r) {
      double x = l.origin[static_cast<size_t>(r)];
      for (int c = 0; c < 3; ++c)
        x += l.direction[static_cast<size_t>(r * 3 + c)] * l.spacing[static_cast<size_t>(c)] * idx[static_cast<size_t>(c)];
      lo[static_cast<size_t>(r)] = std::min(lo[static_cast<size_t>(r)], x);
      hi[static_cast<size_t>(r)] = std::max(hi[static_cast<size_t>(r)], x);
    }
  }
  return true;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  initNeedleSteerResources();
  setWindowTitle(tr("NeedleSteer"));
  setWindowIcon(QIcon(QStringLiteral(":/needlesteer/icon.svg")));
  document_ = new CaseDocument(this);
  tasks_ = new TaskRunner(this);
  createViews();
  createPanels();
  createActions();
  createMenusAndToolbar();
  connectDocument();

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
  for (int i = 0; i < 2; ++i) {
    auto* later = new QLabel(tr("This step comes with issue #7 (guidance with the robot and tracker; replay of "
                                "recordings)."),
                             panels_);
    later->setWordWrap(true);
    later->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    panels_->addWidget(later);
  }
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
    statusBar()->showMessage(on ? tr("Placement: click in a slice to add a point; drag a point to move it.")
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
}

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
    meshPanel_->setParameters(document_->data().parameters);
    meshPanel_->showQuality(document_->meshQuality() ? &*document_->meshQuality() : nullptr);
    refreshScene();
    refreshSteps();
  });
  connect(document_, &CaseDocument::trajectoryChanged, this, [this] {
    refreshTrajectory();
    refreshSteps();
  });
  connect(document_, &CaseDocument::dirtyChanged, this, [this] { refreshSteps(); });
  connect(document_, &CaseDocument::fileChanged, this, [this] { refreshSteps(); });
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
  if (step == Step::Segment && !document_->hasSegmentation()) previewThresholds();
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
  if (c.trajectory.curve.size() >= 2) sceneView_->showTrajectory(toEigen(c.trajectory.curve), toEigen(c.trajectory.controlPoints));
  sceneView_->resetCamera();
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
  const bool started = tasks_->start(tr("Generating the demo phantom…"), [this](const io::ProgressCallback& progress,
                                                                            const std::atomic<bool>&) -> TaskRunner::Finish {
    io::PhantomOptions options;  // the defaults: seed 1, what needlesteer-cli phantom writes
    auto phantom = std::make_shared<io::Phantom>(io::makePhantom(options));
    progress(1.0);
    return [this, phantom] {
      auto volume = std::make_shared<io::Volume>(std::move(phantom->volume));
      io::CaseImage ref = imageReference(*volume);
      ref.path.clear();
      ref.format = kDemoFormat;
      ref.description = kDemoDescription;
      clearError();
      document_->setImage(volume, ref, tr("Demo phantom"));
      importPanel_->setSummary(tr("<b>Demo phantom</b>: %1 × %2 × %3 voxels of %4 mm, generated.")
                                   .arg(volume->size[0])
                                   .arg(volume->size[1])
                                   .arg(volume->size[2])
                                   .arg(volume->spacing[0]));
      goToStep(Step::Segment);
      continueDemo();
    };
  });
  if (!started) statusBar()->showMessage(tr("Busy: wait for the running task or cancel it."), 5000);
}

void MainWindow::importPath(const QString& path, const QString& seriesUid) {
  const std::string p = path.toStdString(), uid = seriesUid.toStdString();
  tasks_->start(tr("Importing %1…").arg(QFileInfo(path).fileName()),
                [this, p, uid, path](const io::ProgressCallback& progress, const std::atomic<bool>& cancel) -> TaskRunner::Finish {
                  io::ImportOptions options;
                  options.seriesUid = uid;
                  options.progress = progress;
                  options.cancel = &cancel;
                  auto result = io::importImageWithReport(p, options);
                  if (cancel) return {};
                  if (!result) {
                    const QString error = QString::fromStdString(result.error());
                    return [this, error] { showError(error); };
                  }
                  auto shared = std::make_shared<io::ImportResult>(std::move(result).value());
                  return [this, shared, path] {
                    auto volume = std::make_shared<io::Volume>(std::move(shared->volume));
                    clearError();
                    document_->setImage(volume, imageReference(*volume), QFileInfo(path).completeBaseName());
                    QString warnings;
                    for (const auto& w : shared->report.warnings) warnings += QStringLiteral("<li>%1</li>").arg(QString::fromStdString(w).toHtmlEscaped());
                    importPanel_->setSummary(tr("<b>%1</b> (%2): %3 × %4 × %5 voxels, spacing %6 × %7 × %8 mm%9")
                                                 .arg(path.toHtmlEscaped(), QString::fromStdString(shared->report.format))
                                                 .arg(volume->size[0])
                                                 .arg(volume->size[1])
                                                 .arg(volume->size[2])
                                                 .arg(volume->spacing[0], 0, 'g', 4)
                                                 .arg(volume->spacing[1], 0, 'g', 4)
                                                 .arg(volume->spacing[2], 0, 'g', 4)
                                                 .arg(warnings.isEmpty() ? QString() : tr("<br>Warnings:<ul>%1</ul>").arg(warnings)));
                    addRecentFile(path);
                    goToStep(Step::Segment);
                  };
                });
}

void MainWindow::scanFolder(const QString& folder) {
  const std::string f = folder.toStdString();
  tasks_->start(tr("Looking for DICOM series in %1…").arg(QFileInfo(folder).fileName()),
                [this, f, folder](const io::ProgressCallback& progress, const std::atomic<bool>& cancel) -> TaskRunner::Finish {
                  io::ScanOptions options;
                  options.progress = progress;
                  options.cancel = &cancel;
                  auto scan = io::scanDicomFolder(f, options);
                  if (cancel) return {};
                  if (!scan) {
                    const QString error = QString::fromStdString(scan.error());
                    return [this, error] { showError(error); };
                  }
                  auto shared = std::make_shared<io::DicomFolderScan>(std::move(scan).value());
                  return [this, shared, folder] {
                    goToStep(Step::Import);
                    importPanel_->setSeries(folder, shared->series);
                    if (shared->series.empty()) {
                      showError(tr("%1: no DICOM image series (%2 files examined, %3 not DICOM).")
                                    .arg(folder)
                                    .arg(shared->filesExamined)
                                    .arg(shared->filesNotDicom));
                      return;
                    }
                    clearError();
                    statusBar()->showMessage(tr("%n series found: choose one and import it.", nullptr,
                                                static_cast<int>(shared->series.size())),
                                             8000);
                  };
                });
}

void MainWindow::segmentNow() {
  auto volume = document_->volume();
  if (!volume) {
    showError(tr("Segmentation needs the CT image: import one first."));
    return;
  }
  const io::CaseParameters parameters = segmentPanel_->parameters(document_->data().parameters);
  tasks_->start(tr("Segmenting…"), [this, volume, parameters](const io::ProgressCallback& progress,
                                                                const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    io::SegmentationOptions options;
    options.foamThresholdHu = parameters.foamThresholdHu;
    options.brightThresholdHu = parameters.brightThresholdHu;
    options.obstacleMinHu = parameters.obstacleMinHu;
    options.progress = progress;
    options.cancel = &cancel;
    auto seg = io::segment(*volume, options);
    if (cancel) return {};
    if (!seg) {
      const QString error = QString::fromStdString(seg.error());
      return [this, error] {
        demoChain_ = false;
        showError(tr("Segmentation failed: %1").arg(error));
      };
    }
    auto shared = std::make_shared<io::Segmentation>(std::move(seg).value());
    return [this, shared, parameters] {
      clearError();
      document_->setSegmentation(std::move(*shared), parameters);
      statusBar()->showMessage(tr("Segmented: %1 markers, thread %2, %3 obstacle(s).")
                                   .arg(document_->data().markers.size())
                                   .arg(document_->data().threadCenterline.empty() ? tr("not found") : tr("found"))
                                   .arg(document_->data().obstacles.size()),
                               8000);
      continueDemo();
    };
  });
}

void MainWindow::previewThresholds() {
  auto volume = document_->volume();
  if (!volume || currentStep_ != Step::Segment) return;
  const io::CaseParameters p = segmentPanel_->parameters(document_->data().parameters);
  std::shared_ptr<const io::LabelImage> preview = thresholdPreview(*volume, p);
  for (SliceView* v : slices_) v->setLabels(preview);
}

void MainWindow::meshNow() {
  const io::Case& c = document_->data();
  if (!c.labels) {
    showError(tr("Meshing needs a segmentation: segment the image first."));
    return;
  }
  const io::CaseParameters parameters = meshPanel_->parameters(c.parameters);
  auto labels = document_->labels();
  tasks_->start(tr("Meshing…"), [this, labels, parameters](const io::ProgressCallback& progress,
                                                           const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    auto fail = [this](const QString& error) -> TaskRunner::Finish {
      return [this, error] {
        demoChain_ = false;
        progress_->setRange(0, 1000);
        showError(tr("Meshing failed: %1").arg(error));
      };
    };
    engine::TetMesh mesh;
    if (parameters.cgalMesher) {
      io::TetMeshingOptions options;
      options.targetTets = parameters.targetTets;
      options.cancel = &cancel;
      options.progress = progress;
      auto m = io::meshLabelImage(*labels, options);
      if (cancel) return [this] { progress_->setRange(0, 1000); };
      if (!m) return fail(QString::fromStdString(m.error()));
      mesh = std::move(m->mesh);
    } else {
      std::array<double, 3> lo{}, hi{};
      if (!foamBounds(*labels, lo, hi)) return fail(tr("the labels hold no foam"));
      auto m = io::boxTetMesh(lo, hi, parameters.boxCells);
      if (!m) return fail(QString::fromStdString(m.error()));
      mesh = std::move(m).value();
    }
    if (cancel) return [this] { progress_->setRange(0, 1000); };
    io::SurfaceOptions surfaceOptions;
    surfaceOptions.targetReduction = 0.9;  // a 0.5 mm CT gives ~10⁵ triangles before decimation
    auto surface = io::extractSurface(*labels, surfaceOptions);
    if (!surface) return fail(QString::fromStdString(surface.error()));
    auto shared = std::make_shared<std::pair<engine::TetMesh, io::SurfaceMesh>>(std::move(mesh), std::move(surface).value());
    return [this, shared, parameters] {
      progress_->setRange(0, 1000);
      clearError();
      document_->setMesh(std::move(shared->first), std::move(shared->second), parameters);
      if (!demoChain_) goToStep(Step::Mesh);
      continueDemo();
    };
  });
}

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

void MainWindow::dryRun() {
  const io::Case& c = document_->data();
  if (c.trajectory.curve.size() < 2) return;
  engine::Scenario scenario = engine::paperScenario();
  scenario.name = c.name.empty() ? "case" : c.name;
  scenario.trajectory.clear();
  // The controller's path: the curve about every 5 mm (the paper's scenario uses 17 points on 80 mm).
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(std::lround(5.0 / c.parameters.curveStep)));
  for (size_t i = 0; i < c.trajectory.curve.size(); i += stride) {
    const auto& p = c.trajectory.curve[i];
    scenario.trajectory.emplace_back(p[0] * io::kMmToM, p[1] * io::kMmToM, p[2] * io::kMmToM);
  }
  if ((c.trajectory.curve.size() - 1) % stride != 0) {
    const auto& p = c.trajectory.curve.back();
    scenario.trajectory.emplace_back(p[0] * io::kMmToM, p[1] * io::kMmToM, p[2] * io::kMmToM);
  }
  scenario.hasObstacle = !c.obstacles.empty();
  if (scenario.hasObstacle) {
    const auto& o = c.obstacles.front();
    scenario.obstacle.center = engine::Vec3(o.centre[0], o.centre[1], o.centre[2]) * io::kMmToM;
    scenario.obstacle.radius = o.radius * io::kMmToM;
  }
  scenario.maxCommands = c.parameters.maxCommands;
  for (engine::ModelParameters* m : {&scenario.plant, &scenario.controller}) {
    m->tissueE = c.parameters.tissueE;
    m->tissueNu = c.parameters.tissueNu;
    m->muN = c.parameters.muN;
    m->dN = c.parameters.dN;
  }
  if (const auto st = engine::validate(scenario); !st) {
    showError(tr("Dry run: %1").arg(QString::fromStdString(st.error())));
    return;
  }
  planPanel_->setDryRunResult(tr("Running the closed loop…"));
  double pathLength = 0;  // the rest path: progress is the plant tip's depth along it
  for (size_t i = 1; i < scenario.trajectory.size(); ++i) pathLength += (scenario.trajectory[i] - scenario.trajectory[i - 1]).norm();
  tasks_->start(tr("Dry run: closed-loop insertion…"), [this, scenario, pathLength](const io::ProgressCallback& progress,
                                                                                    const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    auto report = engine::runClosedLoop(scenario, engine::JacobianSpace::constraint,
                                        [&](const engine::ClosedLoopSample& s) {
                                          const double byDepth = pathLength > 0 ? s.depth / pathLength : 0.0;
                                          const double byCommands = double(s.command + 1) / scenario.maxCommands;
                                          return progress(std::clamp(std::max(byDepth, byCommands), 0.0, 1.0)) && !cancel;
                                        });
    if (!report) {
      const QString error = QString::fromStdString(report.error());
      return [this, error] {
        planPanel_->setDryRunResult({});
        showError(tr("Dry run failed: %1").arg(error));
      };
    }
    auto r = std::make_shared<engine::ClosedLoopReport>(std::move(report).value());
    return [this, r] {
      clearError();
      if (r->status == "cancelled") {
        planPanel_->setDryRunResult(tr("Dry run cancelled after %1 commands.").arg(r->commands));
        return;
      }
      const bool reached = r->status == "reached";
      planPanel_->setDryRunResult(
          tr("<b>%1</b> after %2 commands. Predicted tip error: mean %3 mm, max %4 mm; depth %5 mm; "
             "closest approach to the obstacle %6 mm.")
              .arg(reached ? tr("Target reachable") : tr("Target not reached (%1)").arg(QString::fromStdString(r->status)))
              .arg(r->commands)
              .arg(r->meanError * 1e3, 0, 'f', 2)
              .arg(r->maxError * 1e3, 0, 'f', 2)
              .arg(r->finalDepth * 1e3, 0, 'f', 1)
              .arg(r->obstacleClearance * 1e3, 0, 'f', 2));
    };
  });
}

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
  findCaseImage();
  return true;
}

// The CT is referenced, not copied: read it again (or generate the demo phantom again) and check that it is
// the same grid the case was planned on.
void MainWindow::findCaseImage() {
  const io::CaseImage ref = document_->data().image;
  const bool demo = ref.format == kDemoFormat;
  if (!demo && (ref.path.empty() || !QFileInfo::exists(QString::fromStdString(ref.path)))) {
    if (!ref.path.empty())
      showError(tr("The case's image %1 was not found: the slice views show the labels only.").arg(QString::fromStdString(ref.path)));
    return;
  }
  const QString caseFile = document_->filePath();
  tasks_->start(tr("Loading the case's image…"), [this, ref, demo, caseFile](const io::ProgressCallback& progress,
                                                                          const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    std::shared_ptr<io::Volume> volume;
    if (demo) {
      volume = std::make_shared<io::Volume>(io::makePhantom(io::PhantomOptions{}).volume);
    } else {
      io::ImportOptions options;
      options.seriesUid = ref.seriesUid;
      options.progress = progress;
      options.cancel = &cancel;
      auto v = io::importImage(ref.path, options);
      if (cancel) return {};
      if (!v) {
        const QString error = QString::fromStdString(v.error());
        return [this, error] { showError(tr("The case's image could not be read: %1").arg(error)); };
      }
      volume = std::make_shared<io::Volume>(std::move(v).value());
    }
    return [this, volume, ref, caseFile] {
      if (document_->filePath() != caseFile) return;  // another case was opened meanwhile
      if (!sameGeometry(imageReference(*volume), ref)) {
        showError(tr("The image found for this case has another geometry than the one it was planned on; not used."));
        return;
      }
      document_->attachImage(volume);
    };
  });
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

void MainWindow::setLanguage(const QString& code) {
  QSettings().setValue(QStringLiteral("ui/language"), code);
  statusBar()->showMessage(tr("The language changes when NeedleSteer starts again."), 8000);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  demoChain_ = false;
  tasks_->cancel();
  CaseDocument::discardRecovery();
  QSettings().setValue(QStringLiteral("window/geometry"), saveGeometry());
  event->accept();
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
