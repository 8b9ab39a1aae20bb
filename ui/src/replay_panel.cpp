#include "needlesteer/ui/replay_panel.hpp"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QProgressBar>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

#include "needlesteer/io/files/scenario_file.hpp"
#include "needlesteer/ui/task_runner.hpp"

namespace needlesteer::ui {

using namespace QtCharts;

namespace {

constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0};
constexpr int kTickMs = 33;  // about 30 frames per second while playing
// The plot reads the recording in spans of this much recording time, so a long session with video
// never holds more than a span's frames in memory.
constexpr double kPlotSpan = 2.0;

QString qs(const std::string& s) { return QString::fromStdString(s); }
QString mm(double metres, int decimals = 2) { return QString::number(metres * 1e3, 'f', decimals); }
// A double as the text engine::applyOverride reads back exactly.
std::string exact(double v) { return QString::number(v, 'g', 17).toStdString(); }

void registerMetaTypes() {
  // By the names the signals are declared with, so queued connections and QSignalSpy can copy them.
  qRegisterMetaType<io::RecordingSnapshot>("needlesteer::io::RecordingSnapshot");
  qRegisterMetaType<std::vector<Eigen::Vector3d>>("std::vector<Eigen::Vector3d>");
  qRegisterMetaType<Eigen::Matrix3Xd>("Eigen::Matrix3Xd");
  qRegisterMetaType<engine::Scenario>("needlesteer::engine::Scenario");
  qRegisterMetaType<engine::ClosedLoopReport>("needlesteer::engine::ClosedLoopReport");
}

QDoubleSpinBox* spinBox(QWidget* parent, double lo, double hi, int decimals, double step, const QString& suffix,
                        const QString& tip) {
  auto* b = new QDoubleSpinBox(parent);
  b->setRange(lo, hi);
  b->setDecimals(decimals);
  b->setSingleStep(step);
  b->setSuffix(suffix);
  b->setToolTip(tip);
  return b;
}

}  // namespace

