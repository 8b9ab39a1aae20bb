// The warped solver's cache of rest columns is bounded (TissueSystem::setRestCacheBudget): a small budget
// evicts columns and computes them again, and gives the compliance and the response of the unbounded cache.
#include <gtest/gtest.h>

#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/tissue_system.hpp"

namespace ne = needlesteer::engine;

namespace {

ne::TissueSystem warpedPaperTissue(std::size_t budget) {
  const auto d = ne::paperSceneDescription();
  auto field = ne::CorotationalTetraForceField::create(d.mesh, d.materials);
  EXPECT_TRUE(field.ok());
  auto t = ne::TissueSystem::create(std::move(*field), d.fixedNodes);
  EXPECT_TRUE(t.ok()) << t.error();
  t->setMode(ne::TissueSolverMode::warped);
  t->setRestCacheBudget(budget);
  return std::move(*t);
}

// Rows pulling x, y and z on each of the given nodes.
ne::TissueSystem::RowMatrix rowsOn(const std::vector<int>& nodes, int dofs) {
  ne::TissueSystem::RowMatrix h(3 * static_cast<int>(nodes.size()), dofs);
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k < nodes.size(); ++k)
    for (int c = 0; c < 3; ++c) t.emplace_back(3 * int(k) + c, 3 * nodes[k] + c, 1.0 + 0.1 * c);
  h.setFromTriplets(t.begin(), t.end());
  return h;
}

}  // namespace

TEST(TissueCache, ASmallBudgetEvictsAndGivesTheSameCompliance) {
  // A budget of 8 nodes' columns; constraint sets of 4 nodes that move through the mesh, as coupling
  // points do along an insertion, and come back to the first.
  ne::TissueSystem unbounded = warpedPaperTissue(0);
  const std::size_t perNode = std::size_t(unbounded.dofCount()) * 3 * sizeof(double);
  ne::TissueSystem bounded = warpedPaperTissue(8 * perNode);
  Eigen::VectorXd xFree;
  const Eigen::VectorXd f = Eigen::VectorXd::Zero(unbounded.dofCount());
  ASSERT_TRUE(unbounded.freeMotion(f, xFree).ok());
  ASSERT_TRUE(bounded.freeMotion(f, xFree).ok());
  std::vector<std::vector<int>> sets;
  for (int s = 0; s < 10; ++s) sets.push_back({100 + 20 * s, 101 + 20 * s, 130 + 20 * s, 131 + 20 * s});
  sets.push_back(sets.front());
  for (const auto& nodes : sets) {
    const auto h = rowsOn(nodes, unbounded.dofCount());
    Eigen::MatrixXd wu, wb;
    ASSERT_TRUE(unbounded.compliance(h, wu).ok());
    ASSERT_TRUE(bounded.compliance(h, wb).ok());
    EXPECT_LT((wu - wb).cwiseAbs().maxCoeff(), 1e-12 * wu.cwiseAbs().maxCoeff());
    Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(h.rows(), 0.1, 1.0), du, db;
    unbounded.response(lambda, du);
    bounded.response(lambda, db);
    EXPECT_LT((du - db).cwiseAbs().maxCoeff(), 1e-12 * du.cwiseAbs().maxCoeff());
    EXPECT_LE(bounded.restCacheBytes(), 8 * perNode);
  }
  EXPECT_EQ(unbounded.restCacheBytes(), 40 * perNode);  // every node it ever saw
}

TEST(TissueCache, TheCurrentConstraintsAreKeptWhateverTheBudget) {
  ne::TissueSystem t = warpedPaperTissue(1);  // less than one node's columns
  Eigen::VectorXd xFree;
  ASSERT_TRUE(t.freeMotion(Eigen::VectorXd::Zero(t.dofCount()), xFree).ok());
  const std::size_t perNode = std::size_t(t.dofCount()) * 3 * sizeof(double);
  Eigen::MatrixXd w;
  ASSERT_TRUE(t.compliance(rowsOn({200, 201, 202}, t.dofCount()), w).ok());
  EXPECT_EQ(t.restCacheBytes(), 3 * perNode);
  ASSERT_TRUE(t.compliance(rowsOn({300, 301}, t.dofCount()), w).ok());
  EXPECT_EQ(t.restCacheBytes(), 3 * perNode);  // two slots reused, one left free
}
