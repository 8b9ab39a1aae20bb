#pragma once
// Scene: the forward simulation S(X, p_n, p_v, m) of the paper (§III): tissue, needle and the
// constraints between them, in the five phases of §III-D. A step is one damped linearised step (the
// paper's scheme) or, with SceneDescription::newton, iterated to the equilibrium at its robot pose and
// loads, with the robot's motion and the loads' change sub-divided where it does not converge.
// Each phase is a public function so that the inverse loop (§IV, Algorithm 1) can reuse A, H, W and
// the free motion and only re-solve the constraints.
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/engine/constraint_rows.hpp"
#include "needlesteer/engine/elastic_material.hpp"
#include "needlesteer/engine/gauss_seidel_solver.hpp"
#include "needlesteer/engine/needle_insertion.hpp"
#include "needlesteer/engine/needle_properties.hpp"
#include "needlesteer/engine/needle_system.hpp"
#include "needlesteer/engine/observation_constraints.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/engine/tissue_system.hpp"

namespace needlesteer::engine {

// How a step reaches its equilibrium (docs/mechanics.md).
struct NewtonSettings {
  // 1: one linearised step per call (the paper's scheme: an equilibrium is approached over many calls,
  // so what a plan predicts depends on how many calls it takes). > 1: the five phases are repeated at
  // the same robot pose and loads (tissue and needle re-linearised, the constraints redefined and
  // re-solved) until converged, at most this many times.
  int maxIterations = 1;
  // Converged: the iteration's largest node move (after the step length) is at most this [m] ...
  double displacementTolerance = 1e-6;
  // ... and its out-of-balance force ‖f_e + f_ext + Hᵀλ‖∞ at the positions it started from, over the
  // free translational DoFs of tissue and needle, at most this [N].
  double forceTolerance = 1e-4;
  // A step that does not converge, or fails, is redone in two halves of the robot's motion and of the
  // loads' change since the last step, each halved again as needed, down to 2^-maxSubdivisions of it.
  int maxSubdivisions = 8;
  Status validate() const;
};

// The shaft friction's hysteresis that a solver of these steps uses (GaussSeidelSolver::setFrictionHysteresis):
// Newton's own tolerances for Newton steps, none (the exact law) for the one-step scheme.
void applyFrictionHysteresis(const NewtonSettings& newton, GaussSeidelSolver& solver);

struct SceneDescription {
  TetMesh mesh;
  std::vector<ElasticMaterial> materials{{1300.0, 0.45}};  // per region
  std::vector<int> fixedNodes;
  NeedleProperties needle;
  Pose needleBase;  // the needle lies along the local x axis of this pose
  InsertionParameters insertion;
  std::vector<EmbeddedPoint> markers;  // model points m̄ for the observation constraints
  double needleRegularisation = 1e3;   // k_n [N/m, N·m/rad] on the base node (eq. 11)
  double tissueRegularisation = 0.0;   // k_v [N/m] on the nodes of elements carrying a marker
  double observationBindDistance = 0.02;  // ICP pairing radius [m] (nearest pairing only)
  // How observations are paired with the markers: by name (observation i is marker Mi: a model built from
  // a case, whose plant and tracker name their markers) or to the nearest within the radius above (the
  // paper's footnote: unnamed points, and the forward scenes).
  enum class MarkerPairing { nearest, byName };
  MarkerPairing markerPairing = MarkerPairing::nearest;
  // α ∈ (0, 1]: each step applies α times its corrective increment (the damped Newton step of §III).
  // The quasi-static scheme takes one linearised step per command; on a soft plate that is dragged
  // sideways and stretched (the free foam of closed_loop.hpp) the full step of the R K₀ Rᵀ tangent
  // overshoots by about 2× and the state falls into a step-to-step oscillation; 0.7 damps it.
  // Equilibria are unchanged: a converged state has a zero increment.
  double stepLength = 1.0;
  // > 0 [m]: a step whose increment would move some node (needle or tissue) by more than this, after
  // the step length, is shortened so that it moves that node by exactly this (a line search on the
  // displacement). The quasi-static step of a free foam dragged far sideways can fall into a
  // step-to-step oscillation of 10 mm and more near its fixed corners, which the fixed step length
  // does not damp. Equilibria are unchanged. With it, only an increment longer than the scene itself
  // is refused as a blow-up (else a tenth of it). 0: off.
  double maxStepMove = 0.0;
  // > 0 [m]: a step of a fast tissue solver (warped) whose increment would move some node by more than
  // this, before the step length, is rolled back and redone with the exact tangent (as a failed fast step
  // is, Scene::step). The warped tangent R̄ A₀ R̄ᵀ drifts from the true one where the foam is dragged and
  // turned far; on a CGAL mesh of the paper's set-up its steps grew into a divergence at 37 mm depth
  // (a node moving 14 mm in one step) that the exact retry of that step could no longer undo. 0: off.
  double fastStepLimit = 0.0;
  GaussSeidelSettings solver{};
  NewtonSettings newton{};
  // The needle's tangent in the free motion (NeedleSystem::setTangent): material, the paper's R K Rᵀ, or
  // full (with the geometric stiffness), which Newton needs on a needle bent far by large loads.
  BeamTangent needleTangent = BeamTangent::material;
  // The tissue's tangent in the exact solver's factorisation (TissueSystem::setTangent): material R K0 Rᵀ,
  // or full (with the rotations' derivative), for Newton steps on a foam that rotates far under load.
  TissueTangent tissueTangent = TissueTangent::material;
  // exact is the reference and the default. warped is ~8x faster per step; on the paper's scene the
  // needle stays within 0.025 mm of exact but tissue points lag by up to 0.12 mm under 10 mm of
  // deformation (tests/engine/scene_modes_slowtest.cpp), over the 0.05 mm budget for a default.
  TissueSolverMode tissueSolver = TissueSolverMode::exact;
};

struct PhaseTimes {
  double freeMotion = 0;       // FM [ms]
  double constraintDefinition = 0;  // CD
  double compliance = 0;       // CC
  double constraintSolve = 0;  // SC
  double correctiveMotion = 0;
  double total() const { return freeMotion + constraintDefinition + compliance + constraintSolve + correctiveMotion; }
};

struct StepReport {
  PhaseTimes times;
  SolveReport solve;
  int constraintRows = 0;
  bool punctured = false;
  int couplingPoints = 0;
  double contactForce = 0;
  bool exactFallback = false;  // the fast tissue step failed and this step was redone exactly
  double stepFraction = 1.0;   // the fraction of the increment applied (the step length, or less: maxStepMove)
  // Newton (SceneDescription::newton): iterations of all sub-steps, how many sub-steps the step took, and
  // the convergence measures of the last iteration (for the one-step scheme: of its only iteration).
  int iterations = 1;
  int substeps = 1;
  double residual = 0;   // out-of-balance force [N]
  double increment = 0;  // largest node move [m]
  bool converged = false;
};

struct SceneState {
  Eigen::Matrix3Xd tissue;
  std::vector<Mat3> tissueRotations;
  BeamState needle;
  NeedleInsertion::State insertion;
  Pose robot;
  Eigen::VectorXd lambda;
};

class Scene {
 public:
  static Result<Scene> create(SceneDescription description);

