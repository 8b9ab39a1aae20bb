#include "needlesteer/io/devices/robot_igtl_link.hpp"

#include <algorithm>
#include <charconv>

#include "needlesteer/engine/thread_role.hpp"
#include "pose_watchdog.hpp"

namespace needlesteer::io {

namespace {

constexpr std::size_t kMaxEvents = 20000;
// Absolute margin under the speed limit [m]: the float32 millimetres of the wire round a position
// by at most 3e-5 mm within ±256 mm; this keeps every sent step, as the robot reads it, under the limit.
constexpr double kWireMargin = 1e-7;

const char* commandName(RobotAction a) {
  switch (a) {
    case RobotAction::initialize: return "START_UP";
    case RobotAction::start: return "START_INSERTION";
    case RobotAction::pause: return "PAUSE";
    case RobotAction::resume: return "RESUME";
    case RobotAction::stop: return "STOP";
    case RobotAction::emergencyStop: return "EMERGENCY";
    default: return "";
  }
}

// The pose as the robot will read it: through float32 millimetres.
engine::Pose asOnTheWire(const engine::Pose& p) {
  Eigen::Matrix4d m = poseToMatrixMm(p);
  for (int i = 0; i < 16; ++i) m.data()[i] = static_cast<double>(static_cast<float>(m.data()[i]));
  return poseFromMatrixMm(m);
}

}  // namespace

engine::Result<std::unique_ptr<IgtlRobotLink>> IgtlRobotLink::create(const RobotLinkConfig& config) {
  if (auto s = validate(config); !s) return engine::Error{s.error()};
  // The pose path must not wait on the kernel's reclaim (engine/thread_role.hpp); a refusal is the
  // guidance session's to report.
  (void)engine::lockProcessMemory();
  std::unique_ptr<IgtlRobotLink> link(new IgtlRobotLink(config));
  link->watchdog_ = std::make_unique<PoseWatchdog>(config.watchdogTimeout, config.pollPeriod);
  link->worker_ = std::thread([p = link.get()] { p->run(); });
  return link;
}

IgtlRobotLink::IgtlRobotLink(const RobotLinkConfig& config) : config_(config) {}

IgtlRobotLink::~IgtlRobotLink() {
  quit_ = true;
  if (worker_.joinable()) worker_.join();
}

engine::Status IgtlRobotLink::request(RobotAction action) {
  const RobotState s = state_.load();
  if (!actionAllowed(s, action)) {
    return engine::makeError("robot: '" + std::string(robotActionName(action)) + "' is not possible while " +
                             std::string(robotStateName(s)));
  }
  if (action == RobotAction::start || action == RobotAction::resume) {
    // Moving a robot that stands outside the workspace would start from a pose no plan allows.
    if (const auto pose = lastPose()) {
      if (auto w = checkWorkspace(config_.limits, *pose); !w) {
        return engine::makeError("robot: cannot " + std::string(robotActionName(action)) + ": the robot's pose is outside the workspace (" + w.error() + ")");
      }
    }
  }
  std::lock_guard lock(inboxMutex_);
  inbox_.push_back({false, action, {}});
  return {};
}

engine::Status IgtlRobotLink::sendTarget(const engine::Pose& target) {
  const RobotState s = state_.load();
  if (s != RobotState::inserting) {
    return engine::makeError("robot: targets are sent only while inserting, not while " + std::string(robotStateName(s)));
  }
  if (auto w = checkWorkspace(config_.limits, target); !w) return w;
  std::lock_guard lock(inboxMutex_);
  inbox_.push_back({true, RobotAction::connect, target});
  return {};
}

std::optional<engine::Pose> IgtlRobotLink::lastPose() const {
  std::lock_guard lock(poseMutex_);
  return lastPose_;
}

IgtlRobotLink::Counters IgtlRobotLink::counters() const {
  std::lock_guard lock(poseMutex_);
  return counters_;
}

std::vector<RobotEvent> IgtlRobotLink::pollEvents() {
  std::lock_guard lock(eventsMutex_);
  std::vector<RobotEvent> out(std::make_move_iterator(events_.begin()), std::make_move_iterator(events_.end()));
  events_.clear();
  return out;
}

void IgtlRobotLink::push(RobotEvent e) {
  std::lock_guard lock(eventsMutex_);
  pushLocked(std::move(e));
}

void IgtlRobotLink::setEventTap(std::function<void(const RobotEvent&)> tap) {
  std::lock_guard lock(eventsMutex_);
  tap_ = std::move(tap);
}

void IgtlRobotLink::pushLocked(RobotEvent e) {
  e.state = state_.load();
  if (e.time == 0) e.time = steadySeconds();
  if (tap_) tap_(e);
  if (events_.size() >= kMaxEvents) {
    // Nobody polls: the oldest go first, but never a state change (a fault must reach the GUI).
    const auto victim = std::find_if(events_.begin(), events_.end(),
                                     [](const RobotEvent& x) { return x.kind != RobotEventKind::stateChanged; });
    if (victim != events_.end()) {
      events_.erase(victim);
    } else {
      events_.pop_front();
    }
  }
  events_.push_back(std::move(e));
}

void IgtlRobotLink::setState(RobotState to, const std::string& why, double latency) {
  const RobotState from = state_.load();
  if (from == to) return;
  if (!robotTransitionAllowed(from, to)) {
    RobotEvent e;
    e.kind = RobotEventKind::error;
    e.text = "internal: no transition from " + std::string(robotStateName(from)) + " to " +
             std::string(robotStateName(to)) + " (" + why + ")";
    push(std::move(e));
    return;
  }
  poseSeqAtState_ = poseSeq_;
  if (robotMayMove(to) && !robotMayMove(from)) watchFrom_ = steadySeconds();
  RobotEvent e;
  e.kind = RobotEventKind::stateChanged;
  e.text = why;
  e.detectionLatency = latency;
  // The new state and its event become visible together: whoever reads state() and then pollEvents()
  // finds the event of the state it read (a GUI must never show FAULT without its reason).
  std::lock_guard lock(eventsMutex_);
  state_ = to;
  pushLocked(std::move(e));
}

double IgtlRobotLink::lastPoseAge(double now) const { return now - std::max(lastPoseAt_, watchFrom_); }

void IgtlRobotLink::clearPose() {
  {
    std::lock_guard lock(poseMutex_);
    lastPose_.reset();
  }
  lastPoseAt_ = 0;
  lastPoseStamp_ = 0;
}

void IgtlRobotLink::fault(const std::string& why, double latency) {
  if (state_.load() == RobotState::fault || state_.load() == RobotState::disconnected) return;
  pending_.clear();
  setState(RobotState::fault, why, latency);
  // Ask the robot to stop; on a dead link this fails, and the robot's own watchdog must act.
  if (channel_ && channel_->isOpen()) sendCommand(RobotAction::stop, "STOP", false);
}

bool IgtlRobotLink::sendCommand(RobotAction a, const std::string& command, bool expectAck) {
  const std::uint64_t id = nextId_++;
  IgtlString s{"CMD_" + std::to_string(id), command, 3};
  auto bytes = encodeString(s, igtlNow());
  if (!bytes || !channel_) return false;
  if (auto st = channel_->send(*bytes, sendTimeout()); !st) {
    RobotEvent e;
    e.kind = RobotEventKind::error;
    e.text = "robot: cannot send " + command + ": " + st.error();
    push(std::move(e));
    return false;
  }
  if (expectAck) pending_[id] = {a, command, steadySeconds()};
  return true;
}

void IgtlRobotLink::run() {
  engine::setThreadRole(engine::ThreadRole::io, "ns-robot-link");
  while (!quit_) {
    std::deque<Request> work;
    {
      std::lock_guard lock(inboxMutex_);
      work.swap(inbox_);
    }
    // A stop in the batch goes first: the targets queued before it are dropped, never sent after it
    // (each send may wait up to sendTimeout()).
    const auto isStop = [](const Request& r) {
      return !r.isTarget && (r.action == RobotAction::emergencyStop || r.action == RobotAction::stop ||
                             r.action == RobotAction::pause);
    };
    const auto lastStop = std::find_if(work.rbegin(), work.rend(), isStop);
    if (lastStop != work.rend()) {
      const auto stopAt = lastStop.base() - 1;
      work.erase(std::remove_if(work.begin(), stopAt, [](const Request& r) { return r.isTarget; }), stopAt);
    }
    for (const Request& r : work) handle(r);
    // A send that failed above closed the channel: that is a lost link too, whatever the state.
    if (channel_ && !channel_->isOpen()) linkLost(channel_->closeReason());
    if (channel_ && channel_->isOpen()) {
      // Wake up at the watchdog's deadline rather than up to a poll period after it.
      double wait = config_.pollPeriod;
      if (robotMayMove(state_.load())) {
        const double now = steadySeconds();
        wait = watchdog_->wait(now, lastPoseAge(now));
      }
      const auto messages = channel_->receive(wait);
      for (std::string& why : channel_->takeRejections()) {
        {
          std::lock_guard lock(poseMutex_);
          ++counters_.rejected;
        }
        RobotEvent e;
        e.kind = RobotEventKind::rejected;
        e.text = std::move(why);
        push(std::move(e));
      }
      for (const IgtlMessage& m : messages) handleMessage(m);
      if (!channel_->isOpen()) linkLost(channel_->closeReason());
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(config_.pollPeriod));
    }
    checkTimers();
    if (channel_ && !channel_->isOpen()) linkLost(channel_->closeReason());  // the watchdog's STOP failed
  }
  if (channel_ && channel_->isOpen() && robotMayMove(state_.load())) sendCommand(RobotAction::stop, "STOP", false);
  channel_.reset();
}

