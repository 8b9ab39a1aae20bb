// Opening a recording in Replay: its tip-error plot reads the controller states of the whole session
// (ReplayPanel::openRecording). The recording is 60 s of guidance as GuidanceSession writes it: 94
// commands/s with their controller states, a simulation state every 5 commands, and two cameras at
// 30 frames/s kept as 640 × 480 JPEG. Reading everything against reading the controller states only.
// Generated once into the temporary directory.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"

namespace fs = std::filesystem;
using namespace needlesteer;
using namespace needlesteer::io;

namespace {

const fs::path kFile = fs::temp_directory_path() / "needlesteer_bench_replay_60s_v2.nsrec";

void writeRecording() {
  if (fs::exists(kFile)) return;
  RecordingWriterOptions options;
  options.maxQueueBytes = std::size_t{1} << 30;  // nothing dropped: the file must hold the whole session
  auto w = RecordingWriter::create(kFile.string(), {}, options);
  if (!w) throw std::runtime_error(w.error());
  CameraFrame frame(640, 480);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      std::uint8_t* p = frame.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x / 3);
      p[1] = static_cast<std::uint8_t>(y / 2);
      p[2] = static_cast<std::uint8_t>(((x / 8 + y / 8) % 2) * 60 + 40);  // a checkerboard: edges to encode
    }
  const int commands = 60 * 94;
  for (int k = 0; k < commands; ++k) {
    const double t = k / 94.0;
    ControllerStateSample c;
    c.time = t;
    c.command = k;
    c.error = engine::Vec4(1e-4, 2e-4, 3e-4, 4e-4);
    c.jacobian = engine::Jacobian4x6::Constant(0.5);
    c.tipError = 2e-4 * std::sin(t);
    c.depth = 0.08 * k / commands;
    (*w)->add(c);
    if (k % 5 == 0) {
      SimulationStateSample s;
      s.time = t;
      s.command = k;
      s.needleNodes = Eigen::Matrix3Xd::Random(3, 21);
      s.tissueDisplacements = Eigen::Matrix3Xd::Random(3, 700) * 1e-3;
      (*w)->add(std::move(s));
    }
  }
  for (int i = 0; i < 60 * 30; ++i)
    for (const char* camera : {"top", "front"}) (*w)->add(VideoFrameSample{i / 30.0, camera, i, frame, ""});
  if (auto s = (*w)->close(); !s) throw std::runtime_error(s.error());
}

void readPlot(benchmark::State& state, unsigned kinds) {
  writeRecording();
  auto reader = RecordingReader::open(kFile.string());
  if (!reader) {
    state.SkipWithError(reader.error().c_str());
    return;
  }
  std::size_t states = 0;
  for (auto _ : state) {
    auto all = reader->samples(-RecordingReader::kAll, RecordingReader::kAll, kinds);
    if (!all) {
      state.SkipWithError(all.error().c_str());
      return;
    }
    states = all->controllerStates.size();
    benchmark::DoNotOptimize(all->controllerStates.data());
  }
  state.counters["controller_states"] = static_cast<double>(states);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(kFile)) / 1e6;
}

void BM_ReplayPlotReadEverything(benchmark::State& state) { readPlot(state, kAllKinds); }
void BM_ReplayPlotReadControllerStates(benchmark::State& state) { readPlot(state, kControllerStates); }

}  // namespace

BENCHMARK(BM_ReplayPlotReadEverything)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayPlotReadControllerStates)->Unit(benchmark::kMillisecond);
