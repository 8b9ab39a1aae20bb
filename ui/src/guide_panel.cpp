#include "needlesteer/ui/guide_panel.hpp"

#include <QCheckBox>
#include <QDateTime>
#include <QDir>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QVBoxLayout>

#include "needlesteer/ui/guide_plots.hpp"

namespace needlesteer::ui {

namespace {
constexpr int kPollMs = 15;  // the views take a new frame as soon as there is one (the session publishes ≤ 30/s)
constexpr double kMm = 1000.0;
constexpr int kPlotMs = 100;
}  // namespace

GuidePanel::GuidePanel(GuidePlots* plots, QWidget* parent) : QWidget(parent), plots_(plots) {
  recordingFolder_ = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recordings");
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(tr("Live insertion along the planned path: the inverse controller drives the "
                              "simulated foam (and the robot, when it is inserting). Everything is recorded."),
                           this);
  intro->setWordWrap(true);
  layout->addWidget(intro);
  auto* buttons = new QHBoxLayout();
  start_ = new QPushButton(tr("Start"), this);
  pause_ = new QPushButton(tr("Pause"), this);
  stop_ = new QPushButton(tr("Stop"), this);
  start_->setToolTip(tr("Start a live insertion of the planned path (recorded)"));
  pause_->setToolTip(tr("Hold: no new command, the needle stays where it is"));
  stop_->setToolTip(tr("End the insertion here"));
  for (QPushButton* b : {start_, pause_, stop_}) buttons->addWidget(b);
  layout->addLayout(buttons);
  followRobot_ = new QCheckBox(tr("Send the commands to the robot while it is inserting"), this);
  followRobot_->setChecked(true);
  layout->addWidget(followRobot_);
  realFoam_ = new QCheckBox(tr("Real foam: register on the tracker's markers (no simulated foam)"), this);
  realFoam_->setToolTip(tr("The controller's model follows the foam the tracker sees (markers M0, M1, …) and the "
                           "robot moves the real needle; without it the foam is simulated"));
  layout->addWidget(realFoam_);
  auto* registration = new QHBoxLayout();
  registerFoam_ = new QPushButton(tr("Register the foam"), this);
  registerFoam_->setToolTip(tr("Fit the markers the tracker sees now onto the model's (the foam at rest): needed "
                               "before a real foam is guided"));
  foamLabel_ = new QLabel(tr("Foam registration: none"), this);
  foamLabel_->setObjectName(QStringLiteral("foamRegistration"));
  foamLabel_->setWordWrap(true);
  registration->addWidget(registerFoam_);
  registration->addWidget(foamLabel_, 1);
  layout->addLayout(registration);
  connect(registerFoam_, &QPushButton::clicked, this, &GuidePanel::registerFoam);
  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("guideStatus"));
  status_->setWordWrap(true);
  layout->addWidget(status_);
  readout_ = new QLabel(this);
  readout_->setObjectName(QStringLiteral("guideReadout"));
  readout_->setTextFormat(Qt::RichText);
  layout->addWidget(readout_);
  recordingLabel_ = new QLabel(this);
  recordingLabel_->setWordWrap(true);
  recordingLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(recordingLabel_);
  layout->addStretch(1);
  connect(start_, &QPushButton::clicked, this, &GuidePanel::startSession);
  connect(pause_, &QPushButton::clicked, this, &GuidePanel::togglePause);
  connect(stop_, &QPushButton::clicked, this, &GuidePanel::stopSession);
  timer_.setInterval(kPollMs);
  connect(&timer_, &QTimer::timeout, this, &GuidePanel::poll);
  refresh();
}

GuidePanel::~GuidePanel() {
  timer_.stop();
  if (session_) session_->stop();
}

void GuidePanel::setScenario(const engine::Scenario& scenario, const QString& caseName, const std::string& caseJson) {
  scenario_ = scenario;
  caseName_ = caseName;
  caseJson_ = caseJson;
  hasScenario_ = scenario.trajectory.size() >= 2;
  scenarioError_.clear();
  refresh();
}

