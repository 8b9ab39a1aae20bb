#include "needlesteer/ui/robot_panel.hpp"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTime>
#include <QTimer>
#include <QVBoxLayout>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "needlesteer/io/hand_eye_calibration.hpp"
#include "needlesteer/io/robot_igtl_link.hpp"
#include "needlesteer/io/robot_simulated_link.hpp"
#include "needlesteer/io/tracker_receiver.hpp"

namespace needlesteer::ui {

namespace {

using io::RobotAction;
using io::RobotState;

// Background of the state label: the colours an operator reads at a glance (fault red, moving green,
// paused amber, idle greys and blues).
QString stateColour(RobotState s) {
  switch (s) {
    case RobotState::disconnected: return QStringLiteral("#757575");
    case RobotState::connected: return QStringLiteral("#1e6fb8");
    case RobotState::ready: return QStringLiteral("#00796b");
    case RobotState::inserting: return QStringLiteral("#2e7d32");
    case RobotState::paused: return QStringLiteral("#e69500");
    case RobotState::stopped: return QStringLiteral("#37474f");
    case RobotState::fault: return QStringLiteral("#c62828");
  }
  return QStringLiteral("#757575");
}

const QString kRed = QStringLiteral("#c62828");
const QString kAmber = QStringLiteral("#b26a00");
const QString kGrey = QStringLiteral("#616161");

// The order of the buttons in their grid (three per row): the normal sequence, then the way out.
constexpr std::array<RobotAction, io::kRobotActionCount> kButtonOrder{
    RobotAction::connect, RobotAction::initialize, RobotAction::start,      RobotAction::pause,        RobotAction::resume,
    RobotAction::stop,    RobotAction::reset,      RobotAction::disconnect, RobotAction::emergencyStop};

QDoubleSpinBox* mmSpin(QWidget* parent, double value) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(-2000, 2000);
  s->setDecimals(1);
  s->setSuffix(QStringLiteral(" mm"));
  s->setValue(value);
  return s;
}

}  // namespace

QString RobotPanel::stateText(RobotState s) {
  switch (s) {
    case RobotState::disconnected: return tr("Disconnected");
    case RobotState::connected: return tr("Connected");
    case RobotState::ready: return tr("Ready");
    case RobotState::inserting: return tr("Inserting");
    case RobotState::paused: return tr("Paused");
    case RobotState::stopped: return tr("Stopped");
    case RobotState::fault: return tr("FAULT");
  }
  return {};
}

QString RobotPanel::actionText(RobotAction a) {
  switch (a) {
    case RobotAction::connect: return tr("Connect");
    case RobotAction::disconnect: return tr("Disconnect");
    case RobotAction::initialize: return tr("Initialize");
    case RobotAction::start: return tr("Start insertion");
    case RobotAction::pause: return tr("Pause");
    case RobotAction::resume: return tr("Resume");
    case RobotAction::stop: return tr("Stop");
    case RobotAction::emergencyStop: return tr("EMERGENCY STOP");
    case RobotAction::reset: return tr("Reset fault");
  }
  return {};
}

