// ReplayTimeline: play, pause, speed, step, seek and step back over a recording whose sample times
// are exact binary fractions (k / 64 s), so every span boundary is exact.
#include <gtest/gtest.h>

#include <cmath>

#include "needlesteer/io/recording/recording_writer.hpp"
#include "needlesteer/io/recording/replay_timeline.hpp"
#include "temp_dir.hpp"

namespace needlesteer::io {
namespace {

constexpr double kTick = 1.0 / 64;

std::vector<int> commandsOf(const RecordingSamples& s) {
  std::vector<int> out;
  for (const auto& c : s.commands) out.push_back(c.command);
  return out;
}

TEST(ReplayTimeline, PlaysPausesStepsAndSeeksInRecordingTime) {
  test::TempDir dir("replay_timeline");
  const std::string path = (dir / "r.nsrec").string();
  {
    auto writer = RecordingWriter::create(path, {});
    ASSERT_TRUE(writer) << writer.error();
    for (int k = 0; k < 10; ++k) (*writer)->add(RobotCommandSample{k * kTick, k, std::nullopt, {}});
    (*writer)->add(EventSample{10 * kTick, "status", "reached"});
    ASSERT_TRUE((*writer)->close());
  }
  auto opened = ReplayTimeline::open(path);
  ASSERT_TRUE(opened) << opened.error();
  ReplayTimeline& tl = *opened;
  EXPECT_EQ(tl.duration(), 10 * kTick);
  auto idle = tl.advance(1.0);
  ASSERT_TRUE(idle);
  EXPECT_TRUE(idle->commands.empty());  // not playing yet

  tl.play();
  ASSERT_TRUE(tl.setSpeed(2.0));
  auto first = tl.advance(kTick);  // two ticks of recording time: [0, 2/64)
  ASSERT_TRUE(first) << first.error();
  EXPECT_EQ(commandsOf(*first), (std::vector<int>{0, 1}));
  EXPECT_EQ(tl.position(), 2 * kTick);

  tl.pause();
  auto paused = tl.advance(1.0);
  ASSERT_TRUE(paused);
  EXPECT_TRUE(paused->commands.empty());
  EXPECT_EQ(tl.position(), 2 * kTick);

  auto stepped = tl.step();
  ASSERT_TRUE(stepped);
  EXPECT_EQ(commandsOf(*stepped), (std::vector<int>{2}));

  auto snap = tl.seek(5.5 * kTick);
  ASSERT_TRUE(snap) << snap.error();
  ASSERT_TRUE(snap->command);
  EXPECT_EQ(snap->command->command, 5);
  tl.play();
  ASSERT_TRUE(tl.setSpeed(1.0));
  auto next = tl.advance(kTick);  // (5.5/64, 6.5/64)
  ASSERT_TRUE(next);
  EXPECT_EQ(commandsOf(*next), (std::vector<int>{6}));

  auto back = tl.stepBack();  // the last delivered is 6, so back to 5
  ASSERT_TRUE(back);
  ASSERT_TRUE(back->command);
  EXPECT_EQ(back->command->command, 5);
  EXPECT_FALSE(tl.playing());

  tl.play();
  ASSERT_TRUE(tl.setSpeed(100.0));
  auto rest = tl.advance(1.0);
  ASSERT_TRUE(rest);
  EXPECT_EQ(commandsOf(*rest), (std::vector<int>{6, 7, 8, 9}));
  ASSERT_EQ(rest->events.size(), 1u);
  EXPECT_EQ(rest->events[0].message, "reached");
  EXPECT_TRUE(tl.atEnd());
  EXPECT_FALSE(tl.playing());

  EXPECT_FALSE(tl.setSpeed(0.0));
  EXPECT_FALSE(tl.setSpeed(std::nan("")));
  EXPECT_FALSE(tl.seek(std::nan("")));
  tl.play();  // from the end: starts again
  ASSERT_TRUE(tl.setSpeed(1.0));
  auto again = tl.advance(0.5 * kTick);
  ASSERT_TRUE(again);
  EXPECT_EQ(commandsOf(*again), (std::vector<int>{0}));
}

TEST(ReplayTimeline, MissingRecordingIsAnErrorNamingIt) {
  auto tl = ReplayTimeline::open("/nonexistent/session.nsrec");
  ASSERT_FALSE(tl);
  EXPECT_NE(tl.error().find("/nonexistent/session.nsrec"), std::string::npos);
}

}  // namespace
}  // namespace needlesteer::io
