#include "needlesteer/io/devices/robot_sim_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "needlesteer/io/devices/robot_link.hpp"
#include "needlesteer/engine/thread_role.hpp"
#include "robot_sim_plant.hpp"

namespace needlesteer::io {

std::string tissueMarkerName(std::size_t i) {
  std::string name("M");  // appended, not "M" + ...: GCC 12 warns falsely (-Wrestrict) on that
  name += std::to_string(i);
  return name;
}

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

bool isStop(const std::string& cmd) { return cmd == "STOP" || cmd == "EMERGENCY"; }

// Sends to the clients must not hold the others' streams for long: a client that does not read is
// closed after this (half the robot link's 100 ms watchdog), the others go on.
constexpr double kSendTimeout = 0.05;

}  // namespace

struct RobotSimServer::Client {
  std::unique_ptr<IgtlChannel> channel;
  std::uint64_t id = 0;
  std::uint64_t rejectionsCounted = 0;  // of channel->rejectedCount()
};

engine::Status validate(const RobotSimOptions& o) {
  // 10 m/s: far beyond any needle-insertion robot (the paper's moves at 25 mm/s; a test drives a plant
  // that cannot follow at 5 m/s); --velocity 1e308 was accepted.
  if (!(o.maxSpeed > 0 && o.maxSpeed <= 10.0))
    return engine::makeError("robot-sim: velocity must be in (0, 10000] mm/s");
  if (!(o.maxAngularSpeed > 0)) return engine::makeError("robot-sim: angular velocity must be > 0");
  if (!(o.rate >= 1 && o.rate <= 1000)) return engine::makeError("robot-sim: rate must be 1 to 1000 Hz");
  if (!o.home.position.allFinite()) return engine::makeError("robot-sim: home pose is not finite");
  if (o.maxClients < 1 || o.maxClients > 64) return engine::makeError("robot-sim: clients must be 1 to 64");
  if (o.plant) {
    if (o.markerDevice.empty() || o.markerDevice.size() > 20) {
      return engine::makeError("robot-sim: the marker device name must be 1 to 20 characters, got '" + o.markerDevice + "'");
    }
    if (o.tipDevice.size() > 20) {
      return engine::makeError("robot-sim: the needle tip device name must be at most 20 characters, got '" + o.tipDevice + "'");
    }
    if (o.maxPlantFailures < 1) return engine::makeError("robot-sim: maxPlantFailures must be >= 1");
  }
  return {};
}

engine::Result<std::unique_ptr<RobotSimServer>> RobotSimServer::start(const RobotSimOptions& options) {
  if (auto s = validate(options); !s) return engine::Error{s.error()};
  RobotSimOptions o = options;
  std::unique_ptr<RobotSimPlant> plant;
  if (o.plant) {
    auto p = RobotSimPlant::create(*o.plant);
    if (!p) return engine::Error{p.error()};
    plant = std::move(p).value();
    if (o.homeAtNeedleBase) o.home = plant->needleBase();
  }
  auto listener = IgtlListener::listen(o.port, true);
  if (!listener) return engine::Error{"robot-sim: " + listener.error()};
  (void)engine::lockProcessMemory();  // its pose stream must not wait on the kernel's reclaim (thread_role.hpp)
  std::unique_ptr<RobotSimServer> server(new RobotSimServer(o, std::move(listener).value(), std::move(plant)));
  // An exception (e.g. out of memory in a plant step) must not end the process that hosts the sim: the
  // robot faults and stops instead.
  auto guarded = [p = server.get()](void (RobotSimServer::*body)()) {
    try {
      (p->*body)();
    } catch (const std::exception& e) {
      std::lock_guard lock(p->mutex_);
      p->phase_ = "FAULT";
      p->faultText_ = std::string("simulated robot: ") + e.what();
      p->target_ = p->pose_;
      p->statusDue_ = true;
    }
  };
  server->thread_ = std::thread(guarded, &RobotSimServer::run);
  if (server->plant_) server->plantThread_ = std::thread(guarded, &RobotSimServer::runPlant);
  return server;
}