RobotPanel::RobotPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);

  // Connection settings.
  settings_ = new QGroupBox(tr("Robot connection (OpenIGTLink)"), this);
  auto* form = new QFormLayout(settings_);
  host_ = new QLineEdit(settings_);
  host_->setToolTip(tr("Host name or IP address of the robot's OpenIGTLink server"));
  form->addRow(tr("Host"), host_);
  port_ = new QSpinBox(settings_);
  port_->setRange(1, 65535);
  port_->setToolTip(tr("TCP port of the robot's OpenIGTLink server (usually 18944)"));
  form->addRow(tr("Port"), port_);
  targetDevice_ = new QLineEdit(settings_);
  targetDevice_->setToolTip(tr("Device name of the target poses sent to the robot (TRANSFORM, 1 to 20 characters)"));
  form->addRow(tr("Target device"), targetDevice_);
  poseDevice_ = new QLineEdit(settings_);
  poseDevice_->setToolTip(tr("Device name of the robot's current pose (TRANSFORM, 1 to 20 characters)"));
  form->addRow(tr("Pose device"), poseDevice_);
  statusDevice_ = new QLineEdit(settings_);
  statusDevice_->setToolTip(tr("Device name of the robot's STATUS messages (1 to 20 characters)"));
  form->addRow(tr("Status device"), statusDevice_);
  speed_ = new QDoubleSpinBox(settings_);
  speed_->setRange(0.1, 200);
  speed_->setDecimals(1);
  speed_->setSuffix(tr(" mm/s"));
  speed_->setToolTip(tr("No target is sent that would move the robot faster than this"));
  form->addRow(tr("Speed limit"), speed_);
  // Two rows (minimum, maximum) of three axes: the box's corners as a user reads them.
  for (int corner = 0; corner < 2; ++corner) {
    auto* row = new QHBoxLayout;
    row->setContentsMargins(0, 0, 0, 0);
    for (int a = 0; a < 3; ++a) {
      auto* spin = mmSpin(settings_, corner == 0 ? -250 : 250);
      spin->setPrefix(QStringLiteral("xyz").mid(a, 1) + QLatin1Char(' '));
      (corner == 0 ? workspaceMin_ : workspaceMax_)[static_cast<std::size_t>(a)] = spin;
      row->addWidget(spin, 1);
    }
    auto* rowWidget = new QWidget(settings_);
    rowWidget->setLayout(row);
    rowWidget->setToolTip(tr("The box in the robot's frame that every target must lie in; a target outside it is refused"));
    form->addRow(corner == 0 ? tr("Workspace min") : tr("Workspace max"), rowWidget);
  }
  watchdog_ = new QSpinBox(settings_);
  watchdog_->setRange(10, 5000);
  watchdog_->setSuffix(tr(" ms"));
  watchdog_->setToolTip(tr("A robot that may move and sends no pose for this long is stopped and the link faults"));
  form->addRow(tr("Watchdog"), watchdog_);
  settingsMessage_ = new QLabel(settings_);
  settingsMessage_->setWordWrap(true);
  settingsMessage_->setStyleSheet(QStringLiteral("color: %1").arg(kRed));
  form->addRow(settingsMessage_);
  layout->addWidget(settings_);
  simulated_ = new QPushButton(tr("Use the simulated robot"), this);
  simulated_->setObjectName(QStringLiteral("useSimulatedRobot"));
  simulated_->setToolTip(tr("No robot here: the bundled simulated robot (OpenIGTLink on 127.0.0.1), coupled to a "
                            "simulation of the paper's foam, at the needle's start pose"));
  connect(simulated_, &QPushButton::clicked, this, &RobotPanel::useSimulatedRobot);
  layout->addWidget(simulated_);

  // Commands.
  auto* commands = new QGroupBox(tr("Robot"), this);
  auto* grid = new QGridLayout(commands);
  for (std::size_t i = 0; i < kButtonOrder.size(); ++i) {
    const RobotAction a = kButtonOrder[i];
    auto* b = new QPushButton(actionText(a), commands);
    b->setObjectName(QStringLiteral("robot_") + QString::fromUtf8(io::robotActionName(a).data(),
                                                                  static_cast<int>(io::robotActionName(a).size())));
    buttons_[static_cast<std::size_t>(a)] = b;
    if (a == RobotAction::emergencyStop) {
      b->setStyleSheet(QStringLiteral("QPushButton { background: %1; color: white; font-weight: bold; padding: 6px; }"
                                      "QPushButton:disabled { background: #e0a0a0; color: #f5f5f5; }")
                           .arg(kRed));
      b->setToolTip(tr("Stop the robot at once (CMD EMERGENCY), in every connected state"));
      grid->addWidget(b, static_cast<int>(i / 3) + 1, 0, 1, 3);
      connect(b, &QPushButton::clicked, this, &RobotPanel::emergencyStop);
    } else {
      grid->addWidget(b, static_cast<int>(i / 3), static_cast<int>(i % 3));
      connect(b, &QPushButton::clicked, this, [this, a] { requestAction(a); });
    }
  }
  stateLabel_ = new QLabel(commands);
  stateLabel_->setAlignment(Qt::AlignCenter);
  grid->addWidget(stateLabel_, 4, 0, 1, 3);
  poseLabel_ = new QLabel(commands);
  poseLabel_->setWordWrap(true);
  grid->addWidget(poseLabel_, 5, 0, 1, 3);
  statusLabel_ = new QLabel(commands);
  statusLabel_->setWordWrap(true);
  grid->addWidget(statusLabel_, 6, 0, 1, 3);
  targetsLabel_ = new QLabel(commands);
  grid->addWidget(targetsLabel_, 7, 0, 1, 3);
  layout->addWidget(commands);

  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(kLogLines);
  log_->setToolTip(tr("Robot events, newest last (the last %1 lines)").arg(kLogLines));
  log_->setMinimumHeight(120);
  layout->addWidget(log_, 1);

  // Tracker and hand–eye calibration.
  auto* tracker = new QGroupBox(tr("Tracker"), this);
  auto* tv = new QVBoxLayout(tracker);
  auto* trackerRow = new QHBoxLayout();
  trackerPort_ = new QSpinBox(tracker);
  trackerPort_->setRange(1, 65535);
  trackerPort_->setValue(18944);
  trackerPort_->setPrefix(tr("port "));
  trackerPort_->setToolTip(tr("The tracker's OpenIGTLink server, on the robot's host (POINT, TRANSFORM or TDATA)"));
  trackerConnect_ = new QPushButton(tr("Connect tracker"), tracker);
  trackerConnect_->setObjectName(QStringLiteral("connectTracker"));
  trackerConnect_->setToolTip(tr("Stale tracking data pauses the insertion while it lasts"));
  connect(trackerConnect_, &QPushButton::clicked, this, [this] { connectTracker(static_cast<std::uint16_t>(trackerPort_->value())); });
  trackerRow->addWidget(trackerPort_);
  trackerRow->addWidget(trackerConnect_, 1);
  tv->addLayout(trackerRow);
  trackerLabel_ = new QLabel(tracker);
  trackerLabel_->setWordWrap(true);
  tv->addWidget(trackerLabel_);
  // Hand–eye calibration: the holder's markers, known in the end-effector frame, seen by the tracker at
  // one or more robot poses.
  auto* holderRow = new QHBoxLayout();
  holderMarkers_ = new QLineEdit(tracker);
  holderMarkers_->setObjectName(QStringLiteral("holderMarkers"));
  holderMarkers_->setPlaceholderText(tr("holder markers: x,y,z; x,y,z; … (mm, end-effector frame)"));
  holderMarkers_->setToolTip(tr("The needle holder's markers in the end-effector frame (mm), in the order the "
                                "tracker names them HolderMarker1, HolderMarker2, …"));
  holderRow->addWidget(holderMarkers_, 1);
  tv->addLayout(holderRow);
  auto* calibrationRow = new QHBoxLayout();
  addPose_ = new QPushButton(tr("Add pose"), tracker);
  addPose_->setToolTip(tr("Record the robot's pose and the holder markers the tracker sees now"));
  computeHandEye_ = new QPushButton(tr("Calibrate"), tracker);
  computeHandEye_->setToolTip(tr("Robot to tracker transform by Umeyama's method, with each marker's residual"));
  connect(addPose_, &QPushButton::clicked, this, [this] { addCalibrationPose(); });
  connect(computeHandEye_, &QPushButton::clicked, this, [this] { calibrateHandEye(); });
  calibrationRow->addWidget(addPose_);
  calibrationRow->addWidget(computeHandEye_);
  tv->addLayout(calibrationRow);
  handEyeLabel_ = new QLabel(tracker);
  handEyeLabel_->setWordWrap(true);
  tv->addWidget(handEyeLabel_);
  handEyeTable_ = new QTableWidget(0, 2, tracker);
  handEyeTable_->setHorizontalHeaderLabels({tr("Marker"), tr("Residual (mm)")});
  handEyeTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  handEyeTable_->verticalHeader()->hide();
  handEyeTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  handEyeTable_->setMaximumHeight(140);
  tv->addWidget(handEyeTable_);
  layout->addWidget(tracker);

  for (QLineEdit* e : {host_, targetDevice_, poseDevice_, statusDevice_})
    connect(e, &QLineEdit::textChanged, this, &RobotPanel::updateSettings);
  for (QSpinBox* s : {port_, watchdog_}) connect(s, qOverload<int>(&QSpinBox::valueChanged), this, &RobotPanel::updateSettings);
  connect(speed_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &RobotPanel::updateSettings);
  for (int a = 0; a < 3; ++a) {
    for (QDoubleSpinBox* s : {workspaceMin_[static_cast<std::size_t>(a)], workspaceMax_[static_cast<std::size_t>(a)]})
      connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &RobotPanel::updateSettings);
  }

  setConfig(io::RobotLinkConfig{});
  showTrackerHealth(io::TrackerHealth{});
  trackerLabel_->setText(tr("Tracker: none"));
  clearHandEye();
  poseLabel_->setText(tr("Pose: none received"));
  statusLabel_->setText(tr("Last STATUS: none received"));
  targetsLabel_->setText(tr("Targets sent: 0 (clamped to the speed limit: 0)"));
  state_ = RobotState::fault;  // so that setState() below paints the initial state
  setState(RobotState::disconnected);

  timer_ = new QTimer(this);
  timer_->setInterval(kPollIntervalMs);
  connect(timer_, &QTimer::timeout, this, &RobotPanel::poll);
  timer_->start();
}