void IgtlRobotLink::handle(const Request& r) {
  if (r.isTarget) {
    handleTarget(r.target);
  } else {
    handleAction(r.action);
  }
}

void IgtlRobotLink::handleAction(RobotAction a) {
  const RobotState s = state_.load();
  if (!actionAllowed(s, a)) {
    RobotEvent e;
    e.kind = RobotEventKind::error;
    e.text = "robot: '" + std::string(robotActionName(a)) + "' dropped: the link is " + std::string(robotStateName(s)) + " now";
    push(std::move(e));
    return;
  }
  switch (a) {
    case RobotAction::connect: {
      auto c = IgtlChannel::connect(config_.host, config_.port, config_.connectTimeout,
                                    IgtlParserOptions{config_.maxBodySize});
      if (!c) {
        RobotEvent e;
        e.kind = RobotEventKind::error;
        e.text = "robot: " + c.error();
        push(std::move(e));
        return;
      }
      channel_ = std::move(c).value();
      clearPose();  // a pose from an earlier connection says nothing about this one
      setState(RobotState::connected, "connected to " + config_.host + ":" + std::to_string(config_.port));
      return;
    }
    case RobotAction::disconnect:
      // From ready the robot is powered and may move: tell it to stop before going away.
      if (robotMayMove(s) && channel_ && channel_->isOpen()) sendCommand(RobotAction::stop, "STOP", false);
      channel_.reset();
      pending_.clear();
      clearPose();
      setState(RobotState::disconnected, "disconnected by the user");
      return;
    case RobotAction::reset:
      pending_.clear();
      if (channel_ && channel_->isOpen()) {
        setState(RobotState::connected, "fault reset");
      } else {
        channel_.reset();
        clearPose();
        setState(RobotState::disconnected, "fault reset; the link is down");
      }
      return;
    case RobotAction::initialize:
    case RobotAction::start:
    case RobotAction::resume:
      sendCommand(a, commandName(a), true);
      return;
    case RobotAction::pause:
      // Setpoints stop at once; the ACK confirms the robot holds. A late ACK of an earlier command
      // (START, RESUME) must not move the link on any more.
      pending_.clear();
      if (sendCommand(a, commandName(a), true)) {
        setState(RobotState::paused, "paused by the user");
      } else {
        fault("could not send PAUSE to the robot", 0);
      }
      return;
    case RobotAction::stop:
      pending_.clear();
      if (sendCommand(a, commandName(a), true)) {
        setState(RobotState::stopped, "stopped by the user");
      } else {
        fault("could not send STOP to the robot", 0);
      }
      return;
    case RobotAction::emergencyStop:
      // Acknowledged like STOP: a missing or refused ACK is a fault (checkTimers, handleAck).
      pending_.clear();
      if (!sendCommand(a, commandName(a), true)) {
        fault("could not send EMERGENCY to the robot", 0);
        return;
      }
      if (s != RobotState::fault) setState(RobotState::stopped, "emergency stop");
      return;
  }
}

