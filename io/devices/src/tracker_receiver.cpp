#include "needlesteer/io/devices/tracker_receiver.hpp"

#include "needlesteer/engine/thread_role.hpp"

#include <cctype>
#include <limits>

namespace needlesteer::io {

std::optional<TransformName> parseTransformName(std::string_view name) {
  // The last "To" followed by a capital letter splits it: "ToolToTracker" → Tool, Tracker.
  for (std::size_t i = name.size(); i-- > 1;) {
    if (name[i - 1] == 'T' && name[i] == 'o' && i + 1 < name.size() &&
        std::isupper(static_cast<unsigned char>(name[i + 1])) && i - 1 > 0) {
      return TransformName{std::string(name.substr(0, i - 1)), std::string(name.substr(i + 1))};
    }
  }
  return std::nullopt;
}

engine::Result<std::unique_ptr<TrackerReceiver>> TrackerReceiver::start(const TrackerConfig& config) {
  if (!(config.staleAfter > 0) || !(config.pollPeriod > 0) || !(config.connectTimeout > 0) ||
      !(config.reconnectInterval > 0)) {
    return engine::makeError("tracker: stale-after, poll period and timeouts must be > 0");
  }
  if (config.port == 0) return engine::makeError("tracker: port must be 1 to 65535");
  if (config.frame.empty()) return engine::makeError("tracker: the frame name must not be empty");
  std::unique_ptr<TrackerReceiver> t(new TrackerReceiver(config));
  t->worker_ = std::thread([p = t.get()] { p->run(); });
  return t;
}

TrackerReceiver::~TrackerReceiver() {
  quit_ = true;
  if (worker_.joinable()) worker_.join();
}

void TrackerReceiver::run() {
  engine::setThreadRole(engine::ThreadRole::io, "ns-tracker");
  std::unique_ptr<IgtlChannel> channel;
  double nextAttempt = 0;
  while (!quit_) {
    if (!channel || !channel->isOpen()) {
      if (channel) {
        std::lock_guard lock(mutex_);
        health_.connected = false;
        health_.lastError = "link lost: " + channel->closeReason();
        channel.reset();
      }
      if (steadySeconds() < nextAttempt) {
        std::this_thread::sleep_for(std::chrono::duration<double>(config_.pollPeriod));
        continue;
      }
      nextAttempt = steadySeconds() + config_.reconnectInterval;
      auto c = IgtlChannel::connect(config_.host, config_.port, config_.connectTimeout,
                                    IgtlParserOptions{config_.maxBodySize});
      std::lock_guard lock(mutex_);
      if (!c) {
        health_.lastError = "tracker: " + c.error();
        continue;
      }
      channel = std::move(c).value();
      health_.connected = true;
      continue;
    }
    const auto messages = channel->receive(config_.pollPeriod);
    const auto rejected = channel->takeRejections();
    {
      std::lock_guard lock(mutex_);
      health_.rejected += rejected.size();
      if (!rejected.empty()) health_.lastError = rejected.back();
    }
    for (const IgtlMessage& m : messages) handle(m);
  }
}

void TrackerReceiver::observe(const std::string& name, const engine::Vec3& mm, double receivedAt, double timestamp) {
  MarkerObservation& o = markers_[name];
  o.name = name;
  o.position = mm * 1e-3;
  o.receivedAt = receivedAt;
  o.timestamp = timestamp;
  newest_ = std::max(newest_, receivedAt);
}

void TrackerReceiver::handle(const IgtlMessage& m) {
  std::lock_guard lock(mutex_);
  ++health_.messages;
  const std::string& type = m.header.type;
  auto bad = [&](const std::string& why) {
    ++health_.rejected;
    health_.lastError = why;
  };
  if (type == "POINT") {
    auto p = decodePoints(m);
    if (!p) return bad(p.error());
    for (const IgtlPoint& q : p->points) observe(q.name, q.position, m.receivedAt, p->timestamp);
  } else if (type == "TRANSFORM") {
    const auto name = parseTransformName(m.header.deviceName);
    if (!name || name->to != config_.frame) {
      ++health_.ignored;
      return;
    }
    auto t = decodeTransform(m);
    if (!t) return bad(t.error());
    observe(name->from, t->matrix.topRightCorner<3, 1>(), m.receivedAt, t->timestamp);
  } else if (type == "TDATA") {
    auto d = decodeTrackingData(m);
    if (!d) return bad(d.error());
    for (const IgtlTrackingItem& item : d->items) {
      const auto name = parseTransformName(item.name);
      if (name && name->to != config_.frame) {
        ++health_.ignored;
        continue;
      }
      observe(name ? name->from : item.name, item.matrix.topRightCorner<3, 1>(), m.receivedAt, d->timestamp);
    }
  } else {
    ++health_.ignored;
  }
}

std::vector<MarkerObservation> TrackerReceiver::latest() const {
  std::lock_guard lock(mutex_);
  std::vector<MarkerObservation> out;
  for (const auto& [name, o] : markers_) out.push_back(o);
  return out;
}

std::optional<MarkerObservation> TrackerReceiver::marker(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = markers_.find(name);
  if (it == markers_.end()) return std::nullopt;
  return it->second;
}

TrackerHealth TrackerReceiver::health() const {
  std::lock_guard lock(mutex_);
  TrackerHealth h = health_;
  h.age = newest_ < 0 ? std::numeric_limits<double>::infinity() : steadySeconds() - newest_;
  h.stale = !(h.age <= config_.staleAfter);
  return h;
}

std::vector<std::string> TrackerReceiver::staleMarkers() const {
  std::lock_guard lock(mutex_);
  const double now = steadySeconds();
  std::vector<std::string> out;
  for (const auto& [name, o] : markers_) {
    if (now - o.receivedAt > config_.staleAfter) out.push_back(name);
  }
  return out;
}

}  // namespace needlesteer::io
