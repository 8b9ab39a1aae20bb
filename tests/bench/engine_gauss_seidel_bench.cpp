// Constraint-space solve of the paper's inserted scene: a needle held at its base by a 6-row
// bilateral constraint, inserted through a 120×60×10 mm foam block (25×7×4 nodes, corners fixed,
// E 1300 Pa) and coupled to it by 3-row sliding constraints every 7 mm, plus 25 bilateral 3-row
// observation points in the foam. W = H_n A_n⁻¹ H_nᵀ + H_v A_v⁻¹ H_vᵀ (eq. 19) with a scalar
// spring-grid foam and an axial/bending needle chain: the magnitudes and coupling of the real W.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <array>
#include <random>
#include <vector>

#include "needlesteer/engine/gauss_seidel_solver.hpp"

namespace ne = needlesteer::engine;
using ne::ConstraintBlock;
using ne::ConstraintLaw;

namespace {

constexpr int kNx = 25, kNy = 7, kNz = 4;
const Eigen::Vector3d kSize(0.12, 0.06, 0.01);

struct Scene {
  Eigen::MatrixXd W;
  std::vector<ConstraintBlock> blocks;
  Eigen::VectorXd deltaFree;  // nominal step
  Eigen::VectorXd baseRows;   // a 0.1 mm perturbation of the robot command (base rows only)
};

int node(int i, int j, int k) { return i + kNx * (j + kNy * k); }

// Trilinear weights of point p in the foam grid: (node, weight) pairs.
std::vector<std::pair<int, double>> foamWeights(const Eigen::Vector3d& p) {
  const Eigen::Array3d cells(kNx - 1, kNy - 1, kNz - 1);
  const Eigen::Array3d g = (p.array() / kSize.array() * cells).min(cells - 1e-9).max(0.0);
  const Eigen::Array3i c = g.floor().cast<int>();
  const Eigen::Array3d t = g - c.cast<double>();
  std::vector<std::pair<int, double>> w;
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const double weight = (di ? t(0) : 1 - t(0)) * (dj ? t(1) : 1 - t(1)) * (dk ? t(2) : 1 - t(2));
    w.emplace_back(node(c(0) + di, c(1) + dj, c(2) + dk), weight);
  }
  return w;
}

// Foam compliance between points, G = S K⁻¹ Sᵀ, for a scalar spring grid (K ⊗ I3 in 3D), corners fixed.
Eigen::MatrixXd foamCompliance(const std::vector<Eigen::Vector3d>& points) {
  const int nodes = kNx * kNy * kNz;
  const double youngs = 1300.0, h = kSize(0) / (kNx - 1);
  const double k = youngs * h;  // spring of a cube of side h
  std::vector<Eigen::Triplet<double>> triplets;
  const auto fixed = [](int i, int j, int kk) {
    return (i == 0 || i == kNx - 1) && (j == 0 || j == kNy - 1) && (kk == 0 || kk == kNz - 1);
  };
  for (int kk = 0; kk < kNz; ++kk)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const int a = node(i, j, kk);
        if (fixed(i, j, kk)) triplets.emplace_back(a, a, 1e9 * k);  // penalty: fixed corners
        for (const auto& [ni, nj, nk] :
             {std::array{i + 1, j, kk}, std::array{i, j + 1, kk}, std::array{i, j, kk + 1}}) {
          if (ni >= kNx || nj >= kNy || nk >= kNz) continue;
          const int b = node(ni, nj, nk);
          triplets.insert(triplets.end(), {{a, a, k}, {b, b, k}, {a, b, -k}, {b, a, -k}});
        }
      }
  Eigen::SparseMatrix<double> K(nodes, nodes);
  K.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nodes, static_cast<Eigen::Index>(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p)
    for (const auto& [n, w] : foamWeights(points[p])) S(n, static_cast<Eigen::Index>(p)) += w;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
  return S.transpose() * ldlt.solve(S);
}