RobotPanel::~RobotPanel() {
  timer_->stop();
  link_.reset();  // before the widgets: its destructor stops a robot that may move
}

bool RobotPanel::setLink(std::unique_ptr<io::RobotLink> link) {
  if (linkLocked_) {
    log(tr("The robot link cannot be replaced during an insertion"), kRed);
    return false;
  }
  link_ = std::move(link);
  connecting_ = false;
  injected_ = link_ != nullptr;
  targetsSent_ = targetsClamped_ = 0;
  pose_.reset();
  lastStatus_.clear();
  setState(link_ ? link_->state() : RobotState::disconnected);
  updateSettings();
  return true;
}

void RobotPanel::setLinkLocked(bool locked) {
  linkLocked_ = locked;
  updateSettings();
}

bool RobotPanel::useSimulatedRobot() {
  if (link_ && link_->state() != RobotState::disconnected) {
    log(tr("The simulated robot can replace a disconnected link only (the robot is %1)").arg(stateText(link_->state()).toLower()), kRed);
    return false;
  }
  const auto c = config();
  if (!c) {
    log(tr("Simulated robot refused: %1").arg(QString::fromStdString(c.error())), kRed);
    return false;
  }
  io::RobotSimOptions sim;
  sim.plant = engine::paperScenario().plant;  // its frame is the plant's; it starts at the needle base
  // Four markers on its needle holder, seen by its tracker (for the hand–eye calibration).
  if (holderMarkers_->text().trimmed().isEmpty()) holderMarkers_->setText(QStringLiteral("30,0,0; 0,30,0; 0,0,30; -20,-20,10"));
  if (const auto markers = holderMarkers()) sim.holderMarkers = *markers;
  sim.maxSpeed = c->limits.maxSpeed;
  auto link = io::SimulatedRobotLink::create(sim, *c);
  if (!link) {
    log(tr("Cannot start the simulated robot: %1").arg(QString::fromStdString(link.error())), kRed);
    return false;
  }
  if (!setLink(std::move(link).value())) return false;
  log(tr("Simulated robot on 127.0.0.1: connect, initialise and start it as a real one"));
  return true;
}

