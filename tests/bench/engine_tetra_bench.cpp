// One control step of the tissue model on the paper's foam block (120 x 60 x 10 mm, 2592 tets).
#include <benchmark/benchmark.h>

#include "needlesteer/engine/corotational_tetra_force_field.hpp"

namespace ne = needlesteer::engine;

namespace {

struct PaperFoam {
  PaperFoam() : ff(ne::CorotationalTetraForceField::create(mesh, {{1300.0, 0.45}}).value()) {
    // Two bent, twisted states (strains up to ~20%, every rotation differs), 1% apart, as two
    // consecutive steps: updateRotations() warm-starts from the previous rotations.
    x.resize(3, mesh.nodeCount());
    next.resize(3, mesh.nodeCount());
    for (int n = 0; n < mesh.nodeCount(); ++n) {
      const ne::Vec3& p = mesh.nodes[static_cast<size_t>(n)];
      x.col(n) = Eigen::AngleAxisd(3.0 * p.x(), ne::Vec3::UnitZ()) * p + ne::Vec3(0, 0, 2.0 * p.x() * p.x());
      next.col(n) =
          Eigen::AngleAxisd(3.03 * p.x(), ne::Vec3::UnitZ()) * p + ne::Vec3(0, 0, 2.02 * p.x() * p.x());
    }
    k = ff.stiffnessPattern();
    f = Eigen::VectorXd::Zero(ff.dofCount());
  }
  ne::TetMesh mesh = ne::makeBoxTetMesh(ne::Vec3(0.120, 0.060, 0.010), {24, 6, 3});
  ne::CorotationalTetraForceField ff;
  Eigen::Matrix3Xd x, next;
  Eigen::SparseMatrix<double> k;
  Eigen::VectorXd f;
};

void BM_TetUpdateRotations(benchmark::State& state) {
  PaperFoam s;
  for (auto _ : state) {
    s.x.swap(s.next);
    s.ff.updateRotations(s.x);
    benchmark::DoNotOptimize(s.ff.rotation(0).data());
  }
}
BENCHMARK(BM_TetUpdateRotations)->Unit(benchmark::kMicrosecond);

void BM_TetAddForce(benchmark::State& state) {
  PaperFoam s;
  s.ff.updateRotations(s.x);
  for (auto _ : state) {
    s.f.setZero();
    s.ff.addForce(s.x, s.f);
    benchmark::DoNotOptimize(s.f.data());
  }
}
BENCHMARK(BM_TetAddForce)->Unit(benchmark::kMicrosecond);

// The free motion's path: the same force from the stretch that updateRotations() kept.
void BM_TetAddForceAtLastRotations(benchmark::State& state) {
  PaperFoam s;
  s.ff.updateRotations(s.x);
  for (auto _ : state) {
    s.f.setZero();
    s.ff.addForceAtLastRotations(s.f);
    benchmark::DoNotOptimize(s.f.data());
  }
}
BENCHMARK(BM_TetAddForceAtLastRotations)->Unit(benchmark::kMicrosecond);

void BM_TetAssembleInto(benchmark::State& state) {
  PaperFoam s;
  s.ff.updateRotations(s.x);
  for (auto _ : state) {
    if (!s.ff.assembleInto(s.k).ok()) state.SkipWithError("pattern mismatch");
    benchmark::DoNotOptimize(s.k.valuePtr());
  }
}
BENCHMARK(BM_TetAssembleInto)->Unit(benchmark::kMicrosecond);

void BM_TetTripletAssembly(benchmark::State& state) {
  PaperFoam s;
  s.ff.updateRotations(s.x);
  std::vector<Eigen::Triplet<double>> t;
  for (auto _ : state) {
    t.clear();
    s.ff.addStiffness(t);
    s.k.setFromTriplets(t.begin(), t.end());
    benchmark::DoNotOptimize(s.k.valuePtr());
  }
}
BENCHMARK(BM_TetTripletAssembly)->Unit(benchmark::kMicrosecond);

void BM_TetStep(benchmark::State& state) {
  PaperFoam s;
  for (auto _ : state) {
    s.x.swap(s.next);
    s.ff.updateRotations(s.x);
    s.f.setZero();
    s.ff.addForce(s.x, s.f);
    if (!s.ff.assembleInto(s.k).ok()) state.SkipWithError("pattern mismatch");
    benchmark::DoNotOptimize(s.k.valuePtr());
  }
}
BENCHMARK(BM_TetStep)->Unit(benchmark::kMicrosecond);

}  // namespace
