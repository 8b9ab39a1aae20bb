// The needle's share of one control step: internal forces and tangent of the 21 G needle, 28 beams.
#include <benchmark/benchmark.h>

#include <vector>

#include "needlesteer/engine/corotational_beam_model.hpp"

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