engine::Status RobotPanel::sendTarget(const engine::Pose& target) {
  if (!link_) return engine::makeError(tr("No robot link: connect to a robot first").toStdString());
  return link_->sendTarget(target);
}

engine::Result<io::RobotLinkConfig> RobotPanel::config() const {
  io::RobotLinkConfig c = base_;
  const QString host = host_->text().trimmed();
  if (host.isEmpty()) return engine::makeError(tr("Host: enter the robot's host name or IP address (e.g. 127.0.0.1)").toStdString());
  if (host.contains(QLatin1Char(' ')))
    return engine::makeError(tr("Host: '%1' is not a host name or IP address (it contains a space)").arg(host).toStdString());
  c.host = host.toStdString();
  c.port = static_cast<std::uint16_t>(port_->value());
  const std::array<std::pair<QLineEdit*, QString>, 3> devices{{{targetDevice_, tr("Target device")},
                                                               {poseDevice_, tr("Pose device")},
                                                               {statusDevice_, tr("Status device")}}};
  for (const auto& [edit, field] : devices) {
    const QString name = edit->text();
    if (name.isEmpty()) return engine::makeError(tr("%1: enter a device name (1 to 20 characters)").arg(field).toStdString());
    if (name.size() > 20)
      return engine::makeError(tr("%1: '%2' has %3 characters; OpenIGTLink device names have at most 20")
                                   .arg(field, name)
                                   .arg(name.size())
                                   .toStdString());
    for (QChar ch : name) {
      if (ch.unicode() < 0x21 || ch.unicode() > 0x7e)
        return engine::makeError(
            tr("%1: '%2' may contain only printable ASCII characters without spaces").arg(field, name).toStdString());
    }
  }
  c.targetDevice = targetDevice_->text().toStdString();
  c.poseDevice = poseDevice_->text().toStdString();
  c.statusDevice = statusDevice_->text().toStdString();
  c.limits.maxSpeed = speed_->value() * 1e-3;
  for (int a = 0; a < 3; ++a) {
    const double lo = workspaceMin_[static_cast<std::size_t>(a)]->value(), hi = workspaceMax_[static_cast<std::size_t>(a)]->value();
    if (!(lo < hi))
      return engine::makeError(tr("Workspace: the %1 minimum (%2 mm) must be less than its maximum (%3 mm)")
                                   .arg(QStringLiteral("xyz").mid(a, 1))
                                   .arg(lo, 0, 'f', 1)
                                   .arg(hi, 0, 'f', 1)
                                   .toStdString());
    c.limits.workspaceMin[a] = lo * 1e-3;
    c.limits.workspaceMax[a] = hi * 1e-3;
  }
  c.watchdogTimeout = watchdog_->value() * 1e-3;
  if (auto s = io::validate(c); !s) return engine::makeError(s.error());
  return c;
}