ReplayPanel::ReplayPanel(QWidget* parent) : QWidget(parent), clock_(std::make_unique<QElapsedTimer>()) {
  registerMetaTypes();
  tasks_ = new TaskRunner(this);
  timer_ = new QTimer(this);
  timer_->setInterval(kTickMs);
  connect(timer_, &QTimer::timeout, this, &ReplayPanel::tick);

  auto* layout = new QVBoxLayout(this);
  open_ = new QPushButton(tr("Open recording…"), this);
  open_->setToolTip(tr("Open a recorded guidance session (*.nsrec)"));
  connect(open_, &QPushButton::clicked, this, &ReplayPanel::chooseRecording);
  layout->addWidget(open_);
  errorLabel_ = new QLabel(this);
  errorLabel_->setWordWrap(true);
  errorLabel_->setStyleSheet(QStringLiteral("color: #c00"));
  errorLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errorLabel_->hide();
  layout->addWidget(errorLabel_);
  summaryLabel_ = new QLabel(tr("No recording open."), this);
  summaryLabel_->setWordWrap(true);
  summaryLabel_->setTextFormat(Qt::RichText);
  layout->addWidget(summaryLabel_);

  // The timeline.
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 0);
  slider_->setToolTip(tr("Recording time (ms); drag to seek"));
  connect(slider_, &QSlider::valueChanged, this, [this](int ms) { seek(ms / 1000.0); });
  layout->addWidget(slider_);
  auto* transport = new QHBoxLayout;
  back_ = new QPushButton(tr("◀ Step"), this);
  back_->setToolTip(tr("Back to the previous time at which something was recorded"));
  connect(back_, &QPushButton::clicked, this, [this] { stepBackward(); });
  play_ = new QPushButton(tr("Play"), this);
  play_->setToolTip(tr("Play or pause the recording (Space)"));
  play_->setShortcut(QKeySequence(Qt::Key_Space));
  connect(play_, &QPushButton::clicked, this, &ReplayPanel::togglePlay);
  forward_ = new QPushButton(tr("Step ▶"), this);
  forward_->setToolTip(tr("On to the next time at which something was recorded"));
  connect(forward_, &QPushButton::clicked, this, [this] { stepForward(); });
  speed_ = new QComboBox(this);
  for (double s : kSpeeds) speed_->addItem(tr("%1×").arg(s), s);
  speed_->setCurrentIndex(2);
  speed_->setToolTip(tr("Playback speed"));
  connect(speed_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    if (timeline_) (void)timeline_->setSpeed(speed());
  });
  timeLabel_ = new QLabel(this);
  timeLabel_->setMinimumWidth(140);
  transport->addWidget(back_);
  transport->addWidget(play_);
  transport->addWidget(forward_);
  transport->addWidget(speed_);
  transport->addWidget(timeLabel_, 1);
  layout->addLayout(transport);
  stateLabel_ = new QLabel(this);
  stateLabel_->setWordWrap(true);
  layout->addWidget(stateLabel_);

  // Tip error against depth of the whole session, with the current time's depth marked.
  errorSeries_ = new QLineSeries;
  resimSeries_ = new QLineSeries;
  resimSeries_->setName(tr("re-simulated"));
  resimSeries_->setPen(QPen(QColor(30, 150, 60), 1.5));
  markerSeries_ = new QLineSeries;
  markerSeries_->setName(tr("now"));
  markerSeries_->setPen(QPen(QColor(200, 0, 0), 1.5, Qt::DashLine));
  auto* chart = new QChart;
  errorSeries_->setName(tr("recorded"));
  chart->addSeries(errorSeries_);
  chart->addSeries(resimSeries_);
  chart->addSeries(markerSeries_);
  chart->setTitle(tr("Tip error against depth"));
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->hide();
  auto* x = new QValueAxis;
  x->setTitleText(tr("depth (mm)"));
  chart->addAxis(x, Qt::AlignBottom);
  auto* y = new QValueAxis;
  y->setTitleText(tr("error (mm)"));
  chart->addAxis(y, Qt::AlignLeft);
  for (QLineSeries* s : {errorSeries_, resimSeries_, markerSeries_}) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
  chart_ = new QChartView(chart, this);
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(260);
  layout->addWidget(chart_, 1);

  auto* exportRow = new QHBoxLayout;
  export_ = new QPushButton(tr("Export CSV…"), this);
  export_->setToolTip(tr("One CSV file per table (lengths in mm, angles in rad, time in s) into a folder"));
  connect(export_, &QPushButton::clicked, this, &ReplayPanel::chooseCsvFolder);
  exportRow->addWidget(export_);
  exportLabel_ = new QLabel(this);
  exportLabel_->setWordWrap(true);
  exportRow->addWidget(exportLabel_, 1);
  layout->addLayout(exportRow);

  // Re-simulation with other controller parameters.
  resimBox_ = new QGroupBox(tr("Re-simulate with other controller parameters"), this);
  auto* resimLayout = new QVBoxLayout(resimBox_);
  auto* form = new QFormLayout;
  tissueE_ = spinBox(resimBox_, 1, 1e7, 1, 50, tr(" Pa"), tr("The controller's tissue Young's modulus E"));
  muN_ = spinBox(resimBox_, 0, 1, 3, 0.01, QString(), tr("The controller's axial resistance μ_n, in [0, 1]"));
  dN_ = spinBox(resimBox_, 0.1, 1000, 2, 0.5, tr(" mm"), tr("The controller's spacing d_n of the sliding constraints"));
  eta_ = spinBox(resimBox_, 0, 1, 3, 0.05, QString(), tr("η of eq. 21, in [0, 1]"));
  maxSpeed_ = spinBox(resimBox_, 0.01, 1000, 2, 1, tr(" mm/s"), tr("The robot's velocity limit"));
  maxCommands_ = new QSpinBox(resimBox_);
  maxCommands_->setRange(1, 1000000);
  maxCommands_->setToolTip(tr("Upper limit on the commands of the re-simulation"));
  form->addRow(tr("Tissue E"), tissueE_);
  form->addRow(tr("μ_n"), muN_);
  form->addRow(tr("d_n"), dN_);
  form->addRow(tr("η"), eta_);
  form->addRow(tr("Max speed"), maxSpeed_);
  form->addRow(tr("Max commands"), maxCommands_);
  resimLayout->addLayout(form);
  auto* resimRow = new QHBoxLayout;
  resimulate_ = new QPushButton(tr("Re-simulate…"), resimBox_);
  resimulate_->setToolTip(tr("Run the recorded scenario again in the background: the controller with these "
                             "parameters, the plant as recorded"));
  connect(resimulate_, &QPushButton::clicked, this, [this] { resimulate(); });
  cancel_ = new QPushButton(tr("Cancel"), resimBox_);
  cancel_->setEnabled(false);
  connect(cancel_, &QPushButton::clicked, this, &ReplayPanel::cancelResimulation);
  progress_ = new QProgressBar(resimBox_);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setTextVisible(false);
  resimRow->addWidget(resimulate_);
  resimRow->addWidget(progress_, 1);
  resimRow->addWidget(cancel_);
  resimLayout->addLayout(resimRow);
  comparisonLabel_ = new QLabel(resimBox_);
  comparisonLabel_->setWordWrap(true);
  comparisonLabel_->setTextFormat(Qt::RichText);
  resimLayout->addWidget(comparisonLabel_);
  layout->addWidget(resimBox_);
  connect(tasks_, &TaskRunner::progressChanged, this,
          [this](double f) { progress_->setValue(static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * 1000))); });
  connect(tasks_, &TaskRunner::finished, this, [this] { updateControls(); });
  connect(tasks_, &TaskRunner::failed, this, [this](const QString& m) { showError(tr("Re-simulation failed: %1").arg(m)); });

  fillResimulationBoxes(engine::paperScenario());
  updateControls();
}