void IgtlRobotLink::handleTarget(const engine::Pose& target) {
  // Paused or stopped meanwhile, or the link went down: dropped.
  if (state_.load() != RobotState::inserting || !channel_ || !channel_->isOpen()) return;
  // The interval comes from the steady clock (a step of the wall clock must not credit a long one),
  // and the stamp follows it, so that the stamps stay monotonic and say the interval the clamp used.
  const double now = steadySeconds();
  const double elapsed = std::max(0.0, now - lastSentSteady_);
  const double stamp = lastSentStamp_ + elapsed;
  RobotLimits limits = config_.limits;
  const double dt = std::min(elapsed, limits.maxStepInterval);
  // The margin comes off the distance the interval allows, not off the speed.
  const double allowed = std::max(0.0, limits.maxSpeed * limits.safetyFactor * dt - kWireMargin);
  limits.maxSpeed = dt > 0 ? allowed / (limits.safetyFactor * dt) : limits.maxSpeed;
  const LimitedTarget lt = limitStep(limits, lastSent_, target, dt);
  // Every pose that goes out is checked, the clamped intermediate ones too.
  if (auto w = checkWorkspace(config_.limits, lt.pose); !w) {
    fault("setpoint not sent: " + w.error(), 0);
    return;
  }
  IgtlTransform t{config_.targetDevice, poseToMatrixMm(lt.pose), stamp};
  auto bytes = encodeTransform(t);
  if (!bytes) return;
  if (auto st = channel_->send(*bytes, sendTimeout()); !st) return;  // the closed link is handled by the loop
  lastSent_ = asOnTheWire(lt.pose);
  lastSentStamp_ = igtlSeconds(igtlTimestamp(stamp));  // as the robot reads it
  lastSentSteady_ = now;
  {
    std::lock_guard lock(poseMutex_);
    ++counters_.targetsSent;
    if (lt.clamped) ++counters_.targetsClamped;
  }
  RobotEvent e;
  e.kind = RobotEventKind::targetSent;
  e.requested = target;
  e.pose = lt.pose;
  e.clamped = lt.clamped;
  push(std::move(e));
}