void RobotPanel::setConfig(const io::RobotLinkConfig& c) {
  base_ = c;
  const QSignalBlocker b1(host_), b2(port_), b3(targetDevice_), b4(poseDevice_), b5(statusDevice_), b6(speed_), b7(watchdog_);
  host_->setText(QString::fromStdString(c.host));
  port_->setValue(c.port);
  targetDevice_->setText(QString::fromStdString(c.targetDevice));
  poseDevice_->setText(QString::fromStdString(c.poseDevice));
  statusDevice_->setText(QString::fromStdString(c.statusDevice));
  speed_->setValue(c.limits.maxSpeed * 1e3);
  for (int a = 0; a < 3; ++a) {
    const QSignalBlocker l(workspaceMin_[static_cast<std::size_t>(a)]), h(workspaceMax_[static_cast<std::size_t>(a)]);
    workspaceMin_[static_cast<std::size_t>(a)]->setValue(c.limits.workspaceMin[a] * 1e3);
    workspaceMax_[static_cast<std::size_t>(a)]->setValue(c.limits.workspaceMax[a] * 1e3);
  }
  watchdog_->setValue(static_cast<int>(std::lround(c.watchdogTimeout * 1e3)));
  updateSettings();
}

void RobotPanel::updateSettings() {
  settings_->setEnabled(!injected_ && state_ == RobotState::disconnected && !linkLocked_);
  if (simulated_) simulated_->setEnabled(!linkLocked_ && state_ == RobotState::disconnected);
  if (injected_) {
    settings_->setToolTip(tr("The application set the robot link: these settings do not apply to it"));
    settingsMessage_->clear();
  } else {
    settings_->setToolTip(state_ == RobotState::disconnected ? QString() : tr("Disconnect to change the settings"));
    const auto c = config();
    settingsMessage_->setText(c ? QString() : QString::fromStdString(c.error()));
  }
  updateButtons();
}

void RobotPanel::updateButtons() {
  const QString settingsError = settingsMessage_->text();
  for (int i = 0; i < io::kRobotActionCount; ++i) {
    const auto a = static_cast<RobotAction>(i);
    QPushButton* b = buttons_[static_cast<std::size_t>(i)];
    bool on = io::actionAllowed(state_, a);
    QString tip;
    if (!on) {
      tip = tr("Not available while the robot is %1").arg(stateText(state_).toLower());
    } else if (a == RobotAction::connect && connecting_) {
      on = false;
      tip = tr("Connecting …");
    } else if (a == RobotAction::connect && !injected_ && !settingsError.isEmpty()) {
      on = false;
      tip = settingsError;
    }
    b->setEnabled(on);
    if (a != RobotAction::emergencyStop) b->setToolTip(tip);
  }
}

void RobotPanel::setState(RobotState s) {
  if (s == state_) return;
  state_ = s;
  stateLabel_->setText(tr("Robot: %1").arg(stateText(s)));
  stateLabel_->setStyleSheet(
      QStringLiteral("QLabel { background: %1; color: white; font-weight: bold; font-size: 14pt; padding: 4px; border-radius: 3px; }")
          .arg(stateColour(s)));
  updateSettings();
  emit stateChanged(s);
}

void RobotPanel::log(const QString& text, const QString& colour) {
  const QString line = QTime::currentTime().toString(QStringLiteral("HH:mm:ss.zzz ")) + text.toHtmlEscaped();
  log_->appendHtml(colour.isEmpty() ? line : QStringLiteral("<span style=\"color:%1\">%2</span>").arg(colour, line));
}

