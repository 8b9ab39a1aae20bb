// RobotPanel's robot link: set, locked, the simulated robot, Connect and the actions requested of the
// link, the emergency stop, and the link's events drained by the timer (state, pose, STATUS).
#include <Eigen/Geometry>
#include <QLabel>
#include <QLineEdit>
#include <cmath>
#include <numbers>

#include "needlesteer/io/devices/robot_igtl_link.hpp"
#include "needlesteer/io/devices/robot_simulated_link.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"
#include "needlesteer/ui/robot_panel.hpp"
#include "robot_panel_detail.hpp"

namespace needlesteer::ui {

namespace {

using detail::kAmber;
using detail::kGrey;
using detail::kRed;
using io::RobotAction;
using io::RobotState;

}  // namespace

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
  // Its frame is the plant's; it starts at the needle base.
  sim.plant = simulatedPlant_ ? *simulatedPlant_ : engine::paperScenario().plant;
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
  log(simulatedPlant_ ? tr("Simulated robot on 127.0.0.1, in the case's foam: connect, initialise and start it as a real one")
                     : tr("Simulated robot on 127.0.0.1, in the paper's foam (no case): connect, initialise and start it as a real one"));
  return true;
}

engine::Status RobotPanel::sendTarget(const engine::Pose& target) {
  if (!link_) return engine::makeError(tr("No robot link: connect to a robot first").toStdString());
  return link_->sendTarget(target);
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

}  // namespace needlesteer::ui
