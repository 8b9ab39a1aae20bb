// MainWindow's Guide and Replay steps: their panels (guidance session, robot, replay), the AR view of the
// two cameras and the live plots in the view area, the live state in the 3D view, and the emergency stop.
#include <QLabel>
#include <QScrollArea>
#include <QScrollBar>
#include <QStatusBar>
#include <QVBoxLayout>
#include <QGridLayout>
#include <QStackedWidget>

#include "needlesteer/io/files/case_scenario.hpp"
#include "needlesteer/io/guidance/foam_registration.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"
#include "needlesteer/ui/ar_camera_pane.hpp"
#include "needlesteer/ui/ar_view.hpp"
#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/guide_panel.hpp"
#include "needlesteer/ui/guide_plots.hpp"
#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/replay_panel.hpp"
#include "needlesteer/ui/robot_panel.hpp"
#include "needlesteer/ui/scene_view.hpp"
#include "replay_stress.hpp"

namespace needlesteer::ui {

namespace {

QWidget* titledBox(const QString& title, QWidget* content, QWidget* parent) {
  auto* box = new QWidget(parent);
  auto* l = new QVBoxLayout(box);
  l->setContentsMargins(0, 0, 0, 0);
  l->setSpacing(0);
  auto* t = new QLabel(title, box);
  t->setStyleSheet(QStringLiteral("QLabel { background: #20242c; color: #d8dde6; padding: 1px 4px; }"));
  l->addWidget(t);
  l->addWidget(content, 1);
  return box;
}

// The AR overlay of a plant state: the deformed path, the needle, the foam's top outline (its rest
// bounding box: the block is held at its corner edges) and the stress at the tetrahedra's centroids.
ArOverlayScene overlayOf(const engine::TetMesh& rest, const Eigen::Matrix3Xd& x, const std::vector<double>& vonMises,
                         const std::vector<engine::Vec3>& needle, const std::vector<engine::Vec3>& trajectory,
                         double scale) {
  ArOverlayScene o;
  o.trajectory = trajectory;
  o.needle = needle;
  engine::Vec3 lo = engine::Vec3::Constant(1e9), hi = engine::Vec3::Constant(-1e9);
  for (const auto& p : rest.nodes) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  o.outline = {{lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()}, {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  for (std::size_t e = 0; e < rest.tets.size() && e < vonMises.size(); e += 3) {  // a third: legible discs
    engine::Vec3 c = engine::Vec3::Zero();
    for (int n : rest.tets[e]) c += x.col(n);
    o.stressPoints.push_back(c / 4.0);
    o.stressValues.push_back(vonMises[e]);
  }
  o.stressLow = 0;
  o.stressHigh = scale;
  return o;
}


}  // namespace

void MainWindow::createGuidance() {
  // The view area's Guide/Replay items: the two cameras across the top, the plots beside the 3D view.
  auto* grid = qobject_cast<QGridLayout*>(viewBoxes_[0]->parentWidget()->layout());
  arView_ = new ArCameraView(viewBoxes_[0]->parentWidget());
  arBox_ = titledBox(tr("Cameras (augmented reality)"), arView_, viewBoxes_[0]->parentWidget());
  guidePlots_ = new GuidePlots(viewBoxes_[0]->parentWidget());
  plotsBox_ = titledBox(tr("Live plots"), guidePlots_, viewBoxes_[0]->parentWidget());
  grid->addWidget(arBox_, 0, 0, 1, 3);
  grid->addWidget(plotsBox_, 1, 1, 1, 2);
  arBox_->hide();
  plotsBox_->hide();

  // The Guide page: the session's controls above the robot's.
  auto* scroll = new QScrollArea(panels_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* page = new QWidget(scroll);
  auto* layout = new QVBoxLayout(page);
  layout->setContentsMargins(0, 0, 0, 0);
  guidePanel_ = new GuidePanel(guidePlots_, page);
  robotPanel_ = new RobotPanel(page);
  layout->addWidget(guidePanel_);
  layout->addWidget(robotPanel_);
  layout->addStretch(1);
  scroll->setWidget(page);
  // Never scrolled sideways: the column is as wide as the panels need, so Stop and the robot's
  // buttons are always in view (the list of steps and the other pages share that width).
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(page->minimumSizeHint().width() + scroll->verticalScrollBar()->sizeHint().width());
  scroll->setObjectName(QStringLiteral("guidePage"));
  panels_->addWidget(scroll);
  auto* replayScroll = new QScrollArea(panels_);  // the panel is taller than a laptop's screen allows
  replayScroll->setWidgetResizable(true);
  replayScroll->setFrameShape(QFrame::NoFrame);
  replayPanel_ = new ReplayPanel(replayScroll);
  replayPanel_->setMinimumHeight(replayPanel_->sizeHint().height());
  replayScroll->setWidget(replayPanel_);
  panels_->addWidget(replayScroll);

  connect(guidePanel_, &GuidePanel::frameReady, this, &MainWindow::showGuidanceFrame);
  connect(guidePanel_, &GuidePanel::failed, this, &MainWindow::showError);
  // Before each session: the tracker the robot panel holds then, if any (the check keeps it alive).
  connect(guidePanel_, &GuidePanel::aboutToStart, this, &MainWindow::updateTrackingCheck);
  connect(guidePanel_, &GuidePanel::aboutToRegister, this, &MainWindow::updateTrackingCheck);
  connect(guidePanel_, &GuidePanel::started, this, [this] {
    robotPanel_->setLinkLocked(true);  // the session's worker sends to this link until it ends
    clearError();
    statusBar()->showMessage(tr("Inserting: Esc or EMERGENCY STOP stops everything."), 8000);
  });
  connect(guidePanel_, &GuidePanel::finished, this, [this](const QString& status, const QString& recording) {
    robotPanel_->setLinkLocked(false);
    statusBar()->showMessage(tr("The insertion ended (%1); recorded in %2").arg(status, recording), 12000);
  });
  // The session sends its commands to whatever link the robot panel holds now.
  connect(robotPanel_, &RobotPanel::stateChanged, this, [this] { guidePanel_->setRobotLink(robotPanel_->link()); });
  // The hand–eye calibration registers the robot to the tracker (for a real foam the Guide panel adds
  // the foam's registration, tracker ← model; otherwise the tracker's frame is taken for the model's).
  connect(robotPanel_, &RobotPanel::handEyeCalibrated, this, [this](const Eigen::Isometry3d& robotToImage) {
    guidePanel_->setRobotFromModel(robotToImage.inverse());
    statusBar()->showMessage(tr("Hand–eye calibration applied: the next insertion sends its poses in the robot's frame."), 8000);
  });
  connect(robotPanel_, &RobotPanel::faulted, this, [this](const QString& why) { showError(tr("Robot fault: %1").arg(why)); });
  connect(replayPanel_, &ReplayPanel::simulationShown, this, &MainWindow::showReplayState);
  // Live, every camera frame shown is recorded: a file's frame by its index, a camera's pixels.
  for (auto [pane, name] : {std::pair{arView_->top(), "top"}, std::pair{arView_->front(), "front"}}) {
    connect(pane, &ArCameraPane::frameShown, this, [this, pane = pane, name = std::string(name)](int index, double) {
      io::GuidanceSession* s = guidePanel_->session();
      if (currentStep_ != Step::Guide || !s || s->state() == io::GuidanceState::finished) return;
      io::VideoFrameSample f;
      f.camera = name;
      f.frameIndex = index;
      if (pane->sourceIsFile()) {
        f.videoPath = pane->sourcePath().toStdString();
      } else {
        f.image = pane->rawFrame();
      }
      s->recordVideoFrame(std::move(f));
    });
  }
  // Replayed, a recorded frame of a video file is shown again in its camera's pane.
  connect(replayPanel_, &ReplayPanel::snapshotChanged, this, [this](const io::RecordingSnapshot& snapshot) {
    if (!snapshot.frame) return;
    ArCameraPane* pane = snapshot.frame->camera == "front" ? arView_->front() : arView_->top();
    if (snapshot.frame->videoPath.empty()) {  // a camera's pixels, kept in the recording as JPEG
      if (snapshot.frame->jpeg.empty()) return;
      auto image = io::decodeImage(snapshot.frame->jpeg);
      if (!image) {
        showError(tr("Replay: a recorded camera frame cannot be decoded: %1").arg(QString::fromStdString(image.error())));
        return;
      }
      image->index = snapshot.frame->frameIndex;
      image->time = snapshot.frame->time;
      pane->showRecordedFrame(std::move(image).value());
      return;
    }
    const QString path = QString::fromStdString(snapshot.frame->videoPath);
    if (pane->sourcePath() != path && !pane->openFile(path)) return;  // the pane says why
    pane->pause();
    if (pane->frameIndex() != snapshot.frame->frameIndex) pane->showFrame(snapshot.frame->frameIndex);
  });
  connect(replayPanel_, &ReplayPanel::errorShown, this, &MainWindow::showError);
}

// Guide and Replay put the cameras and the 3D view (and, live, the plots) where the slices were.
void MainWindow::arrangeViews(Step step) {
  const bool live = step == Step::Guide || step == Step::Replay;
  for (int i = 0; i < 6; ++i) viewBoxes_[static_cast<size_t>(i)]->setVisible(!live || i == 3);
  arBox_->setVisible(live);
  plotsBox_->setVisible(step == Step::Guide);
  // Replay has no live plots (its panel plots the recording): the 3D view takes the whole row.
  auto* grid = qobject_cast<QGridLayout*>(viewBoxes_[3]->parentWidget()->layout());
  grid->removeWidget(viewBoxes_[3]);
  grid->addWidget(viewBoxes_[3], 1, 0, 1, step == Step::Replay ? 3 : 1);
  if (step == Step::Guide) {
    guidePanel_->setRobotLink(robotPanel_->link());
    const io::Case& c = document_->data();
    if (auto scenario = io::caseScenario(c)) {
      guidePanel_->setScenario(*scenario, QString::fromStdString(c.name));
      robotPanel_->setSimulatedPlant(scenario->plant);
    } else {
      guidePanel_->setScenarioError(QString::fromStdString(scenario.error()));
      robotPanel_->setSimulatedPlant(std::nullopt);
    }
  }
}

void MainWindow::updateTrackingCheck() {
  std::shared_ptr<const io::TrackerReceiver> tracker = robotPanel_->trackerReceiver();
  if (!tracker) {
    guidePanel_->setTrackingCheck({});
    guidePanel_->setMarkerSource({});
    return;
  }
  guidePanel_->setTrackingCheck([tracker] { return !tracker->health().stale; });
  // The real foam's markers, in the order of the model's (M0, M1, … as the tracker names them): the case's.
  const std::size_t count = document_->data().markers.size();
  guidePanel_->setMarkerSource(io::tissueMarkerSource(tracker, count));
}

void MainWindow::showGuidanceFrame(const io::GuidanceFrame& f) {
  const io::GuidanceSession* s = guidePanel_->session();
  if (!s) return;
  const double scale = guidePanel_->stressScale();
  sceneView_->showLiveState(s->restMesh(), f.tissue, f.vonMises, scale, f.needle, f.trajectory, f.target);
  arView_->setOverlay(overlayOf(s->restMesh(), f.tissue, f.vonMises, f.needle, f.trajectory, scale));
}

void MainWindow::showReplayState(const std::vector<Eigen::Vector3d>& needle, const Eigen::Matrix3Xd& displacements,
                                 const engine::Scenario& scenario) {
  const auto& plant = scenario.plant;
  if (!replayStress_ || replayStress_->cells != plant.cells || replayStress_->geometry != plant.geometry ||
      replayStress_->e != plant.tissueE || replayStress_->nu != plant.tissueNu) {
    replayStress_ = std::make_unique<ReplayStress>();
    const engine::SceneDescription d = engine::sceneDescription(plant);
    replayStress_->cells = plant.cells;
    replayStress_->geometry = plant.geometry;
    replayStress_->e = plant.tissueE;
    replayStress_->nu = plant.tissueNu;
    replayStress_->mesh = d.mesh;
    auto field = engine::CorotationalTetraForceField::create(d.mesh, d.materials);
    if (field) replayStress_->field.emplace(std::move(field).value());
  }
  ReplayStress& r = *replayStress_;
  if (static_cast<std::size_t>(displacements.cols()) != r.mesh.nodes.size()) return;
  Eigen::Matrix3Xd x = displacements;
  for (Eigen::Index i = 0; i < x.cols(); ++i) x.col(i) += r.mesh.nodes[static_cast<std::size_t>(i)];
  std::vector<double> stress(r.mesh.tets.size(), 0.0);
  if (r.field) {
    r.field->updateRotations(x);
    stress = r.field->vonMisesStress(x);
  }
  for (double v : stress) r.scale = std::max(r.scale, v);
  // The desired path, deformed with the foam: the scenario's points moved with their elements.
  std::vector<engine::Vec3> path;
  if (auto t = engine::Trajectory::embed(scenario.trajectory, r.mesh.tets, r.mesh.restPositions()))
    for (int j = 0; j < t->size(); ++j) path.push_back(t->vertex(j, x));
  const engine::Vec3 target = path.empty() ? engine::Vec3::Zero() : path.back();
  sceneView_->showLiveState(r.mesh, x, stress, r.scale, needle, path, target);
  arView_->setOverlay(overlayOf(r.mesh, x, stress, needle, path, r.scale));
}

void MainWindow::emergencyStop() {
  // The robot first, then the session: neither waits for the other.
  if (robotPanel_) robotPanel_->emergencyStop();
  if (guidePanel_) guidePanel_->emergencyStop();
  statusBar()->showMessage(tr("EMERGENCY STOP: the robot was told to stop and the insertion ended."), 15000);
}

}  // namespace needlesteer::ui