RobotSimServer::RobotSimServer(const RobotSimOptions& options, std::unique_ptr<IgtlListener> listener,
                               std::unique_ptr<RobotSimPlant> plant)
    : options_(options), listener_(std::move(listener)), plant_(std::move(plant)), port_(listener_->port()),
      pose_(options.home), target_(options.home) {}

RobotSimServer::~RobotSimServer() { stop(); }

void RobotSimServer::stop() {
  quit_ = true;
  if (thread_.joinable()) thread_.join();
  if (plantThread_.joinable()) plantThread_.join();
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

std::vector<engine::Vec3> RobotSimServer::plantMarkers() const {
  std::lock_guard lock(plantMutex_);
  return plantMarkers_;
}

std::optional<engine::Vec3> RobotSimServer::plantTip() const {
  std::lock_guard lock(plantMutex_);
  return plantTip_;
}

std::string RobotSimServer::plantError() const {
  std::lock_guard lock(plantMutex_);
  return plantError_;
}

void RobotSimServer::acceptClients(std::vector<Client>& clients, double timeout) {
  auto channel = listener_->accept(timeout, IgtlParserOptions{options_.maxBodySize});
  if (!channel) return;
  if (clients.size() >= options_.maxClients) {
    ++refusedConnections_;
    IgtlStatus s{options_.statusDevice, static_cast<std::uint16_t>(IgtlStatusCode::busy), 0, "TOO_MANY_CLIENTS",
                 "the simulated robot serves at most " + std::to_string(options_.maxClients) + " clients", igtlNow()};
    if (auto b = encodeStatus(s)) (void)channel->send(*b, kSendTimeout);
    channel->close("too many clients");
    return;
  }
  clients.push_back({std::move(channel), ++nextClientId_});
  clients_ = clients.size();
  sendState(clients, true, &clients.back());  // the newcomer gets the pose and phase at once
}

void RobotSimServer::release() {
  std::lock_guard lock(mutex_);
  controller_ = 0;
  controlled_ = false;
  target_ = pose_;  // hold where it is
  if (phase_ != "FAULT") phase_ = "IDLE";  // a new controller starts from IDLE; a plant fault stays
  statusDue_ = true;
}

void RobotSimServer::run() {
  engine::setThreadRole(engine::ThreadRole::io, "ns-sim-robot");
  std::vector<Client> clients;
  const double period = 1.0 / options_.rate;
  double next = steadySeconds();
  double lastStep = next;
  int tick = 0;
  std::uint64_t streamed = 0;  // plant outputs streamed
  // Removes the closed connections; the controller's leaving releases the robot.
  const auto sweep = [&] {
    for (auto it = clients.begin(); it != clients.end();) {
      if (it->channel->isOpen()) {
        ++it;
        continue;
      }
      bool wasController = false;
      {
        std::lock_guard lock(mutex_);
        wasController = controller_ == it->id;
      }
      it = clients.erase(it);
      if (wasController) release();
    }
    clients_ = clients.size();
  };
  while (!quit_) {
    if (drop_.exchange(false)) {
      for (Client& c : clients) c.channel->close("dropped by the simulated robot");
      sweep();
    }
    const double wait = std::max(0.0, next - steadySeconds());
    if (clients.empty()) {
      acceptClients(clients, wait);  // waits for a client or the tick
    } else {
      acceptClients(clients, 0);
      // The first client waits (up to 1 ms, so that the others are read at least every millisecond).
      for (std::size_t i = 0; i < clients.size(); ++i) {
        if (!clients[i].channel->isOpen()) continue;
        for (const IgtlMessage& m : clients[i].channel->receive(i == 0 ? std::min(wait, 0.001) : 0.0)) {
          handle(clients, clients[i], m);
        }
        (void)clients[i].channel->takeRejections();
        const std::uint64_t rejected = clients[i].channel->rejectedCount();  // every one, not the reasons kept
        rejected_ += rejected - clients[i].rejectionsCounted;
        clients[i].rejectionsCounted = rejected;
      }
    }
    sweep();
    if (plant_ && !silent_) {
      std::uint64_t outputs = 0;
      {
        std::lock_guard lock(plantMutex_);
        outputs = plantOutputs_;
      }
      if (outputs != streamed) {
        streamed = outputs;
        sendPlantOutput(clients);
      }
    }
    if (steadySeconds() < next) continue;
    const double now = steadySeconds();
    next += period;
    if (next < now) next = now + period;  // fell behind: no burst to catch up
    // Move by the time that really passed: an early tick after a late one must not add a full period.
    step(std::clamp(now - lastStep, 0.0, 2 * period));
    lastStep = now;
    if (!silent_) {
      const bool status = ++tick % static_cast<int>(std::max(1.0, options_.rate)) == 0;
      sendState(clients, statusDue_.exchange(false) || status);
    }
  }
  for (Client& c : clients) c.channel->close("the simulated robot stopped");
  clients_ = 0;
}

void RobotSimServer::runPlant() {
  engine::setThreadRole(engine::ThreadRole::compute, "ns-sim-plant");
  const double period = 1.0 / options_.rate;
  double next = steadySeconds();
  int failedInRow = 0;
  while (!quit_) {
    const double now = steadySeconds();
    if (now < next) {
      // Short sleeps: stop() is never kept waiting for long.
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(next - now, 0.005)));
      continue;
    }
    next += period;
    if (next < now) next = now;  // a step longer than the period: the next one at once, no burst
    engine::Pose robot;
    {
      std::lock_guard lock(mutex_);
      if (phase_ == "FAULT") continue;
      robot = pose_;
    }
    // Each increment's outputs are published as it is taken: a long way (a late sample on a loaded
    // machine) does not leave the tracker without markers until its end.
    auto publish = [this](const RobotSimPlant::Output& o) {
      std::lock_guard lock(plantMutex_);
      plantMarkers_ = o.markers;
      plantTip_ = o.tip;
      ++plantOutputs_;
    };
    auto out = plant_->step(robot, publish);
    if (out) {
      failedInRow = 0;
      ++plantSteps_;
      std::lock_guard lock(plantMutex_);
      plantMarkers_ = std::move(out->markers);
      plantTip_ = out->tip;
      ++plantOutputs_;
      continue;
    }
    ++plantFailures_;
    {
      std::lock_guard lock(plantMutex_);
      plantError_ = out.error();
    }
    if (++failedInRow >= options_.maxPlantFailures) {
      // The plant cannot follow the robot: the robot stops where it is and says so.
      std::lock_guard lock(mutex_);
      phase_ = "FAULT";
      faultText_ = "plant simulation failed " + std::to_string(failedInRow) + " steps in a row: " + out.error();
      target_ = pose_;
      statusDue_ = true;
    }
  }
}

