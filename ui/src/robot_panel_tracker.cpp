// RobotPanel's tracker and hand–eye calibration: the tracker link and its health, the calibration poses
// (the holder's markers at each robot pose), Umeyama's fit and its residual per marker.
#include <Eigen/Geometry>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <cmath>
#include <string>

#include "needlesteer/io/camera/hand_eye_calibration.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"
#include "needlesteer/ui/robot_panel.hpp"
#include "robot_panel_detail.hpp"

namespace needlesteer::ui {

namespace {

using detail::kAmber;
using detail::kRed;

}  // namespace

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