void GuidePanel::setScenarioError(const QString& why) {
  hasScenario_ = false;
  scenarioError_ = why;
  refresh();
}

bool GuidePanel::startSession() {
  if (!hasScenario_ || (session_ && session_->state() != io::GuidanceState::finished)) return false;
  emit aboutToStart();
  if (!QDir().mkpath(recordingFolder_)) {
    emit failed(tr("Cannot create the recordings folder %1").arg(recordingFolder_));
    return false;
  }
  QString base = caseName_.isEmpty() ? QStringLiteral("session") : caseName_;
  base.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9_.-]")), QStringLiteral("_"));
  const QString path = QDir(recordingFolder_).filePath(
      base + QDateTime::currentDateTimeUtc().toString(QStringLiteral("-yyyyMMdd-hhmmss-zzz")) + QStringLiteral(".nsrec"));
  io::GuidanceOptions o;
  o.scenario = scenario_;
  o.recordingPath = path.toStdString();
  o.caseJson = caseJson_;
  o.robot = followRobot_->isChecked() ? robot_ : nullptr;
  o.trackingFresh = trackingFresh_;
  o.robotFromModel = robotFromModel_;
  if (realFoam_->isChecked()) {
    if (!markerSource_ || !o.robot) {
      emit failed(tr("A real foam needs a connected tracker and a robot that is inserting"));
      return false;
    }
    if (!foamRegistration_ || registeredModel_ != io::restMarkers(scenario_.controller)) {
      emit failed(tr("Register the foam to the tracker first (Register the foam): the tracker's frame is not the "
                     "model's"));
      return false;
    }
    // The markers into the model's frame; the robot's poses from it through the tracker's.
    o.externalMarkers = io::markersInModel(markerSource_, foamRegistration_->modelFromTracker);
    o.robotFromModel = io::robotFromModel(robotFromModel_, foamRegistration_->modelFromTracker);
  }
  auto s = io::GuidanceSession::start(std::move(o));
  if (!s) {
    emit failed(tr("The insertion could not start: %1").arg(QString::fromStdString(s.error())));
    return false;
  }
  session_ = std::move(s).value();
  lastRecording_ = path;
  plots_->clear();
  pendingPlot_.clear();
  plotClock_.invalidate();
  stressScale_ = 0;
  framesSinceFps_ = 0;
  fps_ = 0;
  fpsClock_.start();
  timer_.start();
  recordingLabel_->setText(tr("Recording to %1").arg(QDir::toNativeSeparators(path)));
  refresh();
  emit started();
  return true;
}

bool GuidePanel::registerFoam() {
  emit aboutToRegister();
  const auto fail = [this](const QString& why) {
    foamLabel_->setText(why);
    emit failed(why);
    return false;
  };
  if (!hasScenario_) return fail(tr("Foam registration: no planned case"));
  const std::optional<std::vector<engine::Vec3>> seen = markerSource_ ? markerSource_() : std::nullopt;
  if (!seen) return fail(tr("Foam registration: the tracker sees no fresh markers M0, M1, … (connect it first)"));
  const std::vector<engine::Vec3> model = io::restMarkers(scenario_.controller);
  auto r = io::registerFoam(*seen, model);
  if (!r) return fail(QString::fromStdString(r.error()));
  foamRegistration_ = *r;
  registeredModel_ = model;
  foamLabel_->setText(tr("Foam registered on %1 markers: RMS %2 mm, largest %3 mm (M%4)")
                          .arg(model.size())
                          .arg(r->rms * kMm, 0, 'f', 2)
                          .arg(r->max * kMm, 0, 'f', 2)
                          .arg(r->worst));
  return true;
}

void GuidePanel::togglePause() {
  if (!session_) return;
  // What the button said when it was clicked, not the state now: a click on "Pause" just after an
  // automatic pause (stale tracking) must not resume.
  if (pause_->text() == tr("Resume")) {
    session_->resume();
  } else {
    session_->pause();
  }
  refresh();
}

