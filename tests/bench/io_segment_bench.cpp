// Segmentation and meshing speed (issue 5's targets: segmentation of a 512 × 512 × 300 CT ≤ 10 s, a
// 20k-tetrahedron mesh ≤ 30 s): the demo phantom placed in a 512 × 512 × 300 field of noisy air, and CGAL
// meshes of the phantom's labels at 2.5k, 20k and 50k target elements.
#include <benchmark/benchmark.h>

#include <random>

#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/imaging/phantom.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"

using namespace needlesteer::io;

namespace {

const Phantom& phantom() {
  static const Phantom p = makePhantom();
  return p;
}

const Volume& bigCt() {
  static const Volume v = [] {
    const Volume& ph = phantom().volume;
    Volume big;
    big.size = {512, 512, 300};
    big.spacing = ph.spacing;
    big.origin = ph.origin;
    big.modality = "CT";
    big.voxels.resize(static_cast<std::size_t>(512) * 512 * 300);
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(-1000.0, 20.0);
    for (auto& x : big.voxels) x = static_cast<Voxel>(std::max(-1024.0, noise(rng)));
    for (int k = 0; k < ph.size[2]; ++k)
      for (int j = 0; j < ph.size[1]; ++j)
        for (int i = 0; i < ph.size[0]; ++i) big.at(i + 100, j + 100, k + 100) = ph.at(i, j, k);
    return big;
  }();
  return v;
}

void BM_Segment512x512x300(benchmark::State& state) {
  const Volume& v = bigCt();
  for (auto _ : state) {
    auto s = segment(v);
    if (!s) state.SkipWithError(s.error().c_str());
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Segment512x512x300)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SegmentPhantom(benchmark::State& state) {
  for (auto _ : state) {
    auto s = segment(phantom().volume);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SegmentPhantom)->Unit(benchmark::kMillisecond);

void BM_MeshPhantomCgal(benchmark::State& state) {
  static const Segmentation seg = segment(phantom().volume).value();
  TetMeshingOptions o;
  o.targetTets = static_cast<int>(state.range(0));
  int tets = 0;
  for (auto _ : state) {
    auto m = meshLabelImage(seg.labels, o);
    if (!m) {
      state.SkipWithError(m.error().c_str());
      break;
    }
    tets = m->mesh.tetCount();
  }
  state.counters["tets"] = tets;
}
BENCHMARK(BM_MeshPhantomCgal)->Arg(2500)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);

}  // namespace
