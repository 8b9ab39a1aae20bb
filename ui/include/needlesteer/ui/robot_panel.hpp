#pragma once
// Step 5, Guide: the robot panel (issue 7, docs/robot-protocol.md). Connection settings (host, port,
// device names, speed limit, workspace box, watchdog), one button per io::RobotAction enabled only in
// the states io::allowedActions() lists, the link's state, the robot's pose and last STATUS, and an
// event log. The panel owns the io::RobotLink: an IgtlRobotLink built from the settings on Connect, or
// one the application injects (setLink, e.g. a SimulatedRobotLink). A 20 Hz timer drains the link's
// events on the GUI thread (the link never blocks it). A tracker group shows the TrackerReceiver's
// health and the hand–eye calibration's residual per marker.
#include <QMetaType>
#include <QStringList>
#include <QWidget>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/io/camera/hand_eye_calibration.hpp"
#include "needlesteer/io/devices/robot_link.hpp"
#include "needlesteer/io/devices/robot_state.hpp"

class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

// Declared only: the panel's users do not need the tracker's header.
namespace needlesteer::io {
class TrackerReceiver;
struct TrackerHealth;
}  // namespace needlesteer::io

namespace needlesteer::ui {

class RobotPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kLogLines = 500;      // the event log keeps the newest lines only
  static constexpr int kPollIntervalMs = 50;  // 20 Hz

  explicit RobotPanel(QWidget* parent = nullptr);
  ~RobotPanel() override;

  // The link the panel drives (null before the first Connect unless one was set).
  io::RobotLink* link() const { return link_.get(); }
  // Replaces the link (the old one is destroyed: it stops a robot that may move). An injected link is
  // used as it is: Connect requests its connection instead of building one from the settings, which
  // are then disabled. Null: none, the settings are used again on the next Connect.
  // False (and nothing changes) while the link is locked.
  bool setLink(std::unique_ptr<io::RobotLink> link);
  // While locked (a guidance session holds link() and sends to it from its worker thread) the link is
  // never replaced nor destroyed: Connect and setLink() refuse.
  void setLinkLocked(bool locked);
  bool linkLocked() const { return linkLocked_; }
  // The bundled simulated robot (in-process, on 127.0.0.1, coupled to setSimulatedPlant's plant) as the link;
  // only in place of a disconnected link. False, with the reason in the log, otherwise.
  bool useSimulatedRobot();
  // The foam the simulated robot pushes its needle into: the case's plant (its mesh, supports, markers and
  // needle start); none: the paper's foam, which the log then names.
  void setSimulatedPlant(std::optional<engine::ModelParameters> plant) { simulatedPlant_ = std::move(plant); }
  // The state as the panel last learned it from the link's events (what its buttons show).
  io::RobotState state() const { return state_; }
  std::optional<engine::Pose> pose() const { return pose_; }
  // Forwards a setpoint to the link for the guidance loop (refused without a link, or as the link
  // refuses it: not inserting, outside the workspace).
  engine::Status sendTarget(const engine::Pose& target);

  // The settings as a link configuration, or a message naming the field that is wrong and why.
  engine::Result<io::RobotLinkConfig> config() const;
  void setConfig(const io::RobotLinkConfig& config);

  // Tracker: the receiver whose health the timer shows (not owned; null: none). It must outlive the
  // panel or be unset first.
  void setTracker(const io::TrackerReceiver* tracker);
  // A tracker link of the panel's own (OpenIGTLink client to the robot's host), shown in its tracker
  // group; shared so that a guidance session can poll its staleness from its worker thread.
  bool connectTracker(std::uint16_t port);
  std::shared_ptr<const io::TrackerReceiver> trackerReceiver() const;
  void showTrackerHealth(const io::TrackerHealth& health);
  // Hand–eye calibration: one row per marker with its residual; names default to "Marker 1", ...
  void showHandEye(const io::HandEyeResult& result, const QStringList& markerNames = {});
  // The calibration procedure: at each robot pose, the holder's markers (end-effector frame, the field
  // above the buttons) in the robot's frame paired with the tracker's HolderMarker1…N; then Umeyama.
  engine::Result<std::vector<engine::Vec3>> holderMarkers() const;  // [m]
  bool addCalibrationPose();
  bool calibrateHandEye();
  const std::optional<io::HandEyeResult>& handEye() const { return handEye_; }
  int calibrationPoses() const { return calibrationPoses_; }
  QLineEdit* holderMarkersField() const { return holderMarkers_; }
  void clearHandEye();