void GuidePanel::stopSession() {
  if (session_) session_->stop();
  refresh();
}

void GuidePanel::emergencyStop() {
  if (session_) session_->emergencyStop();
  refresh();
}

void GuidePanel::poll() {
  if (!session_) return;
  // The plots at 10 Hz: each update repaints three charts, and the 3D view needs the GUI thread more.
  auto points = session_->takePlotPoints();
  pendingPlot_.insert(pendingPlot_.end(), points.begin(), points.end());
  if (!plotClock_.isValid() || plotClock_.elapsed() >= kPlotMs) {
    plots_->append(pendingPlot_);
    pendingPlot_.clear();
    plotClock_.restart();
  }
  if (auto f = session_->takeFrame()) {
    // A stress scale that only grows: a colour means the same stress all along the insertion.
    for (double v : f->vonMises) stressScale_ = std::max(stressScale_, v);
    ++framesSinceFps_;
    const qint64 ms = fpsClock_.elapsed();
    if (ms >= 1000) {
      fps_ = framesSinceFps_ * 1000.0 / static_cast<double>(ms);
      framesSinceFps_ = 0;
      fpsClock_.restart();
    }
    const auto& s = f->sample;
    readout_->setText(tr("Command %1 · depth <b>%2 mm</b> · tip error <b>%3 mm</b> · %4 frames/s")
                          .arg(s.command)
                          .arg(s.depth * kMm, 0, 'f', 1)
                          .arg(s.tipError * kMm, 0, 'f', 2)
                          .arg(fps_, 0, 'f', 0));
    emit frameReady(*f);
  }
  if (session_->state() == io::GuidanceState::finished) {
    timer_.stop();
    auto rest = session_->takePlotPoints();
    pendingPlot_.insert(pendingPlot_.end(), rest.begin(), rest.end());
    plots_->append(pendingPlot_);
    pendingPlot_.clear();
    const auto r = session_->result();
    const QString status = r && r->ok() ? QString::fromStdString(r->value().status) : QStringLiteral("error");
    refresh();
    emit finished(status, lastRecording_);
    return;
  }
  refresh();
}

double GuidePanel::stressScale() const { return stressScale_; }

void GuidePanel::refresh() {
  const bool running = session_ && session_->state() != io::GuidanceState::finished;
  start_->setEnabled(hasScenario_ && !running);
  pause_->setEnabled(running);
  stop_->setEnabled(running);
  followRobot_->setEnabled(!running);
  realFoam_->setEnabled(!running);
  registerFoam_->setEnabled(hasScenario_ && !running);
  pause_->setText(session_ && session_->state() == io::GuidanceState::paused ? tr("Resume") : tr("Pause"));
  if (!hasScenario_ && !scenarioError_.isEmpty()) {
    status_->setText(tr("Cannot simulate this case: %1").arg(scenarioError_));
  } else if (!hasScenario_) {
    status_->setText(tr("Plan a path first (Plan step)."));
  } else if (!session_) {
    status_->setText(tr("Ready: press Start."));
  } else if (session_->state() == io::GuidanceState::paused) {
    status_->setText(tr("Paused: %1").arg(QString::fromStdString(session_->reason())));
  } else if (running) {
    status_->setText(tr("Inserting…"));
  } else {
    const auto r = session_->result();
    if (r && r->ok()) {
      const auto& rep = r->value();
      const QString why = QString::fromStdString(session_->reason());
      status_->setText(tr("Ended: <b>%1</b>%2 after %3 commands; tip error mean %4 mm, max %5 mm.")
                           .arg(QString::fromStdString(rep.status), why.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(why))
                           .arg(rep.commands)
                           .arg(rep.meanError * kMm, 0, 'f', 2)
                           .arg(rep.maxError * kMm, 0, 'f', 2));
    } else {
      status_->setText(tr("Failed: %1").arg(r ? QString::fromStdString(r->error()) : QString()));
    }
  }
}

}  // namespace needlesteer::ui
