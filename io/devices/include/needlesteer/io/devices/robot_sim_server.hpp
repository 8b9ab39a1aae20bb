#pragma once
// The bundled simulated robot (`needlesteer-cli robot-sim`, docs/robot-protocol.md): an OpenIGTLink
// server on 127.0.0.1 speaking the robot link's protocol. It answers every CMD_<id> with ACK_<id>,
// moves towards the latest target with interpolated, speed-limited motion (only while inserting),
// streams its pose (TRANSFORM) at a fixed rate with its phase as STATUS, and can stream the markers
// of its needle holder, seen by a simulated tracker, as POINT. Tests drive it in-process and read
// back every target it received; it can also drop its clients or go silent to provoke faults.
//
// Several clients (at most maxClients) may be connected at once; all of them receive the streams, but
// only one controls the robot: the first that sends a command or a target, until it disconnects.
// The others' commands are refused (STOP and EMERGENCY excepted: stopping is never refused) and their
// targets are ignored (counted). So a TrackerReceiver can read the markers beside the robot link.
//
// With a plant (issue 7, "coupled to a plant simulation that streams the marker observations back"),
// a plant thread steps an engine::Scene of the plant's ModelParameters with its robot at the sim's
// pose, and the plant's markers (and needle tip) are streamed as POINT after each step. The robot's
// frame is then the plant's frame (SI metres inside, mm on the wire).
#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/io/devices/igtl_channel.hpp"

namespace needlesteer::io {

class RobotSimPlant;

struct RobotSimOptions {
  std::uint16_t port = 0;  // 0: a free port (see RobotSimServer::port())
  double maxSpeed = 0.025;        // m/s
  double maxAngularSpeed = 0.5;   // rad/s
  double rate = 100;              // Hz: motion steps and pose messages (and at most this many plant steps)
  engine::Pose home;              // where it starts [m, robot frame] (with a plant: see homeAtNeedleBase)
  std::string targetDevice = "TargetToRobot";
  std::string poseDevice = "EndEffectorToRobot";
  std::string statusDevice = "RobotStatus";
  // Markers on the needle holder [m, end-effector frame], sent as POINT "HolderMarkers" in the
  // tracker's frame (trackerFromRobot maps robot coordinates to tracker coordinates). None: no POINT.
  std::vector<engine::Vec3> holderMarkers;
  Eigen::Isometry3d trackerFromRobot = Eigen::Isometry3d::Identity();
  std::uint64_t maxBodySize = 16u << 20;
  std::size_t maxClients = 4;     // more connections are closed at once with a STATUS saying why

  // The plant: none, or the model of engine::sceneDescription (markers.noise σ and markers.seed give
  // the markers' Gaussian noise, markers.hold holds the foam at its markers as the closed loop's plant
  // does; markers.latency does not apply: the markers stream in real time).
  std::optional<engine::ModelParameters> plant;
  bool homeAtNeedleBase = true;   // with a plant: start at its initial needle base, not at `home`
  std::string markerDevice = "TissueMarkers";  // POINT of the plant's markers, named M0, M1, ... in order
  std::string tipDevice = "NeedleTip";         // POINT of the plant's needle tip, named NeedleTip ("" = none)
  int maxPlantFailures = 20;      // plant steps failed in a row before the robot faults and stops
};
engine::Status validate(const RobotSimOptions& options);
// The name of the plant's i-th marker in its POINT stream (M0, M1, …), in the order of the scene's markers.
std::string tissueMarkerName(std::size_t i);

struct ReceivedTarget {
  engine::Pose pose;       // as read from the wire [m]
  double timestamp = 0;    // the message's header timestamp [s since 1970]
  std::string phase;       // the robot's phase when it arrived
};

class RobotSimServer {
 public:
  // Listens and starts serving on its own thread (and the plant on another). Building the plant
  // (its factorisations) happens here, before it listens.
  static engine::Result<std::unique_ptr<RobotSimServer>> start(const RobotSimOptions& options);
  ~RobotSimServer();
  RobotSimServer(const RobotSimServer&) = delete;
  RobotSimServer& operator=(const RobotSimServer&) = delete;

  std::uint16_t port() const { return port_; }
  void stop();
  // Closes every client's connection at once, as a crashed robot controller would (the server keeps
  // listening for new clients).
  void dropClient();
  // Stops sending anything while keeping the connections open (a hung controller).
  void setSilent(bool silent) { silent_ = silent; }

