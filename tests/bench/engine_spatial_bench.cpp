// Mesh queries on the foam block (120 x 60 x 10 mm): the scans of mesh_queries.hpp against the spatial
// indices, on the paper's mesh (24 x 6 x 3 cells, 2592 tets) and a real-size one (48 x 12 x 6, 20 736),
// in a deformed configuration; and the refit that the loop pays when the tissue has moved.
#include <benchmark/benchmark.h>

#include <random>

#include "needlesteer/engine/spatial_index.hpp"
#include "needlesteer/engine/tet_mesh.hpp"

namespace ne = needlesteer::engine;

namespace {

struct Foam {
  explicit Foam(int scale)
      : mesh(ne::makeBoxTetMesh(ne::Vec3(0.120, 0.060, 0.010), {24 * scale, 6 * scale, 3 * scale})),
        surface(mesh.surfaceTriangles()) {
    // Bent and twisted, as in engine_tetra_bench.cpp.
    x.resize(3, mesh.nodeCount());
    for (int n = 0; n < mesh.nodeCount(); ++n) {
      const ne::Vec3& p = mesh.nodes[static_cast<size_t>(n)];
      x.col(n) = Eigen::AngleAxisd(3.0 * p.x(), ne::Vec3::UnitZ()) * p + ne::Vec3(0, 0, 2.0 * p.x() * p.x());
    }
    // Query points: the needle's, inside the foam (images of random rest points).
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 256; ++i) {
      const ne::Vec3 p(0.120 * u(rng), 0.060 * u(rng), 0.010 * u(rng));
      points.push_back(Eigen::AngleAxisd(3.0 * p.x(), ne::Vec3::UnitZ()) * p +
                       ne::Vec3(0, 0, 2.0 * p.x() * p.x()));
    }
  }
  const ne::Vec3& point(size_t i) const { return points[i % points.size()]; }

  ne::TetMesh mesh;
  std::vector<std::array<int, 3>> surface;
  Eigen::Matrix3Xd x;
  std::vector<ne::Vec3> points;
};

void BM_LocatePointScan(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ne::locatePoint(f.mesh.tets, f.x, f.point(i++), 1e-6));
  state.counters["tets"] = f.mesh.tetCount();
}
BENCHMARK(BM_LocatePointScan)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_LocatePointIndexed(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  const ne::TetLocator index(f.mesh.tets, f.x);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(index.locate(f.x, f.point(i++), 1e-6));
  state.counters["tets"] = f.mesh.tetCount();
}
BENCHMARK(BM_LocatePointIndexed)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_ClosestSurfaceScan(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ne::closestSurfacePoint(f.surface, f.x, f.point(i++)));
  state.counters["triangles"] = static_cast<double>(f.surface.size());
}
BENCHMARK(BM_ClosestSurfaceScan)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_ClosestSurfaceIndexed(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  const ne::SurfaceLocator index(f.surface, f.x);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(index.closest(f.x, f.point(i++)));
  state.counters["triangles"] = static_cast<double>(f.surface.size());
}
BENCHMARK(BM_ClosestSurfaceIndexed)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// What a query costs when the tissue moved since the last one: refit, then query.
void BM_TetRefit(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  ne::TetLocator index(f.mesh.tets, f.mesh.restPositions());
  for (auto _ : state) {
    index.refit(f.x);
    benchmark::DoNotOptimize(index.tree().nodes().data());
  }
  state.counters["tets"] = f.mesh.tetCount();
}
BENCHMARK(BM_TetRefit)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_SurfaceRefit(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  ne::SurfaceLocator index(f.surface, f.mesh.restPositions());
  for (auto _ : state) {
    index.refit(f.x);
    benchmark::DoNotOptimize(index.tree().nodes().data());
  }
  state.counters["triangles"] = static_cast<double>(f.surface.size());
}
BENCHMARK(BM_SurfaceRefit)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Set-up: the tree's construction (Trajectory::embed builds one per call).
void BM_TetLocatorBuild(benchmark::State& state) {
  const Foam f(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    ne::TetLocator index(f.mesh.tets, f.x);
    benchmark::DoNotOptimize(index.tree().nodes().data());
  }
  state.counters["tets"] = f.mesh.tetCount();
}
BENCHMARK(BM_TetLocatorBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