void RobotPanel::connectRobot() {
  if (connecting_) return;  // a second click would rebuild the link under the attempt in flight
  if (!link_ || !injected_) {
    if (link_ && link_->state() != RobotState::disconnected) {
      log(tr("Connect refused: the robot is %1").arg(stateText(link_->state()).toLower()), kRed);
      return;
    }
    const auto c = config();
    if (!c) {
      log(tr("Connect refused: %1").arg(QString::fromStdString(c.error())), kRed);
      return;
    }
    if (linkLocked_) {
      log(tr("Connect refused: an insertion is using the robot link"), kRed);
      return;
    }
    // A new link for the settings as they are now (the old one is disconnected: nothing to stop).
    link_.reset();
    auto link = io::IgtlRobotLink::create(*c);
    if (!link) {
      log(tr("Cannot create the robot link: %1").arg(QString::fromStdString(link.error())), kRed);
      return;
    }
    link_ = std::move(link).value();
    targetsSent_ = targetsClamped_ = 0;
    lastStatus_.clear();
    log(tr("Connecting to %1:%2 …").arg(QString::fromStdString(c->host)).arg(c->port));
  }
  if (auto s = link_->request(RobotAction::connect); !s) {
    log(tr("Connect refused: %1").arg(QString::fromStdString(s.error())), kRed);
    return;
  }
  connecting_ = true;
  updateButtons();
}

void RobotPanel::requestAction(RobotAction a) {
  if (a == RobotAction::connect) {
    connectRobot();
    return;
  }
  if (a == RobotAction::emergencyStop) {
    emergencyStop();
    return;
  }
  if (!link_) {
    log(tr("%1: no robot link").arg(actionText(a)), kRed);
    return;
  }
  if (auto s = link_->request(a); !s) {
    log(tr("%1 refused: %2").arg(actionText(a), QString::fromStdString(s.error())), kRed);
  } else {
    log(tr("%1 requested").arg(actionText(a)), kGrey);
  }
}

void RobotPanel::emergencyStop() {
  if (!link_) {
    log(tr("Emergency stop: no robot link, nothing to stop"), kAmber);
    return;
  }
  // The link's own state, not the panel's: it may have moved on since the last poll.
  const RobotState s = link_->state();
  if (io::actionAllowed(s, RobotAction::emergencyStop)) {
    if (auto st = link_->request(RobotAction::emergencyStop); !st) {
      log(tr("EMERGENCY STOP refused: %1").arg(QString::fromStdString(st.error())), kRed);
    } else {
      log(tr("EMERGENCY STOP requested"), kRed);
    }
  } else if (io::robotMayMove(s)) {
    // Not in the table, but the robot may be moving: ask anyway (and STOP too), and say what came back.
    const auto st = link_->request(RobotAction::emergencyStop);
    log(tr("EMERGENCY STOP while %1: %2")
            .arg(stateText(s).toLower(), st ? tr("requested") : tr("refused: %1").arg(QString::fromStdString(st.error()))),
        kRed);
    if (!st) {
      const auto stop = link_->request(RobotAction::stop);
      log(stop ? tr("Stop requested instead") : tr("Stop refused too: %1").arg(QString::fromStdString(stop.error())), kRed);
    }
  } else {
    log(tr("Emergency stop: the robot is %1, nothing to stop").arg(stateText(s).toLower()), kAmber);
  }
}

void RobotPanel::showPose(const engine::Pose& p) {
  const Eigen::AngleAxisd aa(p.orientation.normalized());
  const engine::Vec3 mm = p.position * 1e3;
  const double deg = aa.angle() * 180.0 / std::numbers::pi;
  QString rotation = deg < 1e-3 ? tr("no rotation")
                                : tr("rotated %1° about (%2, %3, %4)")
                                      .arg(deg, 0, 'f', 2)
                                      .arg(aa.axis().x(), 0, 'f', 3)
                                      .arg(aa.axis().y(), 0, 'f', 3)
                                      .arg(aa.axis().z(), 0, 'f', 3);
  poseLabel_->setText(
      tr("Pose: x %1, y %2, z %3 mm; %4").arg(mm.x(), 0, 'f', 2).arg(mm.y(), 0, 'f', 2).arg(mm.z(), 0, 'f', 2).arg(rotation));
}

