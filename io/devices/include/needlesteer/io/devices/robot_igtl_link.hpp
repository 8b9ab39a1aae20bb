#pragma once
// RobotLink over OpenIGTLink, as a client of the robot's server (docs/robot-protocol.md):
//  - commands: STRING, device "CMD_<id>", text the command (START_UP, START_INSERTION, PAUSE, RESUME,
//    STOP, EMERGENCY); the robot answers STRING "ACK_<id>" with the same text (PLUS / BRP convention);
//  - targets: TRANSFORM, device config.targetDevice, mm, stamped with the time the speed clamp used;
//  - from the robot: TRANSFORM config.poseDevice (its current pose, streamed) and STATUS.
// A worker thread owns the socket; the watchdog runs on it: no pose for watchdogTimeout while the
// robot may move (ready, inserting, paused) → fault and a STOP to the robot. A closed link in those
// states is a fault at once, and so is a failed send of STOP or EMERGENCY. Only a pose whose header
// timestamp advanced feeds the watchdog (a frozen controller re-sending its last pose trips it).
#include <atomic>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "needlesteer/io/devices/igtl_channel.hpp"
#include "needlesteer/io/devices/robot_link.hpp"

namespace needlesteer::io {

class PoseWatchdog;

class IgtlRobotLink final : public RobotLink {
 public:
  static engine::Result<std::unique_ptr<IgtlRobotLink>> create(const RobotLinkConfig& config);
  ~IgtlRobotLink() override;
  IgtlRobotLink(const IgtlRobotLink&) = delete;
  IgtlRobotLink& operator=(const IgtlRobotLink&) = delete;

  engine::Status request(RobotAction action) override;
  engine::Status sendTarget(const engine::Pose& target) override;
  RobotState state() const override { return state_.load(); }
  std::optional<engine::Pose> lastPose() const override;
  std::vector<RobotEvent> pollEvents() override;
  void setEventTap(std::function<void(const RobotEvent&)> tap) override;

  struct Counters {
    std::uint64_t poses = 0, targetsSent = 0, targetsClamped = 0, rejected = 0;
  };
  Counters counters() const;

 private:
  explicit IgtlRobotLink(const RobotLinkConfig& config);
  struct Request {
    bool isTarget = false;
    RobotAction action = RobotAction::connect;
    engine::Pose target;
  };
  struct Pending {
    RobotAction action;
    std::string command;
    double sentAt;
  };

  void run();
  void handle(const Request& r);
  void handleAction(RobotAction a);
  void handleTarget(const engine::Pose& target);
  void handleMessage(const IgtlMessage& m);
  void handleAck(std::uint64_t id, const std::string& text);
  void linkLost(const std::string& why);
  void checkTimers();
  bool sendCommand(RobotAction a, const std::string& command, bool expectAck);
  void setState(RobotState to, const std::string& why, double latency = 0);
  void push(RobotEvent e);
  void pushLocked(RobotEvent e);  // eventsMutex_ held
  void fault(const std::string& why, double latency);
  double lastPoseAge(double now) const;
  double sendTimeout() const { return config_.watchdogTimeout / 2; }
  void clearPose();

  const RobotLinkConfig config_;
  std::atomic<RobotState> state_{RobotState::disconnected};
  std::atomic<bool> quit_{false};

  mutable std::mutex inboxMutex_;
  std::deque<Request> inbox_;
  mutable std::mutex eventsMutex_;
  std::deque<RobotEvent> events_;
  std::function<void(const RobotEvent&)> tap_;  // eventsMutex_
  mutable std::mutex poseMutex_;
  std::optional<engine::Pose> lastPose_;
  Counters counters_;  // under poseMutex_

  // Worker-thread state.
  std::unique_ptr<IgtlChannel> channel_;
  std::map<std::uint64_t, Pending> pending_;
  std::uint64_t nextId_ = 1;
  double lastPoseAt_ = 0;       // steady clock: receipt of the last pose whose timestamp advanced
  double lastPoseStamp_ = 0;    // that pose's header timestamp [s since 1970]
  // Poses counted in stream order, so that "a pose since this state began" holds for a pose that
  // followed the ACK which began it, even within one received batch.
  std::uint64_t poseSeq_ = 0;
  std::uint64_t poseSeqAtState_ = 0;
  double watchFrom_ = 0;        // steady clock: when the watched state began
  std::unique_ptr<PoseWatchdog> watchdog_;  // src/pose_watchdog.hpp
  engine::Pose lastSent_;       // as the robot reads it (float32 mm)
  double lastSentStamp_ = 0;    // wire timestamp [s since 1970]
  double lastSentSteady_ = 0;   // steady clock at that send: the clamp's interval comes from here
  std::thread worker_;
};

}  // namespace needlesteer::io
