#pragma once
// Constraint-space solver of the paper's NLCP (eq. 18-20): find λ such that the final violations
// δ = δ_free + W λ and λ obey each block's law (constraint_block.hpp), by a projected ("modified")
// block Gauss-Seidel as in SOFA's GenericConstraintSolver. W = H A⁻¹ Hᵀ is dense, symmetric and
// positive semi-definite.
//
// Two phases: prepare(W, blocks) validates and factorises the diagonal blocks once; solve(δ_free, λ)
// can then be called many times with the same W (Algorithm 1 re-solves one W seven times per step),
// allocation-free after the first call.
//
// When every block is Bilateral or Sliding (the inserted needle) the laws are linear, so the fixed
// point of the sweep solves a linear system: prepare() also LU-factorises it and solve() becomes
// two triangular solves followed by one verifying sweep. Gauss-Seidel needs thousands of sweeps
// on such a W (the free needle's rigid modes couple every row), so this is the path that keeps the
// re-solves cheap. With ShaftFriction blocks instead of Sliding ones the problem is a convex quadratic one
// with bounds: solve() is exact too, by an active set on the Schur complement of those rows
// (boxed_active_set.hpp: which points stick and which slide at their bound, one Cholesky solve a guess,
// starting from the warm start's guess), followed by one verifying sweep.
//
// When the blocks are Bilateral and contacts (Unilateral, UnilateralFriction), without Sliding (the
// needle's tip on the foam before the puncture, the robot's base and the markers held), the bilateral
// rows L are eliminated exactly: λ_L = −W_LL⁻¹ (δ_L + W_LN λ_N), which leaves the contact rows N with
// the Schur complement W̃ = W_NN − W_NL W_LL⁻¹ W_LN and δ̃ = δ_N − W_NL W_LL⁻¹ δ_L. Gauss-Seidel then
// iterates on the contact blocks alone (a few sweeps: the stiff needle, which couples the base to
// the tip, is inside W̃), and the verifying sweeps on the whole problem follow as on the direct path.
// The direct path eliminates its bilateral rows the same way: a Cholesky factor of W_LL and the LU of
// the Schur complement on the sliding rows instead of the LU of the whole system (about half the
// work at the end of an insertion: 81 bilateral rows, 36 sliding).
#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "needlesteer/engine/boxed_active_set.hpp"
#include "needlesteer/engine/constraint_block.hpp"
#include "needlesteer/engine/result.hpp"

namespace needlesteer::engine {

struct GaussSeidelSettings {
  int maxIterations = 1000;
  // Absolute, in the units of δ (m for translational rows, rad for rotational ones): a sweep has
  // converged when no block's update changed its own violation by more than this, i.e.
  // max_b ‖W_bb Δλ_b‖∞ ≤ tolerance (SOFA's per-block error).
  double tolerance = 1e-10;
  // Iterate from the λ passed to solve() when it has the right size (an error if it is not finite);
  // else from zero. The direct path needs no start.
  bool warmStart = true;
  // Solve all-linear problems (only Bilateral and Sliding blocks) directly, see above.
  bool directLinear = true;
  // Eliminate the bilateral rows of problems with contacts and no Sliding block, see above.
  bool eliminateBilateral = true;
  // Compliance added to every diagonal entry of W (m/N): makes over-constrained, inconsistent
  // sets solvable as slightly soft constraints (SOFA's W + rI). 0 keeps the constraints hard.
  double regularisation = 0.0;
  // A diagonal block whose smallest LDLT pivot is below blockRegularisation × max_i W_ii gets
  // that same amount added to its diagonal, and is listed in regularisedBlocks().
  double blockRegularisation = 1e-9;
  // Largest accepted |W_ij − W_ji|, relative to max |W_ij|; W is symmetrised after the check.
  double symmetryTolerance = 1e-8;
};

struct SolveReport {
  int iterations = 0;     // sweeps run (1 on the direct path: the verifying sweep)
  double residual = 0.0;  // the convergence measure of the last sweep (see tolerance)
  bool converged = false;
};

class GaussSeidelSolver {
 public:
  using Settings = GaussSeidelSettings;

  GaussSeidelSolver() = default;
  explicit GaussSeidelSolver(const Settings& settings) : settings_(settings) {}

  const Settings& settings() const { return settings_; }
  // regularisation, blockRegularisation and symmetryTolerance take effect at the next prepare().
  void setSettings(const Settings& settings) { settings_ = settings; }

  // Validates W (square, finite, symmetric, non-negative diagonal) and the blocks (each row covered
  // exactly once, a size and friction coefficient that fit the law) and precomputes block inverses
  // (and, for all-linear problems, the LU factors of the direct path).
  Status prepare(const Eigen::MatrixXd& W, std::vector<ConstraintBlock> blocks);

  // λ is in/out: the warm start, then the solution. A solve that does not reach the tolerance within
  // maxIterations, or that meets a non-finite value, returns an error (λ keeps the last iterate).
  Result<SolveReport> solve(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda);

