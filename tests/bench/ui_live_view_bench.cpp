// The Guide step's 3D view: one live frame (the deformed foam coloured by von Mises stress, the needle,
// the path and the target moved in place, then rendered) on the paper's plant mesh, 2592 tetrahedra.
// Needs a display: run under xvfb-run (software OpenGL there: a lower bound for a workstation's GPU).
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <thread>

#include "needlesteer/io/guidance/guidance_session.hpp"
#include "needlesteer/ui/scene_view.hpp"

namespace {

using namespace needlesteer;

// Two real frames of a short live session: an update alternates between them, so VTK re-executes its
// pipeline from changed points and values each time, as it does live.
struct Frames {
  engine::TetMesh mesh;
  std::vector<io::GuidanceFrame> frames;
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    io::GuidanceOptions o;
    o.scenario.maxCommands = 120;
    o.frameRate = 1000;
    auto s = io::GuidanceSession::start(o);
    if (!s) return out;
    out.mesh = (*s)->restMesh();
    while ((*s)->state() != io::GuidanceState::finished || out.frames.size() < 2) {
      if (auto fr = (*s)->takeFrame()) out.frames.push_back(std::move(*fr));
      if ((*s)->state() == io::GuidanceState::finished && !(*s)->takeFrame()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    (*s)->wait(std::chrono::seconds(60));
    return out;
  }();
  return f;
}

void BM_LiveFrame(benchmark::State& state) {
  const Frames& f = frames();
  if (f.frames.size() < 2) {
    state.SkipWithError("the live session gave fewer than two frames");
    return;
  }
  ui::SceneView view;
  view.resize(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) * 3 / 4);
  view.show();
  QApplication::processEvents();
  double scale = 0;
  for (const auto& fr : f.frames)
    for (double v : fr.vonMises) scale = std::max(scale, v);
  std::size_t i = 0;
  for (auto _ : state) {
    const io::GuidanceFrame& fr = f.frames[i++ % f.frames.size()];
    view.showLiveState(f.mesh, fr.tissue, fr.vonMises, scale, fr.needle, fr.trajectory, fr.target);
    QApplication::processEvents();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LiveFrame)->Arg(480)->Arg(800)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