// Needle chain along x: axial springs EA/ℓ and bending EI/ℓ³ (4th difference) plus M/dt².
Eigen::MatrixXd needleCompliance(int nodes, double segment) {
  const double youngs = 200e9, d = 0.5e-3, area = EIGEN_PI * d * d / 4,
               inertia = EIGEN_PI * d * d * d * d / 64;
  const double mass = 7850.0 * area * segment, dt = 0.01;
  Eigen::MatrixXd L1 = Eigen::MatrixXd::Zero(nodes, nodes), D2 = Eigen::MatrixXd::Zero(nodes - 2, nodes);
  for (int i = 0; i + 1 < nodes; ++i) L1.block<2, 2>(i, i) += (Eigen::Matrix2d() << 1, -1, -1, 1).finished();
  for (int i = 0; i + 2 < nodes; ++i) D2.block<1, 3>(i, i) << 1, -2, 1;
  const Eigen::MatrixXd L2 = D2.transpose() * D2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3 * nodes, 3 * nodes) * mass / (dt * dt);
  for (int a = 0; a < nodes; ++a)
    for (int b = 0; b < nodes; ++b) {
      A(3 * a, 3 * b) += youngs * area / segment * L1(a, b);
      for (int c = 1; c < 3; ++c)
        A(3 * a + c, 3 * b + c) += youngs * inertia / (segment * segment * segment) * L2(a, b);
    }
  return A.ldlt().solve(Eigen::MatrixXd::Identity(3 * nodes, 3 * nodes));
}

Scene makeScene(int slidingPoints) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  const double spacing = 0.075 / slidingPoints, segment = 0.005;  // 11 points: d_n ≈ 7 mm
  const int needleNodes = 25;  // 120 mm from the base at x = −20 mm, 75 mm inserted
  const Eigen::Vector3d base(-0.02, 0.5 * kSize(1), 0.5 * kSize(2));
  std::vector<Eigen::Vector3d> foamPoints;
  for (int s = 0; s < slidingPoints; ++s) foamPoints.emplace_back(0.005 + s * spacing, base(1), base(2));
  for (int m = 0; m < 25; ++m)
    foamPoints.emplace_back(unit(rng) * kSize(0), unit(rng) * kSize(1), unit(rng) * kSize(2));
  const Eigen::MatrixXd G = foamCompliance(foamPoints);
  const Eigen::MatrixXd Cn = needleCompliance(needleNodes, segment);

  const int rows = 6 + 3 * slidingPoints + 75;
  Eigen::MatrixXd Hn = Eigen::MatrixXd::Zero(rows, 3 * needleNodes);
  Eigen::MatrixXd Hv = Eigen::MatrixXd::Zero(rows, 3 * static_cast<Eigen::Index>(foamPoints.size()));
  Scene scene;
  // Needle base: position of node 0 and the slope (u1 − u0)/ℓ, held by the robot.
  Hn.block<3, 3>(0, 0).setIdentity();
  Hn.block<3, 3>(3, 0) = -Eigen::Matrix3d::Identity() / segment;
  Hn.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() / segment;
  scene.blocks.push_back({ConstraintLaw::Bilateral, 0, 6});
  int row = 6;
  for (int s = 0; s < slidingPoints; ++s, row += 3) {
    // Frame: needle axis, then two lateral directions; needle side interpolated between nodes.
    const double along = (foamPoints[static_cast<std::size_t>(s)](0) - base(0)) / segment;
    const int n0 = static_cast<int>(along);
    const double t = along - n0;
    Hn.block<3, 3>(row, 3 * n0) = (1 - t) * Eigen::Matrix3d::Identity();
    Hn.block<3, 3>(row, 3 * n0 + 3) = t * Eigen::Matrix3d::Identity();
    Hv.block<3, 3>(row, 3 * s) = -Eigen::Matrix3d::Identity();
    scene.blocks.push_back({ConstraintLaw::Sliding, row, 3, 0.1});
  }
  for (int m = 0; m < 25; ++m, row += 3) {
    Hv.block<3, 3>(row, 3 * (slidingPoints + m)).setIdentity();
    scene.blocks.push_back({ConstraintLaw::Bilateral, row, 3});
  }
  Eigen::MatrixXd Cv = Eigen::MatrixXd::Zero(Hv.cols(), Hv.cols());  // G ⊗ I3
  for (Eigen::Index p = 0; p < G.rows(); ++p)
    for (Eigen::Index q = 0; q < G.cols(); ++q) Cv.block<3, 3>(3 * p, 3 * q).diagonal().setConstant(G(p, q));
  scene.W = Hn * Cn * Hn.transpose() + Hv * Cv * Hv.transpose();
  std::normal_distribution<double> normal(0.0, 1e-3);
  scene.deltaFree.resize(rows);
  for (int i = 0; i < rows; ++i) scene.deltaFree(i) = normal(rng);
  scene.baseRows = Eigen::VectorXd::Zero(rows);
  scene.baseRows.head<3>() = Eigen::Vector3d(1e-4, 0, 0);
  return scene;
}

