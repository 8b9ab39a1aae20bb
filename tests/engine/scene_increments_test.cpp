// The corrective increments that the constraint-space Jacobian evaluates six times a command: formed
// on a few listed tissue nodes only (the trajectory's), they must equal the full increments, computed
// by the other code path (the whole mesh, as the corrective motion applies it), on those nodes.
#include <gtest/gtest.h>

#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/scene.hpp"

namespace ne = needlesteer::engine;

namespace {

void checkPartialIncrements(ne::TissueSolverMode mode) {
  auto d = ne::paperSceneDescription();
  d.tissueSolver = mode;
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  std::vector<ne::Vec3> rest;
  for (const auto& m : s->observations().modelPoints()) rest.push_back(m.position(s->tissue().positions()));
  s->setObservations(rest);
  ne::Pose p = s->robotPose();
  auto push = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      p.position.x() += 0.25e-3;
      p.position.y() += 0.02e-3;
      s->setRobotPose(p);
      auto r = s->step();
      ASSERT_TRUE(r.ok()) << r.error();
    }
  };
  auto check = [&](const std::vector<int>& nodes) {
    // The last step's rows and λ, perturbed so that nothing is at its converged value.
    Eigen::VectorXd lambda = s->lambda();
    ASSERT_GT(lambda.size(), 0);
    for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] *= 1.0 + 0.01 * double(i % 7);
    Eigen::VectorXd needleFull, tissueFull, needlePart, tissuePart;
    s->correctedIncrements(lambda, needleFull, tissueFull);
    s->correctedIncrements(lambda, nodes, needlePart, tissuePart);
    ASSERT_EQ(needlePart.size(), needleFull.size());
    ASSERT_EQ(tissuePart.size(), tissueFull.size());
    EXPECT_LE((needlePart - needleFull).norm(), 1e-12 * needleFull.norm());
    const double scale = tissueFull.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    for (int n : nodes)
      EXPECT_LE((tissuePart.segment<3>(3 * n) - tissueFull.segment<3>(3 * n)).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << "node " << n;
  };
  const std::vector<int> nodes = {0, 17, 123, 350, 351, 699};  // fixed corner, inner and marker-carrying nodes
  push(40);  // 10 mm: punctured, two coupling points
  ASSERT_TRUE(s->insertion().punctured());
  check(nodes);
  check({5, 17, 400});  // another list on the same step
  // 10 mm more: new coupling points, so other tissue nodes carry constraints (the warped mode's
  // gathered columns must follow), and the same lists again.
  const size_t points = s->insertion().couplingPoints().size();
  push(40);
  ASSERT_GT(s->insertion().couplingPoints().size(), points);
  check({5, 17, 400});  // the list of the last call first: only the constrained nodes changed
  check(nodes);
}

}  // namespace

TEST(SceneIncrements, ListedNodesMatchTheFullIncrementWarped) { checkPartialIncrements(ne::TissueSolverMode::warped); }
TEST(SceneIncrements, ListedNodesMatchTheFullIncrementExact) { checkPartialIncrements(ne::TissueSolverMode::exact); }
TEST(SceneIncrements, ListedNodesMatchTheFullIncrementPcg) { checkPartialIncrements(ne::TissueSolverMode::pcg); }

TEST(SceneIncrements, NegativeActivationLengthIsNamed) {
  ne::InsertionParameters p;
  p.activationLength = -1e-3;
  auto st = p.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("activation_length"), std::string::npos) << st.error();
}
