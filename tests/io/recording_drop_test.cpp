// Recording writer under load and failure: a full queue drops video frames (never the other samples) and
// counts them, a blocked database rolls back and counts its batch, and unencodable frames are dropped.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"
#include "recording_test_support.hpp"
#include "temp_dir.hpp"

namespace needlesteer::io {
namespace {

// Random pixels: JPEG cannot compress them much, so each frame is large.
CameraFrame noiseFrame(int w, int h, unsigned seed) {
  CameraFrame f(w, h);
  for (auto& b : f.bgr) {
    seed = seed * 1664525u + 1013904223u;  // LCG (Numerical Recipes)
    b = static_cast<std::uint8_t>(seed >> 24);
  }
  return f;
}

std::size_t droppedEventSum(const RecordingSamples& all) {
  std::size_t sum = 0;
  for (const auto& e : all.events)
    if (e.kind == "dropped") sum += static_cast<std::size_t>(std::stoul(e.message));
  return sum;
}

TEST(Recording, FullQueueDropsVideoFramesAndCountsThem) {
  test::TempDir dir("recording_cap");
  const std::string path = (dir / "cap.nsrec").string();
  const CameraFrame big = noiseFrame(320, 320, 1);
  RecordingWriterOptions options;
  options.maxQueueBytes = 64 * 1024;
  // The premise, from OpenCV: one such frame as JPEG is over the cap, so none can ever be queued.
  ASSERT_GT(encodeJpeg(big).size(), options.maxQueueBytes);
  SimulationStateSample huge;  // 3 x 3000 doubles = 72 KB, also over the cap
  huge.needleNodes = Eigen::Matrix3Xd::Random(3, 3000);
  std::size_t dropped = 0;
  {
    auto writer = RecordingWriter::create(path, {}, options);
    ASSERT_TRUE(writer) << writer.error();
    auto& w = **writer;
    for (int i = 0; i < 40; ++i) {
      w.add(EventSample{i * 1e-3, "note", std::to_string(i)});
      w.add(VideoFrameSample{i * 1e-3, "top", i, big, ""});
    }
    w.add(huge);
    ASSERT_TRUE(w.close()) << w.status().error();
    dropped = w.dropped();
  }
  EXPECT_EQ(dropped, 41u);
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  EXPECT_TRUE(all->frames.empty());
  EXPECT_TRUE(all->simulationStates.empty());
  std::vector<std::string> notes;
  for (const auto& e : all->events) {
    if (e.kind == "note") notes.push_back(e.message);
    if (e.kind == "dropped") {
      EXPECT_NE(e.message.find("queue was full"), std::string::npos) << e.message;
    }
  }
  ASSERT_EQ(notes.size(), 40u);
  for (int i = 0; i < 40; ++i) EXPECT_EQ(notes[static_cast<std::size_t>(i)], std::to_string(i));
  EXPECT_EQ(droppedEventSum(*all), 41u);
  auto summary = reader->summary();
  ASSERT_TRUE(summary) << summary.error();
  EXPECT_EQ(summary->dropped, 41u);
}

// A sample dropped while the writer thread writes a batch (its lock released), then the close: the
// last "dropped" event must still be written. Each run queues 3000 events, waits until the writer has
// taken them (commits every millisecond), drops a sample over the cap while they are written, closes.
TEST(Recording, ADropDuringTheLastWriteIsReportedWhenClosing) {
  test::TempDir dir("recording_drop_close");
  RecordingWriterOptions options;
  options.maxQueueBytes = 4 << 20;  // 3000 events fit (about 0.4 KB each)
  options.commitInterval = std::chrono::milliseconds(1);
  SimulationStateSample huge;  // 3 x 200000 doubles = 4.8 MB, over the cap
  huge.needleNodes = Eigen::Matrix3Xd::Random(3, 200000);
  for (int run = 0; run < 10; ++run) {
    const std::string path = (dir / ("run" + std::to_string(run) + ".nsrec")).string();
    std::size_t dropped = 0;
    {
      auto writer = RecordingWriter::create(path, {}, options);
      ASSERT_TRUE(writer) << writer.error();
      auto& w = **writer;
      for (int i = 0; i < 3000; ++i) w.add(EventSample{i * 1e-3, "note", "n"});
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
      w.add(huge);
      ASSERT_TRUE(w.close()) << w.status().error();
      dropped = w.dropped();
    }
    ASSERT_EQ(dropped, 1u);
    auto reader = RecordingReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    auto all = reader->samples();
    ASSERT_TRUE(all) << all.error();
    ASSERT_EQ(all->events.size(), 3001u) << "run " << run;
    ASSERT_EQ(droppedEventSum(*all), 1u) << "run " << run;
  }
}

TEST(Recording, FullQueueMakesRoomByDroppingQueuedFrames) {
  test::TempDir dir("recording_evict");
  const std::string path = (dir / "evict.nsrec").string();
  RecordingWriterOptions options;
  options.maxQueueBytes = 1 << 20;
  options.commitInterval = std::chrono::milliseconds(100);
  std::vector<CameraFrame> frames;
  std::size_t frameBytes = 0;
  for (unsigned i = 0; i < 10; ++i) {
    frames.push_back(noiseFrame(160, 120, i + 1));
    frameBytes += encodeJpeg(frames.back()).size();
  }
  SimulationStateSample sim;  // 3 x 40000 doubles = 960 KB: alone under the cap, with the frames over it
  sim.needleNodes = Eigen::Matrix3Xd::Random(3, 40000);
  ASSERT_LT(frameBytes, options.maxQueueBytes);
  ASSERT_GT(frameBytes + 960000u, options.maxQueueBytes);
  std::size_t dropped = 0;
  {
    auto writer = RecordingWriter::create(path, {}, options);
    ASSERT_TRUE(writer) << writer.error();
    for (int i = 0; i < 10; ++i)
      (*writer)->add(VideoFrameSample{i * 1e-3, "top", i, frames[static_cast<std::size_t>(i)], ""});
    (*writer)->add(sim);
    ASSERT_TRUE((*writer)->close()) << (*writer)->status().error();
    dropped = (*writer)->dropped();
  }
  // Whether the writer had taken the frames yet or not, the simulation state is kept: queued frames,
  // never it, make room. Every frame is either in the file or counted.
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  ASSERT_EQ(all->simulationStates.size(), 1u);
  EXPECT_EQ(all->simulationStates[0].needleNodes, sim.needleNodes);
  EXPECT_EQ(all->frames.size() + dropped, 10u);
  EXPECT_EQ(droppedEventSum(*all), dropped);
  for (std::size_t i = 1; i < all->frames.size(); ++i)
    EXPECT_LT(all->frames[i - 1].frameIndex, all->frames[i].frameIndex);
  std::cout << "[          ] " << dropped << " of 10 queued frames dropped to make room\n";
}

TEST(Recording, BlockedDatabaseGivesAnErrorAndCountsTheRolledBackBatch) {
  test::TempDir dir("recording_blocked");
  const std::string path = (dir / "blocked.nsrec").string();
  auto writer = RecordingWriter::create(path, {});
  ASSERT_TRUE(writer) << writer.error();
  auto& w = **writer;
  // Another connection holds the write lock: the writer's inserts fail (SQLITE_BUSY after its timeout).
  sqlite3* blocker = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &blocker), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(blocker, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  for (int i = 0; i < 10; ++i) w.add(EventSample{i * 1e-3, "note", "n"});
  const auto flushed = w.flush();
  EXPECT_FALSE(flushed);
  if (!flushed) {
    EXPECT_NE(flushed.error().find(path), std::string::npos) << flushed.error();
  }
  EXPECT_EQ(w.dropped(), 10u);  // the rolled-back batch
  w.add(EventSample{0.02, "note", "after the error"});
  EXPECT_EQ(w.dropped(), 11u);
  sqlite3_exec(blocker, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(blocker);
  EXPECT_FALSE(w.close());
  EXPECT_EQ(sqliteText(path, "SELECT count(*) FROM events"), "0");
}

TEST(Recording, FramesThatCannotBeEncodedAreDroppedWithTheirReason) {
  test::TempDir dir("recording_badframe");
  const std::string path = (dir / "badframe.nsrec").string();
  CameraFrame mismatched;  // says 10 x 10 but has no pixels
  mismatched.width = 10;
  mismatched.height = 10;
  const CameraFrame tooWide(70000, 1);  // over JPEG's 65535 pixels a side (ITU-T T.81); OpenCV throws
  {
    auto writer = RecordingWriter::create(path, {});
    ASSERT_TRUE(writer) << writer.error();
    auto& w = **writer;
    w.add(VideoFrameSample{0.001, "top", 5, mismatched, ""});
    w.add(VideoFrameSample{0.002, "wide", 7, tooWide, ""});
    w.add(VideoFrameSample{0.003, "top", 8, gradientFrame(32, 24), ""});
    ASSERT_TRUE(w.close()) << w.status().error();
    EXPECT_EQ(w.dropped(), 2u);
  }
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  ASSERT_EQ(all->frames.size(), 1u);
  EXPECT_EQ(all->frames[0].frameIndex, 8);
  std::string messages;
  for (const auto& e : all->events)
    if (e.kind == "dropped") messages += e.message + "\n";
  EXPECT_EQ(droppedEventSum(*all), 2u);
  EXPECT_NE(messages.find("frame 5 of camera 'top': 0 bytes of pixels for 10 x 10"), std::string::npos)
      << messages;
  EXPECT_NE(messages.find("frame 7 of camera 'wide'"), std::string::npos) << messages;
  std::cout << "[          ] " << messages;
}

}  // namespace
}  // namespace needlesteer::io