ReplayPanel::~ReplayPanel() {
  timer_->stop();
  delete tasks_;  // cancels a re-simulation and waits for it, before the members it reports to go
  tasks_ = nullptr;
}

QString ReplayPanel::recordingPath() const { return timeline_ ? qs(timeline_->reader().path()) : QString(); }
QString ReplayPanel::summaryText() const { return summaryLabel_->text(); }
QString ReplayPanel::errorText() const { return error_; }
QString ReplayPanel::stateText() const { return stateLabel_->text(); }
QString ReplayPanel::exportText() const { return exportLabel_->text(); }
QString ReplayPanel::comparisonText() const { return comparisonLabel_->text(); }
bool ReplayPanel::playing() const { return timeline_ && timeline_->playing(); }
bool ReplayPanel::atEnd() const { return timeline_ && timeline_->atEnd(); }
double ReplayPanel::speed() const { return speed_->currentData().toDouble(); }

void ReplayPanel::showError(const QString& message) {
  error_ = message;
  errorLabel_->setText(message);
  errorLabel_->show();
  emit errorShown(message);
}

void ReplayPanel::clearError() {
  error_.clear();
  errorLabel_->clear();
  errorLabel_->hide();
}

void ReplayPanel::chooseRecording() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Open recording"), QString(),
                                                    tr("NeedleSteer recordings (*.nsrec);;All files (*)"));
  if (!path.isEmpty()) openRecording(path);
}