void IgtlRobotLink::handleMessage(const IgtlMessage& m) {
  const std::string& type = m.header.type;
  // A message that cannot be read is skipped and reported; it is no sign of life.
  const auto reject = [&](std::string why) {
    {
      std::lock_guard lock(poseMutex_);
      ++counters_.rejected;
    }
    RobotEvent e;
    e.kind = RobotEventKind::rejected;
    e.text = type + " " + m.header.deviceName + ": " + std::move(why);
    push(std::move(e));
  };
  if (type == "TRANSFORM" && m.header.deviceName == config_.poseDevice) {
    auto t = decodeTransform(m);
    if (!t) return reject(t.error());
    // A rotation, within float32 rounding: anything else (a zero or sheared block) would be read as
    // some arbitrary orientation by the quaternion conversion.
    if (!isRotationMm(t->matrix)) {
      const Eigen::Matrix3d r = t->matrix.topLeftCorner<3, 3>();
      const double offOrthonormal = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      return reject("the pose's rotation part is not a rotation (|RᵀR − I| = " + std::to_string(offOrthonormal) +
                    ", det = " + std::to_string(r.determinant()) + ")");
    }
    const engine::Pose pose = poseFromMatrixMm(t->matrix);
    // Only a pose newer than the last one shows a live controller (a frozen one may re-send its last).
    if (t->timestamp > lastPoseStamp_) {
      lastPoseStamp_ = t->timestamp;
      lastPoseAt_ = m.receivedAt;
      ++poseSeq_;
    }
    {
      std::lock_guard lock(poseMutex_);
      lastPose_ = pose;
      ++counters_.poses;
    }
    RobotEvent e;
    e.kind = RobotEventKind::pose;
    e.pose = pose;
    e.time = m.receivedAt;
    push(std::move(e));
    if (config_.maxTrackingError > 0 && state_.load() == RobotState::inserting) {
      const double lag = (pose.position - lastSent_.position).norm();
      if (lag > config_.maxTrackingError) {
        fault("the robot does not follow: its pose is " + std::to_string(lag * 1e3) + " mm from the last setpoint (limit " +
                  std::to_string(config_.maxTrackingError * 1e3) + " mm)",
              0);
      }
    }
  } else if (type == "STRING" && m.header.deviceName.rfind("ACK_", 0) == 0) {
    auto s = decodeString(m);
    std::uint64_t id = 0;
    const std::string& d = m.header.deviceName;
    const auto [ptr, ec] = std::from_chars(d.data() + 4, d.data() + d.size(), id);
    if (!s) return reject(s.error());
    if (ec != std::errc() || ptr != d.data() + d.size()) return reject("an acknowledgement without a command number");
    handleAck(id, s->text);
  } else if (type == "STATUS") {
    auto st = decodeStatus(m);
    if (!st) return reject(st.error());
    RobotEvent e;
    e.kind = RobotEventKind::status;
    e.status = *st;
    push(std::move(e));
    const RobotState s = state_.load();
    const bool robotStopped = st->errorName == "EMERGENCY" || st->errorName == "FAULT";
    if (st->code != static_cast<std::uint16_t>(IgtlStatusCode::ok) ||
        (robotStopped && robotMayMove(s))) {
      fault("the robot reports " + st->errorName + " (code " + std::to_string(st->code) + "): " + st->text, 0);
    }
  }
}

