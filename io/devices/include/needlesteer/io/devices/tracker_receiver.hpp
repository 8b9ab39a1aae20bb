#pragma once
// Marker observations from a tracker over OpenIGTLink (issue 7), as a client of the tracker's server
// (PLUS, or the simulated robot's holder markers): POINT (each point a marker), TRANSFORM and TDATA
// with PLUS-style names `<Marker>To<Frame>` (e.g. Marker3ToTracker: its translation is the marker).
// A worker thread receives (and reconnects after a loss); callers read the newest observation of each
// marker and the tracking health. Data older than staleAfter is stale: the guidance pauses on it.
// Positions in metres (the wire carries millimetres).
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/types.hpp"
#include "needlesteer/io/devices/igtl_channel.hpp"

namespace needlesteer::io {

struct TransformName {
  std::string from, to;
};
// "Marker3ToTracker" → {Marker3, Tracker}; none unless the name is <From>To<To> with both parts
// non-empty and <To> starting with a capital letter (as PLUS writes them).
std::optional<TransformName> parseTransformName(std::string_view name);

struct TrackerConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 18944;
  std::string frame = "Tracker";  // TRANSFORM/TDATA count when named <Marker>To<frame>
  double staleAfter = 0.2;        // s
  double pollPeriod = 0.005;      // s
  double connectTimeout = 2.0;    // s
  double reconnectInterval = 1.0; // s between connection attempts
  std::uint64_t maxBodySize = 16u << 20;
};

struct MarkerObservation {
  std::string name;
  engine::Vec3 position = engine::Vec3::Zero();  // m, in the tracker's frame
  double receivedAt = 0;  // steady clock [s] (steadySeconds())
  double timestamp = 0;   // the sender's [s since 1970]
};

struct TrackerHealth {
  bool connected = false;
  bool stale = true;      // nothing yet, or the newest observation is older than staleAfter
  double age = 0;         // s since the newest observation (infinite when none)
  std::uint64_t messages = 0, rejected = 0, ignored = 0;
  std::string lastError;
};

class TrackerReceiver {
 public:
  static engine::Result<std::unique_ptr<TrackerReceiver>> start(const TrackerConfig& config);
  ~TrackerReceiver();
  TrackerReceiver(const TrackerReceiver&) = delete;
  TrackerReceiver& operator=(const TrackerReceiver&) = delete;

  std::vector<MarkerObservation> latest() const;  // by name
  std::optional<MarkerObservation> marker(const std::string& name) const;
  TrackerHealth health() const;
  // Names of the markers whose newest observation is older than staleAfter.
  std::vector<std::string> staleMarkers() const;

 private:
  explicit TrackerReceiver(const TrackerConfig& config) : config_(config) {}
  void run();
  void handle(const IgtlMessage& m);
  void observe(const std::string& name, const engine::Vec3& positionMm, double receivedAt, double timestamp);

  const TrackerConfig config_;
  std::atomic<bool> quit_{false};
  mutable std::mutex mutex_;
  std::map<std::string, MarkerObservation> markers_;
  TrackerHealth health_;
  double newest_ = -1;
  std::thread worker_;
};

}  // namespace needlesteer::io