bool ReplayPanel::openRecording(const QString& path) {
  // Everything is read into locals first: a file that fails leaves the open recording as it was.
  auto opened = io::ReplayTimeline::open(path.toStdString());
  if (!opened) {
    showError(tr("Cannot open the recording: %1").arg(qs(opened.error())));
    return false;
  }
  auto timeline = std::make_unique<io::ReplayTimeline>(std::move(*opened));
  auto summary = timeline->reader().summary();
  if (!summary) {
    showError(tr("Cannot read the recording: %1").arg(qs(summary.error())));
    return false;
  }
  // The whole session's tip error against depth, span by span.
  std::vector<QPointF> points;
  double inSum = 0;
  int inCount = 0;
  for (double from = -io::RecordingReader::kAll;;) {
    // From the next sample on, so a gap in time (or a wild t in a damaged file) costs one query.
    auto next = timeline->reader().firstTimeFrom(from);
    if (!next) {
      showError(tr("Cannot read the recording: %1").arg(qs(next.error())));
      return false;
    }
    if (!*next) break;
    from = **next;
    const double to = from + kPlotSpan;
    const bool last = !(to <= summary->duration);
    // Only the controller states: the video frames' JPEG and the simulation states are not read here.
    auto span = timeline->reader().samples(from, last ? io::RecordingReader::kAll : to, io::kControllerStates);
    if (!span) {
      showError(tr("Cannot read the recording: %1").arg(qs(span.error())));
      return false;
    }
    for (const io::ControllerStateSample& c : span->controllerStates) {
      points.emplace_back(c.depth * 1e3, c.tipError * 1e3);
      if (c.depth > 0) {
        inSum += c.tipError;
        ++inCount;
      }
    }
    if (last) break;
    from = to;
  }
  auto first = timeline->seek(0.0);
  if (!first) {
    showError(tr("Cannot read the recording: %1").arg(qs(first.error())));
    return false;
  }
  (void)timeline->setSpeed(speed());

  timer_->stop();
  timeline_ = std::move(timeline);
  summary_ = *summary;
  points_ = std::move(points);
  recordedMean_ = inCount > 0 ? std::optional<double>(inSum / inCount) : std::nullopt;
  lastReport_.reset();
  resimPoints_.clear();
  // The scenario the session ran, for the foam's mesh and the re-simulation.
  const std::string& json = timeline_->reader().metadata().scenarioJson;
  auto scenario = io::parseRecordedScenarioJson(json, timeline_->reader().path() + " (session.scenario_json)");
  plantMeshNodes_ = 0;
  if (scenario) {
    scenario_ = *scenario;
    scenarioError_.clear();
    plantMeshNodes_ = engine::sceneDescription(scenario_->plant).mesh.nodeCount();
    fillResimulationBoxes(*scenario_);
  } else {
    scenario_.reset();
    scenarioError_ = qs(scenario.error());
  }
  clearError();

  const QString final = summary_.finalError ? tr("%1 mm").arg(mm(*summary_.finalError)) : tr("none");
  const QString depth = summary_.finalDepth ? tr("%1 mm").arg(mm(*summary_.finalDepth, 1)) : tr("none");
  QStringList lines;
  lines << tr("<b>%1</b>, started %2").arg(QFileInfo(path).fileName().toHtmlEscaped(), qs(summary_.startedUtc));
  lines << tr("Duration <b>%1 s</b>; <b>%2</b> commands, <b>%3</b> frames, %4 controller states, %5 simulation states")
               .arg(summary_.duration, 0, 'f', 3)
               .arg(summary_.commands)
               .arg(summary_.frames)
               .arg(summary_.controllerStates)
               .arg(summary_.simulationStates);
  lines << tr("Final tip error <b>%1</b> at depth %2; status <b>%3</b>; %4 samples dropped")
               .arg(final, depth, qs(summary_.status).toHtmlEscaped())
               .arg(summary_.dropped);
  if (!scenario_) lines << tr("<span style='color:#a60'>No scenario to re-simulate: %1</span>").arg(scenarioError_.toHtmlEscaped());
  summaryLabel_->setText(lines.join(QStringLiteral("<br>")));
  exportLabel_->clear();
  comparisonLabel_->clear();
  progress_->setValue(0);
  loadPlot();
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, static_cast<int>(std::ceil(timeline_->duration() * 1000 - 1e-9)));
  }
  currentTime_ = 0;
  showSnapshot(*first);
  showComparison();
  updateControls();
  emit recordingOpened(path);
  return true;
}

void ReplayPanel::loadPlot() {
  auto fill = [](QLineSeries* series, const std::vector<QPointF>& points) {
    QVector<QPointF> pts(static_cast<int>(points.size()));
    std::copy(points.begin(), points.end(), pts.begin());
    series->replace(pts);
  };
  fill(errorSeries_, points_);
  fill(resimSeries_, resimPoints_);
  chart_->chart()->legend()->setVisible(!resimPoints_.empty());
  double xMax = 0.1, yMax = 0.1;
  for (const auto* pts : {&points_, &resimPoints_}) {
    for (const QPointF& p : *pts) {
      xMax = std::max(xMax, p.x());
      yMax = std::max(yMax, p.y());
    }
  }
  yMax_ = yMax * 1.1;
  for (QAbstractAxis* a : chart_->chart()->axes()) {
    auto* axis = qobject_cast<QValueAxis*>(a);
    if (!axis) continue;
    axis->setRange(0.0, a->orientation() == Qt::Horizontal ? xMax * 1.05 : yMax_);
    axis->applyNiceNumbers();
    if (a->orientation() == Qt::Vertical) yMax_ = axis->max();
  }
  updateMarker();
}