  const TissueSystem& tissue() const { return *tissue_; }
  const CorotationalBeamModel& needle() const { return needle_->model(); }
  const NeedleInsertion& insertion() const { return *insertion_; }
  const ObservationConstraints& observations() const { return *observations_; }
  const Pose& robotPose() const { return base_.target(); }
  void setRobotPose(const Pose& pose) { base_.setTarget(pose); }
  void setObservations(std::vector<Vec3> markers) { observations_->setObservations(std::move(markers)); }
  // Constant nodal loads: tissue 3 per node [N], needle 6 per node [N, N·m].
  void setTissueLoads(Eigen::VectorXd f) { tissueLoad_ = std::move(f); }
  const Eigen::VectorXd& tissueLoads() const { return tissueLoad_; }
  void setNeedleLoads(Eigen::VectorXd f) { needleLoad_ = std::move(f); }

  // One whole step: the five phases (iterated to equilibrium with SceneDescription::newton), with
  // roll-back to the state before it on any failure. With a fast tissue solver (warped, pcg), a failed
  // iteration is redone once with the exact one before failing. A failed step also puts the robot pose
  // back to the state's (that of the last step that succeeded, of restoreState, or the description's
  // needle base): no caller reads a pose the model never reached. The loads set since the last step
  // are kept for the next one.
  Result<StepReport> step();
  const NewtonSettings& newtonSettings() const { return newton_; }
  // Newton steps solve the shaft's friction with a hysteresis of their tolerances (a point at the edge of
  // the cone keeps its stick or slip state unless it is wrong by more than them; GaussSeidelSolver::
  // setFrictionHysteresis); the one-step scheme solves the exact law.
  void setNewtonSettings(const NewtonSettings& s);
  // SceneDescription::needleTangent and tissueTangent, from the next step on.
  void setTangents(BeamTangent needle, TissueTangent tissue) {
    needle_->setTangent(needle);
    tissue_->setTangent(tissue);
  }