void RobotSimServer::handle(std::vector<Client>& clients, Client& client, const IgtlMessage& m) {
  if (m.header.type == "STRING" && m.header.deviceName.rfind("CMD_", 0) == 0) {
    auto s = decodeString(m);
    if (!s) {
      ++rejected_;
      return;
    }
    // A command is its whole text (decodeString keeps every declared byte): one with a control byte, as
    // "START_UP\0EMERGENCY" (executed as START_UP before), is refused.
    const bool control = std::any_of(s->text.begin(), s->text.end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (control) {
      ++rejected_;
      if (silent_) return;
      auto ack = encodeString({"ACK_" + m.header.deviceName.substr(4), "ERROR: a command with control bytes is refused", 3},
                              igtlNow());
      if (ack) (void)client.channel->send(*ack, kSendTimeout);
      return;
    }
    std::string next, reply;
    bool changed = false;
    {
      std::lock_guard lock(mutex_);
      if (controller_ == 0 && !isStop(s->text)) {
        // The first to command holds control until it disconnects (stopping takes no control).
        controller_ = client.id;
        controlled_ = true;
      }
      if (controller_ != client.id && !isStop(s->text)) {
        // Another client holds control: refused, the robot unmoved. STOP and EMERGENCY are taken from
        // anyone: stopping is never refused.
        ++refusedCommands_;
        reply = "ERROR: " + s->text + " is refused: another client controls the robot";
      } else {
        commands_.push_back(s->text);
        if (commands_.size() > kKeptCommands) commands_.pop_front();
        if (phase_ == "FAULT") {
          // A plant fault is latched: stopping is acknowledged (the robot stands still), nothing else.
          reply = isStop(s->text) ? s->text : "ERROR: " + s->text + " is not valid while FAULT";
        } else if (commandValid(phase_, s->text, next)) {
          changed = next != phase_;
          phase_ = next;
          if (phase_ != "INSERTING") target_ = pose_;  // hold where it is
          reply = s->text;
        } else {
          reply = "ERROR: " + s->text + " is not valid while " + phase_;
        }
      }
    }
    if (silent_) return;
    auto ack = encodeString({"ACK_" + m.header.deviceName.substr(4), reply, 3}, igtlNow());
    if (ack) (void)client.channel->send(*ack, kSendTimeout);  // a failed send closes the client; run() sees it
    if (changed) sendState(clients, true);  // the new phase, to every client
  } else if (m.header.type == "TRANSFORM" && m.header.deviceName == options_.targetDevice) {
    auto t = decodeTransform(m);
    if (!t) {
      ++rejected_;
      return;
    }
    // A zero block, 1e30·I or a mirror would be followed as some arbitrary orientation.
    if (!isRotationMm(t->matrix)) {
      ++rejected_;
      return;
    }
    std::lock_guard lock(mutex_);
    if (controller_ == 0) {
      controller_ = client.id;
      controlled_ = true;
    }
    if (controller_ != client.id) {
      ++ignoredTargets_;  // never moves the robot
      return;
    }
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

void RobotSimServer::broadcast(std::vector<Client>& clients, const std::vector<std::uint8_t>& bytes,
                               std::atomic<std::uint64_t>* sent, Client* only) {
  for (Client& c : clients) {
    if (only && &c != only) continue;
    if (c.channel->isOpen() && c.channel->send(bytes, kSendTimeout) && sent) ++*sent;
  }
}

void RobotSimServer::sendState(std::vector<Client>& clients, bool withStatus, Client* only) {
  engine::Pose p;
  std::string phase, fault;
  {
    std::lock_guard lock(mutex_);
    p = pose_;
    phase = phase_;
    fault = faultText_;
  }
  const double now = igtlNow();
  if (auto t = encodeTransform({options_.poseDevice, poseToMatrixMm(p), now})) broadcast(clients, *t, &posesSent_, only);
  if (withStatus) {
    IgtlStatus s{options_.statusDevice, static_cast<std::uint16_t>(IgtlStatusCode::ok), 0, phase, "", now};
    if (phase == "EMERGENCY") s.text = "emergency stop";
    if (phase == "FAULT") {
      s.code = static_cast<std::uint16_t>(IgtlStatusCode::hardwareFailure);
      s.text = fault;
    }
    if (auto b = encodeStatus(s)) broadcast(clients, *b, nullptr, only);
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
    if (auto b = encodePoints(pts)) broadcast(clients, *b, nullptr, only);
  }
}

void RobotSimServer::sendPlantOutput(std::vector<Client>& clients) {
  std::vector<engine::Vec3> markers;
  std::optional<engine::Vec3> tip;
  {
    std::lock_guard lock(plantMutex_);
    markers = plantMarkers_;
    tip = plantTip_;
  }
  const double now = igtlNow();
  IgtlPoints pts;
  pts.deviceName = options_.markerDevice;
  pts.timestamp = now;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    pts.points.push_back({tissueMarkerName(i), "TissueMarkers", {255, 255, 0, 255},
                          options_.trackerFromRobot * markers[i] * 1e3, 1.0, "Plant"});
  }
  if (auto b = encodePoints(pts)) broadcast(clients, *b);
  if (tip && !options_.tipDevice.empty()) {
    IgtlPoints t;
    t.deviceName = options_.tipDevice;
    t.timestamp = now;
    t.points.push_back({"NeedleTip", "Needle", {255, 0, 0, 255}, options_.trackerFromRobot * *tip * 1e3, 1.0, "Plant"});
    if (auto b = encodePoints(t)) broadcast(clients, *b);
  }
}

}  // namespace needlesteer::io