void ReplayPanel::updateMarker() {
  markerSeries_->clear();
  markerDepthMm_ = std::numeric_limits<double>::quiet_NaN();
  if (!snapshot_.controllerState) return;
  markerDepthMm_ = snapshot_.controllerState->depth * 1e3;
  markerSeries_->append(markerDepthMm_, 0.0);
  markerSeries_->append(markerDepthMm_, yMax_);
}

void ReplayPanel::showSnapshot(const io::RecordingSnapshot& snapshot) {
  snapshot_ = snapshot;
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(static_cast<int>(std::lround(currentTime_ * 1000)));
  }
  timeLabel_->setText(tr("%1 s / %2 s").arg(currentTime_, 0, 'f', 3).arg(timeline_ ? timeline_->duration() : 0.0, 0, 'f', 3));
  QString state;
  if (const auto& c = snapshot_.controllerState) {
    state = tr("Command %1: tip error <b>%2 mm</b>, depth <b>%3 mm</b>, %4")
                .arg(c->command)
                .arg(mm(c->tipError), mm(c->depth, 1), QString::fromLatin1(engine::toString(c->status)));
  } else {
    state = tr("No controller state yet.");
  }
  bool simulationOk = false;
  if (const auto& sim = snapshot_.simulationState; sim && scenario_) {
    const auto m = sim->tissueDisplacements.cols();
    if (m == 0 || m == plantMeshNodes_) {
      simulationOk = true;
    } else {
      state += QStringLiteral("<br>") +
               tr("<span style='color:#a60'>The simulation state has %1 tissue nodes, the scenario's plant mesh %2: "
                  "not shown</span>")
                   .arg(m)
                   .arg(plantMeshNodes_);
    }
  }
  stateLabel_->setTextFormat(Qt::RichText);
  stateLabel_->setText(state);
  updateMarker();
  emit snapshotChanged(snapshot_);
  if (simulationOk) {
    const auto& sim = *snapshot_.simulationState;
    std::vector<Eigen::Vector3d> needle(static_cast<std::size_t>(sim.needleNodes.cols()));
    for (Eigen::Index i = 0; i < sim.needleNodes.cols(); ++i) needle[static_cast<std::size_t>(i)] = sim.needleNodes.col(i);
    emit simulationShown(needle, sim.tissueDisplacements, *scenario_);
  }
}

void ReplayPanel::updateControls() {
  const bool has = timeline_ != nullptr;
  for (QWidget* w : {static_cast<QWidget*>(slider_), static_cast<QWidget*>(back_), static_cast<QWidget*>(play_),
                     static_cast<QWidget*>(forward_), static_cast<QWidget*>(export_)})
    w->setEnabled(has);
  play_->setText(playing() ? tr("Pause") : tr("Play"));
  const bool busy = tasks_ && tasks_->busy();
  resimBox_->setEnabled(has);
  resimulate_->setEnabled(has && scenario_.has_value() && !busy);
  resimulate_->setToolTip(scenario_ || !has ? tr("Run the recorded scenario again in the background: the controller "
                                                 "with these parameters, the plant as recorded")
                                            : tr("The recording holds no scenario that can be simulated: %1").arg(scenarioError_));
  cancel_->setEnabled(busy);
}

bool ReplayPanel::setSpeed(double factor) {
  for (int i = 0; i < speed_->count(); ++i) {
    if (speed_->itemData(i).toDouble() == factor) {
      speed_->setCurrentIndex(i);
      return true;
    }
  }
  return false;
}

void ReplayPanel::togglePlay() {
  if (playing()) pause();
  else play();
}

void ReplayPanel::play() {
  if (!timeline_) return;
  const bool restart = timeline_->atEnd();
  timeline_->play();
  if (restart) {
    currentTime_ = 0;
    if (auto snap = timeline_->reader().snapshot(0.0)) showSnapshot(*snap);
  }
  clock_->start();
  timer_->start();
  updateControls();
}

void ReplayPanel::pause() {
  if (timeline_) timeline_->pause();
  timer_->stop();
  updateControls();
}

void ReplayPanel::tick() {
  const double dt = clock_->isValid() ? clock_->restart() / 1000.0 : 0.0;
  advance(dt);
}

