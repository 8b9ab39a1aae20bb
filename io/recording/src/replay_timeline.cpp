#include "needlesteer/io/recording/replay_timeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace needlesteer::io {

namespace {
double justAfter(double t) { return std::nextafter(t, std::numeric_limits<double>::infinity()); }
}  // namespace

engine::Result<ReplayTimeline> ReplayTimeline::open(const std::string& path) {
  auto reader = RecordingReader::open(path);
  if (!reader) return engine::makeError(reader.error());
  auto summary = reader->summary();
  if (!summary) return engine::makeError(summary.error());
  return ReplayTimeline(std::move(*reader), summary->duration);
}

ReplayTimeline::ReplayTimeline(RecordingReader reader, double duration)
    : reader_(std::move(reader)), duration_(std::max(0.0, duration)) {}

void ReplayTimeline::play() {
  if (atEnd_) {
    position_ = 0;
    atEnd_ = false;
  }
  playing_ = true;
}

engine::Status ReplayTimeline::setSpeed(double speed) {
  if (!(std::isfinite(speed) && speed > 0 && speed <= 100)) {
    return engine::makeError("replay speed must be in (0, 100], got " + std::to_string(speed));
  }
  speed_ = speed;
  return {};
}

engine::Result<RecordingSamples> ReplayTimeline::advance(double wallSeconds) {
  if (!playing_ || atEnd_ || !(std::isfinite(wallSeconds) && wallSeconds > 0)) return RecordingSamples{};
  const double target = position_ + wallSeconds * speed_;
  const bool end = target > duration_;
  auto out = reader_.samples(position_, end ? RecordingReader::kAll : target);
  if (!out) return out;
  position_ = end ? justAfter(duration_) : target;
  if (end) {
    atEnd_ = true;
    playing_ = false;
  }
  return out;
}

engine::Result<RecordingSamples> ReplayTimeline::step() {
  playing_ = false;
  auto next = reader_.firstTimeFrom(position_);
  if (!next) return engine::makeError(next.error());
  if (!*next) {
    atEnd_ = true;
    return RecordingSamples{};
  }
  const double t = **next;
  auto out = reader_.samples(t, justAfter(t));
  if (!out) return out;
  position_ = justAfter(t);
  auto after = reader_.firstTimeFrom(position_);
  if (after && !*after) atEnd_ = true;
  return out;
}

engine::Result<RecordingSnapshot> ReplayTimeline::seek(double time) {
  if (!std::isfinite(time)) return engine::makeError("cannot seek to a time that is not finite");
  const double t = std::clamp(time, 0.0, duration_);
  auto snap = reader_.snapshot(t);
  if (!snap) return snap;
  position_ = justAfter(t);
  atEnd_ = t >= duration_;
  return snap;
}

engine::Result<RecordingSnapshot> ReplayTimeline::stepBack() {
  playing_ = false;
  auto last = reader_.lastTimeBefore(position_);  // the last sample delivered
  if (!last) return engine::makeError(last.error());
  std::optional<double> previous;
  if (*last) {
    auto before = reader_.lastTimeBefore(**last);
    if (!before) return engine::makeError(before.error());
    previous = *before;
  }
  return seek(previous.value_or(0.0));
}

}  // namespace needlesteer::io
