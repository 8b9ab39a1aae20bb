#pragma once
// ReplayTimeline: plays a recording back as the live session produced it, for the replay views (which
// feed these samples to the same panels as live data). No GUI and no clock of its own: the caller
// (a timer) says how much wall time passed, and gets the samples recorded in that span of recording time.
//
// Position p means: every sample with t < p has been delivered. play/pause/speed; advance(dt) moves p
// by dt × speed while playing and returns the samples in [p_old, p_new) (the last span includes the
// final sample, and playing stops there); step() delivers the samples of the next time at which
// anything was recorded; seek(t) returns the latest sample of each kind at or before t and continues
// after it; stepBack() seeks to the time of the sample before the last one delivered.
#include <string>

#include "needlesteer/io/recording/recording_reader.hpp"

namespace needlesteer::io {

class ReplayTimeline {
 public:
  static engine::Result<ReplayTimeline> open(const std::string& path);
  explicit ReplayTimeline(RecordingReader reader, double duration);

  const RecordingReader& reader() const { return reader_; }
  double duration() const { return duration_; }
  double position() const { return position_; }
  bool playing() const { return playing_; }
  bool atEnd() const { return atEnd_; }
  double speed() const { return speed_; }

  void play();
  void pause() { playing_ = false; }
  // Speed factor in (0, 100]; an error names the bad value.
  engine::Status setSpeed(double speed);

  engine::Result<RecordingSamples> advance(double wallSeconds);
  engine::Result<RecordingSamples> step();
  engine::Result<RecordingSnapshot> seek(double time);
  engine::Result<RecordingSnapshot> stepBack();

 private:
  RecordingReader reader_;
  double duration_ = 0;
  double position_ = 0;
  double speed_ = 1.0;
  bool playing_ = false;
  bool atEnd_ = false;
};

}  // namespace needlesteer::io