bool ReplayPanel::advance(double wallSeconds) {
  if (!timeline_ || !timeline_->playing()) return false;
  auto span = timeline_->advance(wallSeconds);
  if (!span) {
    pause();
    showError(tr("Cannot read the recording: %1").arg(qs(span.error())));
    return false;
  }
  currentTime_ = std::min(timeline_->position(), timeline_->duration());
  auto snap = timeline_->reader().snapshot(currentTime_);
  if (!snap) {
    pause();
    showError(tr("Cannot read the recording: %1").arg(qs(snap.error())));
    return false;
  }
  showSnapshot(*snap);
  if (!timeline_->playing()) pause();  // the end
  return true;
}

bool ReplayPanel::seek(double time) {
  if (!timeline_) return false;
  auto snap = timeline_->seek(time);
  if (!snap) {
    showError(tr("Cannot seek: %1").arg(qs(snap.error())));
    return false;
  }
  currentTime_ = snap->time;
  showSnapshot(*snap);
  return true;
}

bool ReplayPanel::stepForward() {
  if (!timeline_) return false;
  pause();
  auto next = timeline_->reader().firstTimeFrom(timeline_->position());
  if (!next) {
    showError(tr("Cannot step: %1").arg(qs(next.error())));
    return false;
  }
  if (!*next) return false;  // nothing after the current time
  auto delivered = timeline_->step();
  if (!delivered) {
    showError(tr("Cannot step: %1").arg(qs(delivered.error())));
    return false;
  }
  currentTime_ = **next;
  auto snap = timeline_->reader().snapshot(currentTime_);
  if (!snap) {
    showError(tr("Cannot step: %1").arg(qs(snap.error())));
    return false;
  }
  showSnapshot(*snap);
  return true;
}

bool ReplayPanel::stepBackward() {
  if (!timeline_) return false;
  pause();
  auto snap = timeline_->stepBack();
  if (!snap) {
    showError(tr("Cannot step: %1").arg(qs(snap.error())));
    return false;
  }
  currentTime_ = snap->time;
  showSnapshot(*snap);
  return true;
}

void ReplayPanel::chooseCsvFolder() {
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Export the recording as CSV into"));
  if (!folder.isEmpty()) exportCsv(folder);
}

QStringList ReplayPanel::exportCsv(const QString& folder) {
  if (!timeline_) return {};
  auto files = timeline_->reader().exportCsv(folder.toStdString());
  if (!files) {
    showError(tr("CSV export failed: %1").arg(qs(files.error())));
    return {};
  }
  QStringList out, names;
  for (const std::string& f : *files) {
    out << qs(f);
    names << QFileInfo(qs(f)).fileName();
  }
  clearError();
  exportLabel_->setText(tr("%1 CSV files written to %2: %3").arg(out.size()).arg(folder, names.join(QStringLiteral(", "))));
  emit csvExported(out);
  return out;
}

void ReplayPanel::fillResimulationBoxes(const engine::Scenario& s) {
  ResimulationParameters p;
  p.tissueE = s.controller.tissueE;
  p.muN = s.controller.muN;
  p.dN = s.controller.dN;
  p.eta = s.eta;
  p.maxSpeed = s.maxSpeed;
  p.maxCommands = s.maxCommands;
  setResimulationParameters(p);
}

void ReplayPanel::setResimulationParameters(const ResimulationParameters& p) {
  tissueE_->setValue(p.tissueE);
  muN_->setValue(p.muN);
  dN_->setValue(p.dN * 1e3);
  eta_->setValue(p.eta);
  maxSpeed_->setValue(p.maxSpeed * 1e3);
  maxCommands_->setValue(p.maxCommands);
  prefill_ = p;
  // What the boxes show of it, rounded to their decimals: a box left alone gives back the exact value.
  shown_ = {tissueE_->value(), muN_->value(), dN_->value(), eta_->value(), maxSpeed_->value()};
}

ResimulationParameters ReplayPanel::resimulationParameters() const {
  ResimulationParameters p;
  auto pick = [](double box, double shown, double exactValue, double scale) {
    return box == shown ? exactValue : box / scale;
  };
  p.tissueE = pick(tissueE_->value(), shown_[0], prefill_.tissueE, 1.0);
  p.muN = pick(muN_->value(), shown_[1], prefill_.muN, 1.0);
  p.dN = pick(dN_->value(), shown_[2], prefill_.dN, 1e3);
  p.eta = pick(eta_->value(), shown_[3], prefill_.eta, 1.0);
  p.maxSpeed = pick(maxSpeed_->value(), shown_[4], prefill_.maxSpeed, 1e3);
  p.maxCommands = maxCommands_->value();
  return p;
}