const Scene& scene(int slidingPoints) {
  static const Scene eleven = makeScene(11), twentyThree = makeScene(23);
  return slidingPoints == 11 ? eleven : twentyThree;
}

// Arguments: sliding points (11: 114 rows, d_n ≈ 7 mm; 23: 150 rows, d_n ≈ 3.3 mm, smaller than the
// 5 mm elements, so W is singular and needs regularisation), and 1 for the direct path, 0 to iterate.
ne::GaussSeidelSettings settingsFor(const benchmark::State& state) {
  ne::GaussSeidelSettings settings;
  settings.directLinear = state.range(1) != 0;
  settings.maxIterations = 100000;
  if (state.range(0) == 23) settings.regularisation = 1e-6;  // m/N, against d_n < element size
  return settings;
}

void report(benchmark::State& state, const Scene& s, const ne::SolveReport& last) {
  state.counters["rows"] = static_cast<double>(s.W.rows());
  state.counters["sweeps"] = last.iterations;
}

// One forward step: prepare the new W, then solve from zero.
void BM_ConstraintPrepareSolve(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  ne::GaussSeidelSolver solver(settingsFor(state));
  Eigen::VectorXd lambda;
  ne::SolveReport last;
  for (auto _ : state) {
    if (!solver.prepare(s.W, s.blocks).ok()) return state.SkipWithError("prepare failed");
    lambda.setZero(s.W.rows());
    const auto result = solver.solve(s.deltaFree, lambda);
    if (!result.ok()) return state.SkipWithError(result.error().c_str());
    last = *result;
    benchmark::DoNotOptimize(lambda.data());
  }
  report(state, s, last);
}
BENCHMARK(BM_ConstraintPrepareSolve)
    ->Args({11, 1})
    ->Args({23, 1})
    ->Args({11, 0})
    ->Unit(benchmark::kMicrosecond);

// Algorithm 1's re-solves: same W, the robot command perturbed by 0.1 mm, warm-started from the
// nominal λ (the iterative path uses it; the direct path does not need it).
void BM_ConstraintResolve(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  ne::GaussSeidelSolver solver(settingsFor(state));
  Eigen::VectorXd nominal, lambda;
  if (!solver.prepare(s.W, s.blocks).ok() || !solver.solve(s.deltaFree, nominal).ok())
    return state.SkipWithError("nominal solve failed");
  const Eigen::VectorXd perturbed = s.deltaFree + s.baseRows;
  lambda = nominal;
  ne::SolveReport last;
  for (auto _ : state) {
    lambda = nominal;  // same size: no allocation
    const auto result = solver.solve(perturbed, lambda);
    if (!result.ok()) return state.SkipWithError(result.error().c_str());
    last = *result;
    benchmark::DoNotOptimize(lambda.data());
  }
  report(state, s, last);
}
BENCHMARK(BM_ConstraintResolve)->Args({11, 1})->Args({23, 1})->Args({11, 0})->Unit(benchmark::kMicrosecond);

}  // namespace
