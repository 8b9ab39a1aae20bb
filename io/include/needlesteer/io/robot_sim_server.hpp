#pragma once
// The bundled simulated robot (`needlesteer-cli robot-sim`, docs/robot-protocol.md): an OpenIGTLink
// server on 127.0.0.1 speaking the robot link's protocol. It answers every CMD_<id> with ACK_<id>,
// moves towards the latest target with interpolated, speed-limited motion (only while inserting),
// streams its pose (TRANSFORM) at a fixed rate with its phase as STATUS, and can stream the markers
// of its needle holder, seen by a simulated tracker, as POINT. Tests drive it in-process and read
// back every target it received; it can also drop its client or go silent to provoke faults.
#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/io/igtl_channel.hpp"

namespace needlesteer::io {

struct RobotSimOptions {
  std::uint16_t port = 0;  // 0: a free port (see RobotSimServer::port())
  double maxSpeed = 0.025;        // m/s
  double maxAngularSpeed = 0.5;   // rad/s
  double rate = 100;              // Hz: motion steps and pose messages
  engine::Pose home;              // where it starts [m, robot frame]
  std::string targetDevice = "TargetToRobot";
  std::string poseDevice = "EndEffectorToRobot";
  std::string statusDevice = "RobotStatus";
  // Markers on the needle holder [m, end-effector frame], sent as POINT "HolderMarkers" in the
  // tracker's frame (trackerFromRobot maps robot coordinates to tracker coordinates). None: no POINT.
  std::vector<engine::Vec3> holderMarkers;
  Eigen::Isometry3d trackerFromRobot = Eigen::Isometry3d::Identity();
  std::uint64_t maxBodySize = 16u << 20;
};
engine::Status validate(const RobotSimOptions& options);

struct ReceivedTarget {
  engine::Pose pose;       // as read from the wire [m]
  double timestamp = 0;    // the message's header timestamp [s since 1970]
  std::string phase;       // the robot's phase when it arrived
};

class RobotSimServer {
 public:
  // Listens and starts serving on its own thread.
  static engine::Result<std::unique_ptr<RobotSimServer>> start(const RobotSimOptions& options);
  ~RobotSimServer();
  RobotSimServer(const RobotSimServer&) = delete;
  RobotSimServer& operator=(const RobotSimServer&) = delete;

  std::uint16_t port() const { return port_; }
  void stop();
  // Closes the client's connection at once, as a crashed robot controller would (the server keeps
  // listening for a new client).
  void dropClient();
  // Stops sending anything while keeping the connection open (a hung controller).
  void setSilent(bool silent) { silent_ = silent; }

  bool clientConnected() const { return connected_.load(); }
  std::string phase() const;
  engine::Pose pose() const;
  // The latest kKeptTargets targets and kKeptCommands commands, oldest first (a long session must not
  // grow them without bound).
  static constexpr std::size_t kKeptTargets = 20000;
  static constexpr std::size_t kKeptCommands = 1000;
  std::vector<ReceivedTarget> receivedTargets() const;
  std::vector<std::string> commands() const;  // command texts in the order received
  std::uint64_t targetsReceived() const { return targetsReceived_.load(); }  // all of them, kept or not
  std::uint64_t rejectedMessages() const { return rejected_.load(); }
  std::uint64_t posesSent() const { return posesSent_.load(); }

 private:
  RobotSimServer(const RobotSimOptions& options, std::unique_ptr<IgtlListener> listener);
  void run();
  void serve(IgtlChannel& client);
  void handle(IgtlChannel& client, const IgtlMessage& m);
  void step(double dt);
  void sendState(IgtlChannel& client, bool withStatus);

  const RobotSimOptions options_;
  std::unique_ptr<IgtlListener> listener_;
  std::uint16_t port_;
  std::atomic<bool> quit_{false}, drop_{false}, silent_{false}, connected_{false};
  std::atomic<std::uint64_t> rejected_{0}, posesSent_{0}, targetsReceived_{0};
  mutable std::mutex mutex_;
  std::string phase_ = "IDLE";
  engine::Pose pose_, target_;
  std::deque<ReceivedTarget> targets_;
  std::deque<std::string> commands_;
  std::thread thread_;
};

}  // namespace needlesteer::io