  // The phases (§III-D), in order.
  Status freeMotion();                 // 1. x_free = A⁻¹ b (eq. 16, 17)
  void buildConstraintJacobian();      // 2. H and δ_free (eq. 12, §III-C)
  Status computeCompliance();          // 3. W = H_n A_n⁻¹ H_nᵀ + H_v A_v⁻¹ H_vᵀ (eq. 19)
  Result<SolveReport> solveConstraints(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda);  // 4. (eq. 20)
  // 5. x = x_free + A⁻¹ Hᵀ λ; refuses (changing nothing) a non-finite or blow-up increment.
  Status correctiveMotion(const Eigen::VectorXd& lambda);

  // Needle and tissue displacements of the corrective motion for a λ, without applying them.
  void correctedIncrements(const Eigen::VectorXd& lambda, Eigen::VectorXd& needleDx, Eigen::VectorXd& tissueDx) const;
  // The same with the tissue increment on the listed nodes only (TissueSystem::response): the entries
  // of the other nodes are unspecified. Allocates nothing once the vectors have their sizes.
  void correctedIncrements(const Eigen::VectorXd& lambda, const std::vector<int>& tissueNodes,
                           Eigen::VectorXd& needleDx, Eigen::VectorXd& tissueDx) const;

  const ConstraintRows& rows() const { return rows_; }
  const Eigen::MatrixXd& compliance() const { return solver_.compliance(); }
  const Eigen::VectorXd& lambda() const { return lambda_; }
  const Eigen::VectorXd& needleFree() const { return needleFree_; }
  const Eigen::VectorXd& tissueFree() const { return tissueFree_; }
  ConstraintContext context() const { return {tissue_->positions(), tissueFree_, needle_->model(), needleFree_}; }
  int baseRow() const { return baseRow_; }
  // The first row of the observation constraints H_Ω (they come last: rows observationRow() to the end).
  int observationRow() const { return observationRow_; }
  // The whole corrective increments (x − x̄, before the step length α) of the last step: the state a
  // full step would have reached is x̄ + these (InverseController reads them).
  const Eigen::VectorXd& lastNeedleIncrement() const { return needleDx_; }
  const Eigen::VectorXd& lastTissueIncrement() const { return tissueDx_; }
  // The state the last iteration was linearised about, which its increments start from: the state before
  // the step in the one-step scheme, the state before the last Newton iteration (the converged state to
  // the tolerance) with SceneDescription::newton.
  const SceneState& linearisationState() const { return rollback_; }

  SceneState saveState() const;
  // The same into s, reusing its storage (every step keeps one to roll back to: 2592 rotations).
  void saveStateInto(SceneState& s) const;
  Status restoreState(const SceneState& state);

 private:
  Scene() = default;
  Result<StepReport> attemptStep();
  Result<StepReport> iteration();  // attemptStep(), redone exactly once after a failed fast one
  Result<StepReport> convergedStep();
  // Newton at the current pose and loads; adds its iterations to `total`.
  Status converge(StepReport& total);
  double outOfBalance() const;  // of the last iteration, see NewtonSettings::forceTolerance
  SceneState rollback_;  // attemptStep()'s state before the step
  SceneState stepStart_, substepStart_;
  NewtonSettings newton_;
  double lastLargestMove_ = 0;  // the whole increment's largest node move, of the last corrective motion
  Eigen::VectorXd appliedTissueLoad_, appliedNeedleLoad_;  // the loads the state is in equilibrium with

  std::unique_ptr<TissueSystem> tissue_;
  std::unique_ptr<NeedleSystem> needle_;
  std::unique_ptr<NeedleInsertion> insertion_;
  std::unique_ptr<ObservationConstraints> observations_;
  RobotBaseConstraint base_;
  Pose statePose_;  // the robot pose the state was reached with (see step())
  double bindDistance_ = 0.02;
  SceneDescription::MarkerPairing pairing_ = SceneDescription::MarkerPairing::nearest;
  double sceneSize_ = 1.0;  // [m], for the blow-up check of a step
  GaussSeidelSolver solver_;
  ConstraintRows rows_;
  int baseRow_ = 0;
  double stepLength_ = 1.0;
  double maxStepMove_ = 0.0;
  double fastStepLimit_ = 0.0;
  double appliedFraction_ = 1.0;  // of the last corrective motion
  Eigen::VectorXd needleDx_, tissueDx_;  // the last step's whole increments
  int observationRow_ = 0;
  Eigen::VectorXd tissueLoad_, needleLoad_;
  Eigen::VectorXd tissueFree_, needleFree_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> hn_, hv_;  // H_n and H_v of the last computeCompliance
  Eigen::MatrixXd needleResponse_;  // A_n⁻¹ H_nᵀ
  std::vector<int> needleRows_;     // the rows of H with needle entries ...
  Eigen::MatrixXd needleRhs_, needleSolved_;  // ... their H_nᵀ columns and A_n⁻¹ of them
  Eigen::VectorXd lambda_;
  PhaseTimes times_;
};

}  // namespace needlesteer::engine