void RobotPanel::handle(const io::RobotEvent& e) {
  switch (e.kind) {
    case io::RobotEventKind::stateChanged: {
      connecting_ = false;
      const QString why = QString::fromStdString(e.text);
      if (e.state == RobotState::fault) {
        const QString latency = e.detectionLatency > 0 && std::isfinite(e.detectionLatency)
                                    ? tr(" (detected %1 ms after the last pose)").arg(e.detectionLatency * 1e3, 0, 'f', 1)
                                    : QString();
        log(tr("FAULT: %1%2").arg(why, latency), kRed);
      } else {
        log(tr("Robot %1%2").arg(stateText(e.state).toLower(), why.isEmpty() ? QString() : QStringLiteral(": ") + why));
      }
      setState(e.state);
      if (e.state == RobotState::fault) {
        // The link forgets its pose when the connection goes: what is shown is history now.
        if (pose_) poseLabel_->setText(poseLabel_->text() + tr(" (last received before the fault)"));
        emit faulted(why);
      }
      if (e.state == RobotState::disconnected) {
        pose_.reset();
        poseLabel_->setText(tr("Pose: none received"));
      }
      break;
    }
    case io::RobotEventKind::pose:
      pose_ = e.pose;
      break;
    case io::RobotEventKind::status: {
      const QString name = QString::fromStdString(e.status.errorName);
      const QString text = tr("Last STATUS: %1 (code %2%3)")
                               .arg(name.isEmpty() ? tr("no name") : name)
                               .arg(e.status.code)
                               .arg(e.status.text.empty() ? QString() : QStringLiteral(", ") + QString::fromStdString(e.status.text));
      statusLabel_->setText(text);
      if (text != lastStatus_) log(text, e.status.code == 1 ? kGrey : kRed);
      lastStatus_ = text;
      break;
    }
    case io::RobotEventKind::acknowledged:
      log(tr("Acknowledged: %1").arg(QString::fromStdString(e.text)), kGrey);
      break;
    case io::RobotEventKind::targetSent:
      ++targetsSent_;
      if (e.clamped) ++targetsClamped_;
      break;
    case io::RobotEventKind::rejected:
      log(tr("Message rejected: %1").arg(QString::fromStdString(e.text)), kAmber);
      break;
    case io::RobotEventKind::error:
      log(QString::fromStdString(e.text), kRed);
      if (connecting_ && state_ == RobotState::disconnected) {  // the connection failed: Connect may be tried again
        connecting_ = false;
        updateButtons();
      }
      break;
  }
}

void RobotPanel::poll() {
  if (tracker_) showTrackerHealth(tracker_->health());
  if (!link_) return;
  const auto sentBefore = targetsSent_;
  bool gotPose = false;
  for (const io::RobotEvent& e : link_->pollEvents()) {
    handle(e);
    gotPose = gotPose || e.kind == io::RobotEventKind::pose;
  }
  if (gotPose && pose_) {
    showPose(*pose_);
    emit poseChanged(*pose_);
  }
  if (targetsSent_ != sentBefore)
    targetsLabel_->setText(tr("Targets sent: %1 (clamped to the speed limit: %2)").arg(targetsSent_).arg(targetsClamped_));
}

bool RobotPanel::connectTracker(std::uint16_t port) {
  io::TrackerConfig c;
  c.host = host_->text().trimmed().toStdString();
  c.port = port;
  auto t = io::TrackerReceiver::start(c);
  if (!t) {
    log(tr("Cannot start the tracker link: %1").arg(QString::fromStdString(t.error())), kRed);
    return false;
  }
  ownedTracker_ = std::shared_ptr<const io::TrackerReceiver>(std::move(t).value());
  tracker_ = ownedTracker_.get();
  log(tr("Tracker: connecting to %1:%2").arg(QString::fromStdString(c.host)).arg(port));
  trackerConnect_->setText(tr("Reconnect tracker"));
  return true;
}

std::shared_ptr<const io::TrackerReceiver> RobotPanel::trackerReceiver() const { return ownedTracker_; }

void RobotPanel::setTracker(const io::TrackerReceiver* tracker) {
  if (tracker != ownedTracker_.get()) ownedTracker_.reset();
  tracker_ = tracker;
  if (!tracker_) trackerLabel_->setText(tr("Tracker: none"));
}

void RobotPanel::showTrackerHealth(const io::TrackerHealth& h) {
  const QString age = std::isfinite(h.age) && h.messages > 0 ? tr("newest %1 ms old").arg(h.age * 1e3, 0, 'f', 0) : tr("no data yet");
  QString text = tr("Tracker: %1; %2, %3; %4 messages, %5 rejected")
                     .arg(h.connected ? tr("connected") : tr("not connected"))
                     .arg(h.stale ? tr("STALE") : tr("fresh"), age)
                     .arg(h.messages)
                     .arg(h.rejected);
  if (!h.lastError.empty()) text += tr("; last error: %1").arg(QString::fromStdString(h.lastError));
  trackerLabel_->setText(text);
  trackerLabel_->setStyleSheet(h.connected && !h.stale ? QString() : QStringLiteral("color: %1").arg(kAmber));
}