bool ReplayPanel::resimulate() { return resimulate(resimulationParameters()); }

bool ReplayPanel::resimulate(const ResimulationParameters& p) {
  if (!scenario_) {
    showError(tr("Cannot re-simulate: %1").arg(scenarioError_.isEmpty() ? tr("no recording open") : scenarioError_));
    return false;
  }
  if (tasks_->busy()) {
    showError(tr("Cannot re-simulate: a re-simulation is already running"));
    return false;
  }
  engine::Scenario s = *scenario_;
  const std::pair<const char*, std::string> overrides[] = {
      {"controller.tissue.E", exact(p.tissueE)}, {"controller.mu_n", exact(p.muN)},
      {"controller.d_n", exact(p.dN)},           {"controller.eta", exact(p.eta)},
      {"controller.max_speed", exact(p.maxSpeed)}, {"max_commands", std::to_string(p.maxCommands)}};
  for (const auto& [key, value] : overrides) {
    if (engine::Status st = engine::applyOverride(s, key, value); !st) {
      showError(tr("Cannot re-simulate: %1").arg(qs(st.error())));
      return false;
    }
  }
  if (engine::Status st = engine::validate(s); !st) {
    showError(tr("Cannot re-simulate: %1").arg(qs(st.error())));
    return false;
  }
  clearError();
  setResimulationParameters(p);  // the boxes show what runs
  comparisonLabel_->setText(tr("Re-simulating…"));
  const bool started = tasks_->start(tr("Re-simulation"), [this, s](const io::ProgressCallback& progress,
                                                                     const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    const double total = std::max(1, s.maxCommands);
    const engine::ClosedLoopObserver observer = [&](const engine::ClosedLoopSample& sample) {
      return progress(std::min(1.0, (sample.command + 1) / total)) && !cancel.load();
    };
    auto result = std::make_shared<engine::Result<engine::ClosedLoopReport>>(
        engine::runClosedLoop(s, engine::JacobianSpace::constraint, observer));
    return [this, result] {
      if (!*result) {
        showError(tr("Re-simulation failed: %1").arg(qs(result->error())));
        comparisonLabel_->clear();
        showComparison();
      } else {
        lastReport_ = **result;
        resimPoints_.clear();
        for (const engine::ClosedLoopSample& smp : lastReport_->samples)
          resimPoints_.emplace_back(smp.depth * 1e3, smp.tipError * 1e3);
        loadPlot();
        showComparison();
        emit resimulated(*lastReport_);
      }
      updateControls();
    };
  });
  updateControls();
  return started;
}

void ReplayPanel::cancelResimulation() { tasks_->cancel(); }

void ReplayPanel::showComparison() {
  if (!timeline_) return;
  auto cell = [](const std::optional<double>& metres) { return metres ? QString::number(*metres * 1e3, 'f', 3) : QStringLiteral("—"); };
  std::optional<double> simFinal, simMean;
  QString simCommands = QStringLiteral("—"), simStatus = QStringLiteral("—");
  if (lastReport_) {
    if (!lastReport_->samples.empty()) simFinal = lastReport_->samples.back().tipError;
    simMean = lastReport_->meanError;
    simCommands = QString::number(lastReport_->commands);
    simStatus = qs(lastReport_->status).toHtmlEscaped();
  }
  const QString row = QStringLiteral("<tr><td>%1</td><td align='right'>%2</td><td align='right'>%3</td></tr>");
  QString html = QStringLiteral("<table cellspacing='0' cellpadding='2'><tr><th></th><th>%1</th><th>%2</th></tr>")
                     .arg(tr("recorded"), tr("re-simulated"));
  html += row.arg(tr("final tip error (mm)"), cell(summary_.finalError), cell(simFinal));
  html += row.arg(tr("mean tip error, needle in (mm)"), cell(recordedMean_), cell(simMean));
  html += row.arg(tr("commands"), QString::number(summary_.controllerStates), simCommands);
  html += row.arg(tr("status"), qs(summary_.status).toHtmlEscaped(), simStatus);
  html += QStringLiteral("</table>");
  comparisonLabel_->setText(html);
}

}  // namespace needlesteer::ui