  bool prepared() const { return prepared_; }
  // BoxedActiveSet::setHysteresis for the exact path of the shaft's friction (kept across prepare()). With a
  // hysteresis, that path's answer is final: no verifying sweep, which would apply the exact law again.
  void setFrictionHysteresis(double force, double slip) { reduced_.boxed.setHysteresis(force, slip); }
  int rows() const { return static_cast<int>(W_.rows()); }
  const std::vector<ConstraintBlock>& blocks() const { return blocks_; }
  // The W actually solved: symmetrised and regularised.
  const Eigen::MatrixXd& compliance() const { return W_; }
  // δ = δ_free + W λ after the last successful solve (with the regularised W).
  const Eigen::VectorXd& violation() const { return delta_; }
  // Indices (into blocks()) of the diagonal blocks that were singular and got regularised.
  const std::vector<int>& regularisedBlocks() const { return regularisedBlocks_; }
  // Whether the last prepare() set up the direct path (all laws linear and the system regular).
  bool direct() const { return direct_; }
  // Whether it set up the elimination of the bilateral rows (contacts, no sliding, W_LL regular).
  bool eliminatesBilateral() const { return reduced_.active; }

 private:
  // Precomputed per block: the inverse of its diagonal block W_bb, 1 / (W_bb)_00, for the three-row
  // laws the inverse of the trailing 2×2 block (tangential or lateral), and for friction the
  // eigen-decomposition W_tt = Q diag(w) Qᵀ used to slide on the cone.
  struct BlockData {
    Eigen::Matrix<double, 6, 6> inverse = Eigen::Matrix<double, 6, 6>::Zero();
    double leadingInverse = 0.0;
    Eigen::Matrix2d trailingInverse = Eigen::Matrix2d::Zero();
    Eigen::Matrix2d tangentBasis = Eigen::Matrix2d::Identity();
    Eigen::Vector2d tangentCompliance = Eigen::Vector2d::Zero();
  };

  // The other rows N after the elimination of the bilateral ones L (see the header comment): the
  // contacts (Gauss-Seidel on W̃), or on the direct path the sliding rows (the Schur complement's LU).
  struct Reduced {
    bool active = false;  // contacts
    bool direct = false;  // the direct path
    std::vector<Eigen::Index> linearRows, otherRows;  // L and N, in the order of W
    Eigen::MatrixXd linearFactor;                     // L of W_LL = L Lᵀ
    Eigen::MatrixXd coupling;                         // W_LL⁻¹ W_LN
    Eigen::MatrixXd otherToLinear;                    // W_NL (contacts) or M_NL (direct)
    Eigen::MatrixXd W;                                // W̃ (contacts)
    Eigen::PartialPivLU<Eigen::MatrixXd> schur;       // M_NN − M_NL W_LL⁻¹ W_LN (direct)
    bool boxedDirect = false;                         // the direct path of ShaftFriction rows ...
    detail::BoxedActiveSet boxed;                     // ... on W_NN − W_NL W_LL⁻¹ W_LN
    std::vector<ConstraintBlock> blocks;              // the contact blocks, rows renumbered in N
    std::vector<BlockData> data;
    Eigen::VectorXd linearFree, delta, lambda;  // work: W_LL⁻¹ (rhs of L), δ̃ or rhs of N, λ_N
  };

  void prepareDirect();
  void prepareBoxed();
  // y = −W_LL⁻¹ δ_L into reduced_.linearFree and δ̃ = δ_N + W_NL y into reduced_.delta.
  void reduceFree(const Eigen::VectorXd& deltaFree);
  // False when the active set did not settle.
  bool solveBoxed(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda);
  void prepareReduced(double epsilon);
  // Splits the rows into L (the bilateral blocks) and N (the others), factorises W_LL and forms
  // W_LL⁻¹ W_LN; false when either set is empty or W_LL is not clearly positive definite.
  bool eliminateBilateral();
  void solveDirect(const Eigen::VectorXd& rhs, Eigen::VectorXd& lambda);
  // λ from λ_N (reduced_.lambda) and y (reduced_.linearFree), for both uses of Reduced.
  void backSubstitute(Eigen::VectorXd& lambda);
  // Runs the reduced iteration and sets λ (both parts) from it; false if it did not converge.
  bool solveReduced(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda);
  static double sweep(const Eigen::MatrixXd& W, const std::vector<ConstraintBlock>& blocks,
                      const std::vector<BlockData>& data, const Eigen::VectorXd& deltaFree,
                      Eigen::VectorXd& lambda, bool& finite);

  Settings settings_;
  Eigen::MatrixXd W_;
  std::vector<ConstraintBlock> blocks_;
  std::vector<BlockData> data_;
  std::vector<int> regularisedBlocks_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;  // of the fixed-point system, on the direct path
  Eigen::VectorXd rhs_;
  bool direct_ = false;
  Reduced reduced_;
  Eigen::VectorXd delta_;
  bool prepared_ = false;
};

// Signorini residual of the unilateral rows (Unilateral, and the normal rows of UnilateralFriction),
// in the units of δ: max |min(δ_n, W_nn λ_n)| (the force is scaled by its compliance so that both
// sides are displacements). Zero exactly when δ_n ≥ 0, λ_n ≥ 0 and δ_n λ_n = 0.
double complementarityError(const Eigen::MatrixXd& W, const std::vector<ConstraintBlock>& blocks,
                            const Eigen::VectorXd& delta, const Eigen::VectorXd& lambda);

// Coulomb cone residual of the UnilateralFriction blocks, in N: max(0, ‖λ_t‖ − μ_s λ_n), and −λ_n
// where the normal force is negative.
double frictionConeError(const std::vector<ConstraintBlock>& blocks, const Eigen::VectorXd& lambda);

}  // namespace needlesteer::engine