void RobotPanel::showHandEye(const io::HandEyeResult& r, const QStringList& names) {
  const int n = static_cast<int>(r.residuals.size());
  handEyeTable_->setRowCount(n);
  for (int i = 0; i < n; ++i) {
    const QString name = i < names.size() ? names[i] : tr("Marker %1").arg(i + 1);
    auto* nameItem = new QTableWidgetItem(name);
    auto* value = new QTableWidgetItem(QString::number(r.residuals[static_cast<std::size_t>(i)] * 1e3, 'f', 3));
    value->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    if (i == r.worst) {
      QFont f = value->font();
      f.setBold(true);
      for (QTableWidgetItem* it : {nameItem, value}) {
        it->setFont(f);
        it->setForeground(QColor(kRed));
      }
    }
    handEyeTable_->setItem(i, 0, nameItem);
    handEyeTable_->setItem(i, 1, value);
  }
  handEyeLabel_->setText(n == 0 ? tr("Hand–eye calibration: none")
                                : tr("Hand–eye calibration: RMS %1 mm, largest %2 mm (%3)")
                                      .arg(r.rms * 1e3, 0, 'f', 3)
                                      .arg(r.max * 1e3, 0, 'f', 3)
                                      .arg(r.worst >= 0 && r.worst < n ? handEyeTable_->item(r.worst, 0)->text() : QString()));
}

void RobotPanel::clearHandEye() {
  calibrationRobot_.clear();
  calibrationTracker_.clear();
  calibrationNames_.clear();
  handEye_.reset();
  showHandEye(io::HandEyeResult{});
}

engine::Result<std::vector<engine::Vec3>> RobotPanel::holderMarkers() const {
  std::vector<engine::Vec3> out;
  const QStringList points = holderMarkers_->text().split(QLatin1Char(';'), Qt::SkipEmptyParts);
  for (const QString& p : points) {
    const QStringList xyz = p.split(QLatin1Char(','));
    bool ok[3] = {false, false, false};
    if (xyz.size() == 3) {
      const engine::Vec3 v(xyz[0].trimmed().toDouble(&ok[0]), xyz[1].trimmed().toDouble(&ok[1]), xyz[2].trimmed().toDouble(&ok[2]));
      if (ok[0] && ok[1] && ok[2] && v.allFinite()) {
        out.push_back(v * 1e-3);
        continue;
      }
    }
    return engine::makeError(tr("Holder markers: '%1' is not x,y,z in mm").arg(p.trimmed()).toStdString());
  }
  if (out.size() < 3) return engine::makeError(tr("Holder markers: give at least 3 (x,y,z in mm, separated by ';')").toStdString());
  return out;
}

bool RobotPanel::addCalibrationPose() {
  const auto local = holderMarkers();
  if (!local) {
    log(QString::fromStdString(local.error()), kRed);
    return false;
  }
  const std::optional<engine::Pose> pose = link_ ? link_->lastPose() : std::nullopt;
  if (!pose) {
    log(tr("Add pose: the robot sends no pose (connect it first)"), kRed);
    return false;
  }
  if (!tracker_ || tracker_->health().stale) {
    log(tr("Add pose: the tracker's data are missing or stale"), kRed);
    return false;
  }
  const Eigen::Isometry3d robotFromEffector = Eigen::Translation3d(pose->position) * pose->orientation;
  std::vector<engine::Vec3> inRobot, inTracker;
  QStringList names;
  for (std::size_t i = 0; i < local->size(); ++i) {
    const std::string name = "HolderMarker" + std::to_string(i + 1);
    const auto seen = tracker_->marker(name);
    if (!seen) {
      log(tr("Add pose: the tracker does not see %1").arg(QString::fromStdString(name)), kRed);
      return false;
    }
    inRobot.push_back(robotFromEffector * (*local)[i]);
    inTracker.push_back(seen->position);
    names << tr("%1, pose %2").arg(QString::fromStdString(name)).arg(calibrationPoses_ + 1);
  }
  calibrationRobot_.insert(calibrationRobot_.end(), inRobot.begin(), inRobot.end());
  calibrationTracker_.insert(calibrationTracker_.end(), inTracker.begin(), inTracker.end());
  calibrationNames_ << names;
  ++calibrationPoses_;
  log(tr("Calibration pose %1 added (%2 markers)").arg(calibrationPoses_).arg(inRobot.size()));
  return true;
}

bool RobotPanel::calibrateHandEye() {
  const auto r = io::calibrateHandEye(calibrationRobot_, calibrationTracker_);
  if (!r) {
    log(tr("Hand–eye calibration failed: %1").arg(QString::fromStdString(r.error())), kRed);
    return false;
  }
  handEye_ = *r;
  showHandEye(*r, calibrationNames_);
  emit handEyeCalibrated(r->robotToImage);
  return true;
}

}  // namespace needlesteer::ui
