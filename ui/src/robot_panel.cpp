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
#include <cmath>

#include "needlesteer/io/camera/hand_eye_calibration.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"
#include "robot_panel_detail.hpp"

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

using detail::kRed;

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

}  // namespace needlesteer::ui
