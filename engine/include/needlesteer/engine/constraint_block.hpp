#pragma once
// One constraint of the constraint-space problem (paper eq. 18-20): a run of consecutive rows of
// H, δ, λ and W that obeys one law. Sign convention (SOFA's): δ = δ_free + W λ, and a positive
// normal force λ_n pushes the objects apart (increases δ_n).

namespace needlesteer::engine {

enum class ConstraintLaw {
  // δ = 0 on every row (1 to 6 rows): coupling points, needle base, observation points.
  Bilateral,
  // One row, Signorini: δ ≥ 0, λ ≥ 0, δ λ = 0 (frictionless contact).
  Unilateral,
  // Three rows: normal, then two orthonormal tangents. Signorini on the normal and Coulomb friction
  // ‖λ_t‖ ≤ μ_s λ_n: sticking (δ_t = 0) inside the cone, sliding against δ_t on its boundary
  // (the penetration constraint H_φ of Section III-C).
  UnilateralFriction,
  // Three rows: needle axis, then two lateral directions (the sliding constraint H_ψ). The lateral
  // rows are bilateral; the axial force is μ_n times the axial force that would stick the point
  // (the paper's penetration resistance coefficient μ_n ∈ [0, 1]: 0 slides freely, 1 sticks). Not
  // Coulomb: the resistance is proportional to the would-be slip, not to a normal force, so a point
  // slips by (1 − μ_n) of its free axial violation when W is decoupled. This is the law's fixed
  // point, independent of the solver's tolerance and iterations. The authors' public code scales
  // the Gauss-Seidel increment by μ_n instead (an under-relaxation whose fixed point is sticking);
  // docs/validation.md, "Known deviations", says why that is not used.
  Sliding,
  // Three rows like Sliding, with rate-independent friction on the axial row (docs/mechanics.md): a bound
  // b ≥ 0 [N] (∞: sticks); the point sticks (δ_a = 0) while its force stays within ±b, and slides at the
  // bound, against the slip, beyond it. b is the shaft's friction per unit length times the length a
  // point stands for (InsertionParameters::shaftFrictionPerLength). Unlike Sliding, its drag does not
  // scale with the step size.
  ShaftFriction,
};

struct ConstraintBlock {
  ConstraintLaw law = ConstraintLaw::Bilateral;
  int firstRow = 0;
  int rows = 1;
  // μ_s (UnilateralFriction, ≥ 0), μ_n (Sliding, in [0, 1]) or the axial bound b [N] (ShaftFriction, ≥ 0,
  // may be ∞); 0 otherwise.
  double friction = 0.0;
};

}  // namespace needlesteer::engine
