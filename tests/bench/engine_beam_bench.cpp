// The needle's share of one control step: internal forces and tangent of the 21 G needle, 28 beams.
#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>
#include <vector>

#include "needlesteer/engine/corotational_beam_model.hpp"
#include "needlesteer/engine/needle_system.hpp"

namespace ne = needlesteer::engine;

namespace {

ne::CorotationalBeamModel bentNeedle() {
  auto m = ne::CorotationalBeamModel::create(ne::NeedleProperties{}, ne::Vec3::Zero(), ne::Quat::Identity());
  ne::VecX dx = ne::VecX::Zero(m->dofCount());
  for (int i = 0; i < m->nodeCount(); ++i) {
    dx(6 * i + 1) = 1e-4 * i * i;
    dx(6 * i + 5) = 2e-3 * i;
  }
  m->applyIncrement(dx);
  return std::move(*m);
}

void BM_BeamForce(benchmark::State& state) {
  const ne::CorotationalBeamModel m = bentNeedle();
  ne::VecX f(m.dofCount());
  for (auto _ : state) {
    f.setZero();
    m.addForce(f);
    benchmark::DoNotOptimize(f.data());
  }
}
BENCHMARK(BM_BeamForce);

void BM_BeamStiffness(benchmark::State& state) {
  const ne::CorotationalBeamModel m = bentNeedle();
  const auto tangent = static_cast<ne::BeamTangent>(state.range(0));
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(144 * m.beamCount()));
  for (auto _ : state) {
    t.clear();
    m.addStiffness(t, tangent);
    benchmark::DoNotOptimize(t.data());
  }
  state.SetLabel(tangent == ne::BeamTangent::full ? "full" : "material");
}
BENCHMARK(BM_BeamStiffness)->Arg(static_cast<int>(ne::BeamTangent::material))
    ->Arg(static_cast<int>(ne::BeamTangent::full));

}  // namespace

// The needle's system of a step (NeedleSystem): assembled in the band, factorised, the free motion
// solved, then the compliance's right-hand sides (6 base rows and 12 coupling points, 42 columns).
// Side by side, the general sparse LDLᵀ it replaced: triplets, SimplicialLDLT, column solves.
Eigen::MatrixXd complianceRhs(int dofs) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(dofs, 42);
  for (int c = 0; c < 6; ++c) b(c, c) = 1.0;
  for (int p = 0; p < 12; ++p)
    for (int c = 0; c < 3; ++c) {
      const int node = 2 + 2 * p;
      b(6 * node + c, 6 + 3 * p + c) = 0.6;
      b(6 * (node + 1) + c, 6 + 3 * p + c) = 0.4;
    }
  return b;
}

// Argument 1: the whole step (assembly, factorisation, free motion, compliance columns); 0: the
// 42-column solve alone.
void BM_NeedleSystemBanded(benchmark::State& state) {
  const bool wholeStep = state.range(0) == 1;
  ne::NeedleSystem s(bentNeedle());
  s.setRegularisation(1000.0);
  const Eigen::MatrixXd b = complianceRhs(s.dofCount());
  Eigen::VectorXd free;
  Eigen::MatrixXd x;
  if (!s.freeMotion(Eigen::VectorXd(), free).ok()) state.SkipWithError("factorisation failed");
  for (auto _ : state) {
    if (wholeStep && !s.freeMotion(Eigen::VectorXd(), free).ok()) state.SkipWithError("factorisation failed");
    s.solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_NeedleSystemBanded)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

void BM_NeedleSystemSparseLdlt(benchmark::State& state) {
  const ne::CorotationalBeamModel m = bentNeedle();
  const Eigen::MatrixXd b = complianceRhs(m.dofCount());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::SparseMatrix<double> a(m.dofCount(), m.dofCount());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  Eigen::VectorXd f(m.dofCount()), free;
  Eigen::MatrixXd x;
  bool analysed = false;
  for (auto _ : state) {
    t.clear();
    m.addStiffness(t, ne::BeamTangent::material);
    for (int d = 0; d < 6; ++d) t.emplace_back(d, d, 1000.0);
    a.setFromTriplets(t.begin(), t.end());
    if (!analysed) ldlt.analyzePattern(a), analysed = true;
    ldlt.factorize(a);
    f.setZero();
    m.addForce(f);
    free = ldlt.solve(f);
    x = ldlt.solve(b);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_NeedleSystemSparseLdlt)->Unit(benchmark::kMicrosecond);