  bool clientConnected() const { return clients_.load() > 0; }
  std::size_t clientCount() const { return clients_.load(); }
  bool controlled() const { return controlled_.load(); }  // a client holds control
  std::string phase() const;
  engine::Pose pose() const;
  // The latest kKeptTargets targets and kKeptCommands commands of the controlling clients, oldest
  // first (a long session must not grow them without bound).
  static constexpr std::size_t kKeptTargets = 20000;
  static constexpr std::size_t kKeptCommands = 1000;
  std::vector<ReceivedTarget> receivedTargets() const;
  std::vector<std::string> commands() const;  // command texts in the order received
  std::uint64_t targetsReceived() const { return targetsReceived_.load(); }  // all of them, kept or not
  std::uint64_t rejectedMessages() const { return rejected_.load(); }
  std::uint64_t posesSent() const { return posesSent_.load(); }
  // From clients that do not hold control: commands refused, targets ignored; connections refused
  // because maxClients were connected.
  std::uint64_t refusedCommands() const { return refusedCommands_.load(); }
  std::uint64_t ignoredTargets() const { return ignoredTargets_.load(); }
  std::uint64_t refusedConnections() const { return refusedConnections_.load(); }

  // The plant (none without one).
  bool hasPlant() const { return plant_ != nullptr; }
  std::uint64_t plantSteps() const { return plantSteps_.load(); }        // successful
  std::uint64_t plantFailures() const { return plantFailures_.load(); }  // all failed steps
  // The markers and needle tip after the latest successful plant step, as streamed (noise included)
  // but in the robot's (the plant's) frame [m]; empty before the first step.
  std::vector<engine::Vec3> plantMarkers() const;
  std::optional<engine::Vec3> plantTip() const;
  std::string plantError() const;  // the latest failed step's error

 private:
  struct Client;
  RobotSimServer(const RobotSimOptions& options, std::unique_ptr<IgtlListener> listener,
                 std::unique_ptr<RobotSimPlant> plant);
  void run();
  void runPlant();
  void acceptClients(std::vector<Client>& clients, double timeout);
  void handle(std::vector<Client>& clients, Client& client, const IgtlMessage& m);
  void step(double dt);
  // To every open client, or to `only`; `sent` counts the successful sends.
  void broadcast(std::vector<Client>& clients, const std::vector<std::uint8_t>& bytes,
                 std::atomic<std::uint64_t>* sent = nullptr, Client* only = nullptr);
  void sendState(std::vector<Client>& clients, bool withStatus, Client* only = nullptr);
  void sendPlantOutput(std::vector<Client>& clients);
  void release();  // the controlling client left: hold where it is, IDLE (a FAULT stays)

  const RobotSimOptions options_;
  std::unique_ptr<IgtlListener> listener_;
  std::unique_ptr<RobotSimPlant> plant_;
  std::uint16_t port_;
  std::atomic<bool> quit_{false}, drop_{false}, silent_{false}, controlled_{false}, statusDue_{false};
  std::atomic<std::size_t> clients_{0};
  std::atomic<std::uint64_t> rejected_{0}, posesSent_{0}, targetsReceived_{0};
  std::atomic<std::uint64_t> refusedCommands_{0}, ignoredTargets_{0}, refusedConnections_{0};
  std::atomic<std::uint64_t> plantSteps_{0}, plantFailures_{0};
  mutable std::mutex mutex_;  // phase, pose, target, control, kept targets and commands
  std::string phase_ = "IDLE";
  std::string faultText_;
  engine::Pose pose_, target_;
  std::uint64_t controller_ = 0;  // id of the controlling client, 0: none
  std::uint64_t nextClientId_ = 0;  // the server thread's
  std::deque<ReceivedTarget> targets_;
  std::deque<std::string> commands_;
  mutable std::mutex plantMutex_;  // the plant's latest output
  std::vector<engine::Vec3> plantMarkers_;
  std::optional<engine::Vec3> plantTip_;
  std::string plantError_;
  std::uint64_t plantOutputs_ = 0;  // incremented per output; the server thread streams each new one
  std::thread thread_, plantThread_;
};

}  // namespace needlesteer::io