void IgtlRobotLink::handleAck(std::uint64_t id, const std::string& text) {
  const auto it = pending_.find(id);
  if (it == pending_.end()) return;  // late or unknown: nothing waits for it any more
  const Pending p = it->second;
  pending_.erase(it);
  if (text != p.command) {
    const std::string why = "the robot refused " + p.command + ": " + text;
    if (p.action == RobotAction::stop || p.action == RobotAction::pause || p.action == RobotAction::emergencyStop) {
      fault(why, 0);
    } else {
      RobotEvent e;
      e.kind = RobotEventKind::error;
      e.text = "robot: " + why;
      push(std::move(e));
    }
    return;
  }
  RobotEvent e;
  e.kind = RobotEventKind::acknowledged;
  e.action = p.action;
  e.text = p.command;
  push(std::move(e));
  const RobotState s = state_.load();
  switch (p.action) {
    case RobotAction::initialize:
      if (s == RobotState::connected || s == RobotState::stopped) setState(RobotState::ready, "the robot is ready");
      break;
    case RobotAction::start:
    case RobotAction::resume:
      if ((p.action == RobotAction::start && s == RobotState::ready) ||
          (p.action == RobotAction::resume && s == RobotState::paused)) {
        // The first setpoint is limited from where the robot is now: a pose received since this
        // state began, inside the workspace; anything else is no place to start from.
        const auto pose = lastPose();
        if (!pose || poseSeq_ == poseSeqAtState_) {
          fault("no robot pose to start from", 0);
          break;
        }
        if (auto w = checkWorkspace(config_.limits, *pose); !w) {
          fault("the robot's pose is outside the workspace: " + w.error(), 0);
          break;
        }
        lastSent_ = asOnTheWire(*pose);
        lastSentStamp_ = igtlSeconds(igtlTimestamp(igtlNow()));
        lastSentSteady_ = steadySeconds();
        setState(RobotState::inserting, p.action == RobotAction::start ? "insertion started" : "insertion resumed");
      }
      break;
    default:
      break;
  }
}

void IgtlRobotLink::linkLost(const std::string& why) {
  const RobotState s = state_.load();
  const double now = steadySeconds();
  pending_.clear();
  const double latency = lastPoseAge(now);
  clearPose();  // whatever comes after, this pose is no reference any more
  if (robotMayMove(s)) {
    fault("link lost: " + why, latency);
  } else if (s == RobotState::connected || s == RobotState::stopped) {
    setState(RobotState::disconnected, "link lost: " + why);
  } else {
    RobotEvent e;
    e.kind = RobotEventKind::error;
    e.text = "robot: link lost: " + why;
    push(std::move(e));
  }
  channel_.reset();
}

void IgtlRobotLink::checkTimers() {
  const double now = steadySeconds();
  const RobotState s = state_.load();
  if (robotMayMove(s)) {
    const double age = lastPoseAge(now);
    if (std::optional<std::string> why = watchdog_->check(now, age, true)) {
      fault(*why, age);
      return;
    }
  } else {
    (void)watchdog_->check(now, 0, false);  // keeps its record of this worker's stalls
  }
  for (const auto& [id, p] : pending_) {
    if (now - p.sentAt > config_.ackTimeout) {
      const std::string why = "no ACK_" + std::to_string(id) + " for " + p.command + " within " +
                              std::to_string(static_cast<int>(config_.ackTimeout * 1e3)) + " ms";
      if (s == RobotState::disconnected || s == RobotState::fault) {
        pending_.clear();
      } else {
        fault(why, 0);
      }
      return;
    }
  }
}

}  // namespace needlesteer::io