  // Widgets, for the main window's layout and for tests.
  QPushButton* actionButton(io::RobotAction action) const { return buttons_[static_cast<std::size_t>(action)]; }
  QLineEdit* hostEdit() const { return host_; }
  QSpinBox* portSpin() const { return port_; }
  QLineEdit* targetDeviceEdit() const { return targetDevice_; }
  QLineEdit* poseDeviceEdit() const { return poseDevice_; }
  QLineEdit* statusDeviceEdit() const { return statusDevice_; }
  QDoubleSpinBox* speedSpin() const { return speed_; }
  QDoubleSpinBox* workspaceMinSpin(int axis) const { return workspaceMin_[static_cast<std::size_t>(axis)]; }
  QDoubleSpinBox* workspaceMaxSpin(int axis) const { return workspaceMax_[static_cast<std::size_t>(axis)]; }
  QSpinBox* watchdogSpin() const { return watchdog_; }
  QLabel* settingsMessage() const { return settingsMessage_; }
  QLabel* stateLabel() const { return stateLabel_; }
  QLabel* poseLabel() const { return poseLabel_; }
  QLabel* statusLabel() const { return statusLabel_; }
  QLabel* targetsLabel() const { return targetsLabel_; }
  QPlainTextEdit* eventLog() const { return log_; }
  QLabel* trackerLabel() const { return trackerLabel_; }
  QTableWidget* handEyeTable() const { return handEyeTable_; }
  QLabel* handEyeLabel() const { return handEyeLabel_; }

  static QString stateText(io::RobotState state);
  static QString actionText(io::RobotAction action);

 public slots:
  // Stops the robot whatever the panel shows: EMERGENCY in every state the link allows it; where it is
  // refused but the robot may move, it is requested anyway and the refusal logged.
  void emergencyStop();
  // Drains the link's events now (the timer calls it).
  void poll();

 signals:
  void stateChanged(needlesteer::io::RobotState state);
  void poseChanged(const needlesteer::engine::Pose& pose);  // the newest pose of each poll
  void faulted(const QString& why);
  // A new hand–eye calibration: robot coordinates → tracker (image) coordinates.
  void handEyeCalibrated(const Eigen::Isometry3d& robotToImage);

 private:
  void requestAction(io::RobotAction action);
  void connectRobot();
  void setState(io::RobotState state);
  void updateButtons();
  void updateSettings();
  void showPose(const engine::Pose& pose);
  void log(const QString& text, const QString& colour = QString());
  void handle(const io::RobotEvent& event);

  std::unique_ptr<io::RobotLink> link_;
  io::RobotLinkConfig base_;  // the fields the panel does not show come from here (setConfig)
  QString lastStatus_;        // STATUS is streamed: only a change is logged
  bool connecting_ = false;  // a connect was requested and has not succeeded or failed yet
  bool linkLocked_ = false;
  QPushButton* simulated_ = nullptr;
  bool injected_ = false;  // setLink() gave the link: the settings do not apply to it
  io::RobotState state_ = io::RobotState::disconnected;
  std::optional<engine::Pose> pose_;
  std::optional<engine::ModelParameters> simulatedPlant_;
  std::uint64_t targetsSent_ = 0, targetsClamped_ = 0;
  const io::TrackerReceiver* tracker_ = nullptr;
  std::shared_ptr<const io::TrackerReceiver> ownedTracker_;
  QSpinBox* trackerPort_ = nullptr;
  QPushButton* trackerConnect_ = nullptr;
  QLineEdit* holderMarkers_ = nullptr;
  QPushButton *addPose_ = nullptr, *computeHandEye_ = nullptr;
  std::vector<engine::Vec3> calibrationRobot_, calibrationTracker_;
  QStringList calibrationNames_;
  int calibrationPoses_ = 0;
  std::optional<io::HandEyeResult> handEye_;

  QGroupBox* settings_ = nullptr;
  QLineEdit* host_ = nullptr;
  QSpinBox* port_ = nullptr;
  QLineEdit* targetDevice_ = nullptr;
  QLineEdit* poseDevice_ = nullptr;
  QLineEdit* statusDevice_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  std::array<QDoubleSpinBox*, 3> workspaceMin_{};
  std::array<QDoubleSpinBox*, 3> workspaceMax_{};
  QSpinBox* watchdog_ = nullptr;
  QLabel* settingsMessage_ = nullptr;
  std::array<QPushButton*, io::kRobotActionCount> buttons_{};
  QLabel* stateLabel_ = nullptr;
  QLabel* poseLabel_ = nullptr;
  QLabel* statusLabel_ = nullptr;
  QLabel* targetsLabel_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QLabel* trackerLabel_ = nullptr;
  QTableWidget* handEyeTable_ = nullptr;
  QLabel* handEyeLabel_ = nullptr;
  QTimer* timer_ = nullptr;
};

}  // namespace needlesteer::ui

Q_DECLARE_METATYPE(needlesteer::io::RobotState)
Q_DECLARE_METATYPE(needlesteer::engine::Pose)
