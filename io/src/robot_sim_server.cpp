#include "needlesteer/io/robot_sim_server.hpp"

#include <algorithm>
#include <cmath>

#include "needlesteer/io/robot_link.hpp"

namespace needlesteer::io {

namespace {

// Which phase each command is valid in, and where it leads.
bool commandValid(const std::string& phase, const std::string& cmd, std::string& next) {
  if (cmd == "EMERGENCY") {
    next = "EMERGENCY";
    return true;
  }
  if (cmd == "STOP") {
    next = "STOPPED";
    return true;  // always accepted: stopping must never be refused
  }
  if (cmd == "START_UP" && (phase == "IDLE" || phase == "STOPPED" || phase == "EMERGENCY" || phase == "READY")) {
    next = "READY";
    return true;
  }
  if (cmd == "START_INSERTION" && phase == "READY") {
    next = "INSERTING";
    return true;
  }
  if (cmd == "PAUSE" && (phase == "INSERTING" || phase == "PAUSED")) {
    next = "PAUSED";
    return true;
  }
  if (cmd == "RESUME" && phase == "PAUSED") {
    next = "INSERTING";
    return true;
  }
  return false;
}

}  // namespace

engine::Status validate(const RobotSimOptions& o) {
  if (!(o.maxSpeed > 0) || !std::isfinite(o.maxSpeed)) return engine::makeError("robot-sim: velocity must be > 0");
  if (!(o.maxAngularSpeed > 0)) return engine::makeError("robot-sim: angular velocity must be > 0");
  if (!(o.rate >= 1 && o.rate <= 1000)) return engine::makeError("robot-sim: rate must be 1 to 1000 Hz");
  if (!o.home.position.allFinite()) return engine::makeError("robot-sim: home pose is not finite");
  return {};
}

engine::Result<std::unique_ptr<RobotSimServer>> RobotSimServer::start(const RobotSimOptions& options) {
  if (auto s = validate(options); !s) return engine::Error{s.error()};
  auto listener = IgtlListener::listen(options.port, true);
  if (!listener) return engine::Error{"robot-sim: " + listener.error()};
  std::unique_ptr<RobotSimServer> server(new RobotSimServer(options, std::move(listener).value()));
  server->thread_ = std::thread([p = server.get()] { p->run(); });
  return server;
}

RobotSimServer::RobotSimServer(const RobotSimOptions& options, std::unique_ptr<IgtlListener> listener)
    : options_(options), listener_(std::move(listener)), port_(listener_->port()), pose_(options.home),
      target_(options.home) {}

RobotSimServer::~RobotSimServer() { stop(); }

void RobotSimServer::stop() {
  quit_ = true;
  if (thread_.joinable()) thread_.join();
}

void RobotSimServer::dropClient() { drop_ = true; }

std::string RobotSimServer::phase() const {
  std::lock_guard lock(mutex_);
  return phase_;
}

engine::Pose RobotSimServer::pose() const {
  std::lock_guard lock(mutex_);
  return pose_;
}

std::vector<ReceivedTarget> RobotSimServer::receivedTargets() const {
  std::lock_guard lock(mutex_);
  return {targets_.begin(), targets_.end()};
}

std::vector<std::string> RobotSimServer::commands() const {
  std::lock_guard lock(mutex_);
  return {commands_.begin(), commands_.end()};
}

void RobotSimServer::run() {
  while (!quit_) {
    auto client = listener_->accept(0.02, IgtlParserOptions{options_.maxBodySize});
    if (!client) continue;
    {
      std::lock_guard lock(mutex_);
      phase_ = "IDLE";
      target_ = pose_;
    }
    drop_ = false;
    connected_ = true;
    serve(*client);
    connected_ = false;
  }
}

void RobotSimServer::serve(IgtlChannel& client) {
  const double period = 1.0 / options_.rate;
  double next = steadySeconds();
  double lastStep = next;
  int tick = 0;
  sendState(client, true);
  while (!quit_ && client.isOpen()) {
    if (drop_) {
      client.close("dropped by the simulated robot");
      break;
    }
    const double wait = std::max(0.0, next - steadySeconds());
    for (const IgtlMessage& m : client.receive(wait)) handle(client, m);
    rejected_ += client.takeRejections().size();
    if (steadySeconds() < next) continue;
    const double now = steadySeconds();
    next += period;
    if (next < now) next = now + period;  // fell behind: no burst to catch up
    // Move by the time that really passed: an early tick after a late one must not add a full period.
    step(std::clamp(now - lastStep, 0.0, 2 * period));
    lastStep = now;
    if (!silent_) sendState(client, ++tick % static_cast<int>(std::max(1.0, options_.rate)) == 0);
  }
}

void RobotSimServer::handle(IgtlChannel& client, const IgtlMessage& m) {
  if (m.header.type == "STRING" && m.header.deviceName.rfind("CMD_", 0) == 0) {
    auto s = decodeString(m);
    if (!s) {
      ++rejected_;
      return;
    }
    std::string next, reply;
    bool changed = false;
    {
      std::lock_guard lock(mutex_);
      commands_.push_back(s->text);
      if (commands_.size() > kKeptCommands) commands_.pop_front();
      if (commandValid(phase_, s->text, next)) {
        changed = next != phase_;
        phase_ = next;
        if (phase_ != "INSERTING") target_ = pose_;  // hold where it is
        reply = s->text;
      } else {
        reply = "ERROR: " + s->text + " is not valid while " + phase_;
      }
    }
    if (silent_) return;
    auto ack = encodeString({"ACK_" + m.header.deviceName.substr(4), reply, 3}, igtlNow());
    if (ack) (void)client.send(*ack);  // a failed send closes the client; run() sees it
    if (changed) sendState(client, true);
  } else if (m.header.type == "TRANSFORM" && m.header.deviceName == options_.targetDevice) {
    auto t = decodeTransform(m);
    if (!t) {
      ++rejected_;
      return;
    }
    std::lock_guard lock(mutex_);
    targets_.push_back({poseFromMatrixMm(t->matrix), t->timestamp, phase_});
    ++targetsReceived_;
    if (phase_ == "INSERTING") target_ = targets_.back().pose;
    if (targets_.size() > kKeptTargets) targets_.pop_front();
  }
}

void RobotSimServer::step(double dt) {
  std::lock_guard lock(mutex_);
  if (phase_ != "INSERTING") return;
  const engine::Vec3 d = target_.position - pose_.position;
  const double dist = d.norm();
  const double maxStep = options_.maxSpeed * dt;
  pose_.position = dist <= maxStep ? target_.position : engine::Vec3(pose_.position + d * (maxStep / dist));
  const double angle = pose_.orientation.angularDistance(target_.orientation);
  const double maxAngle = options_.maxAngularSpeed * dt;
  pose_.orientation = angle <= maxAngle ? target_.orientation
                                        : pose_.orientation.slerp(maxAngle / angle, target_.orientation).normalized();
}

void RobotSimServer::sendState(IgtlChannel& client, bool withStatus) {
  engine::Pose p;
  std::string phase;
  {
    std::lock_guard lock(mutex_);
    p = pose_;
    phase = phase_;
  }
  const double now = igtlNow();
  if (auto t = encodeTransform({options_.poseDevice, poseToMatrixMm(p), now}); t && client.send(*t)) ++posesSent_;
  if (withStatus) {
    const bool stopped = phase == "EMERGENCY";
    IgtlStatus s{options_.statusDevice, static_cast<std::uint16_t>(IgtlStatusCode::ok), 0, phase,
                 stopped ? "emergency stop" : "", now};
    if (auto b = encodeStatus(s)) (void)client.send(*b);
  }
  if (!options_.holderMarkers.empty()) {
    IgtlPoints pts;
    pts.deviceName = "HolderMarkers";
    pts.timestamp = now;
    const Eigen::Isometry3d robotFromEffector = Eigen::Translation3d(p.position) * p.orientation;
    for (std::size_t i = 0; i < options_.holderMarkers.size(); ++i) {
      const engine::Vec3 inTracker = options_.trackerFromRobot * (robotFromEffector * options_.holderMarkers[i]);
      pts.points.push_back({"HolderMarker" + std::to_string(i + 1), "Holder", {0, 255, 0, 255}, inTracker * 1e3, 1.0, "Robot"});
    }
    if (auto b = encodePoints(pts)) (void)client.send(*b);
  }
}

}  // namespace needlesteer::io
