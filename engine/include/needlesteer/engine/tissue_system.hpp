#pragma once
// The tissue's linear system of one damped Newton step (paper eq. 11, 14, 17):
// A_v = M_v + R K Rᵀ, Dirichlet nodes eliminated, and the two operations the constraint pipeline
// needs from A_v⁻¹: the compliance W_v = H_v A_v⁻¹ H_vᵀ (eq. 19) and the response A_v⁻¹ H_vᵀ λ
// (eq. 17). Two ways to apply A_v⁻¹:
//  - exact: A_v is assembled and factorised by CHOLMOD every step; W_v = YᵀY with Y = L⁻¹ P H_vᵀ.
//  - warped: A_v ≈ R̄ A₀ R̄ᵀ with A₀ the rest matrix, factorised once, and R̄ the nodal rotations
//    (Saupin's compliance warping; SOFA's WarpPreconditioner). A_v⁻¹ ≈ R̄ A₀⁻¹ R̄ᵀ, and the columns of
//    A₀⁻¹ of the constrained nodes are computed once and cached, so W_v and the response cost a few
//    small dense products. Each step stays an (inexact) Newton step on the exact forces, so the
//    static solution is the same; only the path towards it differs.
//  - pcg: the exact tangent, solved by a preconditioned conjugate gradient (the paper's choice for the
//    tissue, §III-D-1), preconditioned by the warped rest factorisation; W_v from A_v⁻¹ H_vᵀ solved
//    the same way. Exact to the CG tolerance; a reference for the direct solver, not a fast path.
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "needlesteer/engine/corotational_tetra_force_field.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/sparse_cholesky.hpp"

namespace needlesteer::engine {

enum class TissueSolverMode { exact, warped, pcg };

class TissueSystem {
 public:
  using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  static Result<TissueSystem> create(CorotationalTetraForceField field, std::vector<int> fixedNodes);

  int nodeCount() const { return field_.nodeCount(); }
  int dofCount() const { return field_.dofCount(); }
  const CorotationalTetraForceField& field() const { return field_; }
  const Eigen::Matrix3Xd& positions() const { return x_; }
  void setPositions(const Eigen::Matrix3Xd& x) { x_ = x; }
  std::vector<Mat3> rotations() const { return field_.rotations(); }
  void copyRotations(std::vector<Mat3>& out) const { field_.copyRotations(out); }
  Status setRotations(const std::vector<Mat3>& r) { return field_.setRotations(r); }
  bool isFixed(int node) const { return fixed_[static_cast<size_t>(node)] != 0; }
  // The regularisation M_v of eq. 11: k_v on the DoFs of the given nodes (0 elsewhere).
  void setRegularisation(const std::vector<int>& nodes, double kv);
  void setMode(TissueSolverMode mode);
  TissueSolverMode mode() const { return mode_; }
  // The tangent of the exact mode's factorisation (the fast modes warp the rest stiffness, whatever this
  // is). With full, a tangent that is not positive definite (a foam near an instability, or far from its
  // equilibrium) is factorised as R K0 Rᵀ instead for that step; tangentFallbacks() counts them.
  void setTangent(TissueTangent tangent) { tangent_ = tangent; }
  TissueTangent tangent() const { return tangent_; }
  long tangentFallbacks() const { return tangentFallbacks_; }
  // Runs the next step with the exact solver whatever the mode (the fallback after a failed fast step);
  // the rest factorisation and the cached columns of the fast modes are kept.
  void useExactForNextStep() { exactOnce_ = true; }
  TissueSolverMode stepMode() const { return activeMode_; }  // the mode the current step runs in
  // The warped mode's cache of rest columns A₀⁻¹ e (3 columns of 3N doubles per constrained node, 411 kB a
  // node at 25 000 tetrahedra): at most this many bytes, the least recently used nodes outside the current
  // constraints evicted first (recomputed when they come back, one solve); never fewer than the nodes of the
  // current constraints. 0: unbounded.
  void setRestCacheBudget(std::size_t bytes) { cacheBudget_ = bytes; }
  std::size_t restCacheBudget() const { return cacheBudget_; }
  std::size_t restCacheBytes() const;  // allocated now
  static constexpr std::size_t kDefaultRestCacheBudget = std::size_t(256) << 20;

  // Free motion (eq. 17 with λ = 0): rotations, then x_free = A_v⁻¹ (f_e + f_ext).
  Status freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree);
  // f_e + f_ext of the last free motion (zero on the fixed nodes): the out-of-balance force at the
  // positions it started from, before the constraints' forces.
  const Eigen::VectorXd& freeForce() const { return freeForce_; }
  // W_v = H_v A_v⁻¹ H_vᵀ for this step's H_v (rows × 3N); keeps what response() needs.
  Status compliance(const RowMatrix& hv, Eigen::MatrixXd& wv);
  // dx = A_v⁻¹ H_vᵀ λ with the H_v of the last compliance().
  void response(const Eigen::VectorXd& lambda, Eigen::VectorXd& dx) const;
  // The same on the listed nodes only: their entries of dx (sized 3N) are written, the others are left
  // as they are. The inverse loop's objective reads a few nodes (the trajectory's), and in the fast
  // modes this costs 3·|nodes| × 3m instead of 3N × 3m (m: the nodes H_v touches). Allocates nothing
  // once dx has its size.
  void response(const Eigen::VectorXd& lambda, const std::vector<int>& nodes, Eigen::VectorXd& dx) const;
  // x ← x + s dx (fixed nodes never move), s the step length.
  void applyIncrement(const Eigen::VectorXd& dx, double scale = 1.0);
  long factorNonZeros() const { return (mode_ == TissueSolverMode::exact ? chol_ : restChol_).factorNonZeros(); }
  // pcg mode: relative residual to reach, and the iterations the last solve took.
  void setPcgTolerance(double tol) { pcgTolerance_ = tol; }
  int lastPcgIterations() const { return pcgIterations_; }

 private:
  TissueSystem(CorotationalTetraForceField field, std::vector<char> fixed);
  // A = M_v + R K Rᵀ with the Dirichlet rows and columns set to the identity, into a matrix of the
  // stiffness pattern.
  Status assembleSystem(Eigen::SparseMatrix<double>& a, TissueTangent tangent = TissueTangent::material) const;
  Status assembleAndFactorise(SparseCholesky& chol);
  void updateNodalRotations();
  void ensureRestColumns(const std::vector<int>& nodes);
  Status factoriseRest();
  Status assembleCurrent();                                          // exact tangent into current_
  void precondition(const Eigen::MatrixXd& r, Eigen::MatrixXd& z) const;  // z = R̄ A₀⁻¹ R̄ᵀ r
  Status solvePcg(const Eigen::MatrixXd& b, Eigen::MatrixXd& x);     // current_ x = b, column-wise
  Eigen::VectorXd rotateToRest(const Eigen::VectorXd& v) const;    // R̄ᵀ v
  void rotateFromRest(Eigen::VectorXd& v) const;                   // v ← R̄ v

  CorotationalTetraForceField field_;
  Eigen::Matrix3Xd x_;
  Eigen::VectorXd freeForce_;
  std::vector<char> fixed_;
  Eigen::VectorXd regularisation_;
  Eigen::SparseMatrix<double> a_;
  std::vector<int> diagonalIndex_;   // index in a_.valuePtr() of each diagonal entry
  std::vector<int> fixedEntries_;    // off-diagonal entries on a fixed row or column
  SparseCholesky chol_;      // exact mode: the current tangent
  SparseCholesky restChol_;  // warped and pcg modes: A₀ at rest
  TissueSolverMode mode_ = TissueSolverMode::exact;
  TissueSolverMode activeMode_ = TissueSolverMode::exact;  // the mode of the current step
  bool exactOnce_ = false;
  bool restFactorised_ = false;
  TissueTangent tangent_ = TissueTangent::material;
  long tangentFallbacks_ = 0;

  // Exact mode: Y = L⁻¹ P H_vᵀ of the last compliance().
  Eigen::MatrixXd half_;
  // PCG mode: the exact tangent and A_v⁻¹ H_vᵀ of the last compliance().
  Eigen::SparseMatrix<double> current_;
  Eigen::MatrixXd pcgResponse_;
  double pcgTolerance_ = 1e-10;
  int pcgIterations_ = 0;
  // Warped mode.
  std::vector<std::vector<std::pair<int, double>>> nodeElements_;  // per node: (element, volume)
  std::vector<Mat3> nodal_;                 // R̄ per node
  std::unordered_map<int, int> restSlot_;   // node → its 3 columns in restColumns_
  // Per slot, A₀⁻¹ e_{3n+c} of a cached node (3N × 3): a list, so that caching one more node (a new
  // coupling point) copies nothing (one matrix grown by doubling cost a 10 ms copy mid-insertion).
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> restColumns_;
  int slots_ = 0;
  std::vector<int> slotNode_;               // per slot: the node it holds, -1 when free
  std::vector<std::uint64_t> slotUse_;      // per slot: the call of ensureRestColumns that last used it
  std::vector<int> freeSlots_;
  std::uint64_t useClock_ = 0;
  std::size_t cacheBudget_ = kDefaultRestCacheBudget;
  std::vector<int> activeSlots_;            // restSlot_ of each of activeNodes_ (warped)
  // Work buffers of response(): the const response() must not run on one object from two threads at once.
  mutable Eigen::VectorXd responseG_, responseNodes_;
  mutable Eigen::MatrixXd responseRhs_, responseX_;
  // response(λ, nodes): A₀⁻¹ restricted to the rows of those nodes and the columns of the active
  // DoFs (3·|nodes| × 3m), gathered again when either set changes; one matrix-vector product a call.
  mutable Eigen::MatrixXd gathered_;
  mutable std::vector<int> gatheredNodes_, gatheredActive_;
  std::vector<int> activeNodes_;            // nodes touched by the last H_v
  RowMatrix activeH_;                       // H̃ = H_v R̄ on the active nodes' DoFs: rows × 3·active
  Eigen::MatrixXd restActive_;              // A₀⁻¹ restricted to the active DoFs ...
  std::vector<int> restActiveNodes_;        // ... of these nodes (empty: to gather again)
  Eigen::MatrixXd restTimesH_;              // restActive_ H̃ᵀ (work buffer)
  std::vector<Eigen::Triplet<double>> triplets_;
};

}  // namespace needlesteer::engine
