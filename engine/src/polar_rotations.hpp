#pragma once
// Polar rotations of deformation gradients, two elements at a time, by Newton's method on the
// rotation itself (CorotationalTetraForceField::updateRotations, eq. (11) of the paper needs R_e of
// every tetrahedron at every step).
//
// The polar rotation of F is the R for which RᵀF is symmetric (and positive definite). With G = RᵀF,
// S = sym(G) and a the axial vector of skew(G), a small turn ΔR = I + [ω]× makes ΔRᵀG symmetric to
// first order when
//     (tr S · I − S) ω = 2a          (for a symmetric S, [ω]×S + S[ω]× = [(tr S · I − S) ω]×).
// Each iteration applies that turn as the rotation of the unit quaternion (1, ω/2)/|·| (the Cayley
// transform of ω/2: exactly orthogonal, no square root). Convergence is quadratic; from the element's
// rotation of the previous step, a needle step away, it takes two or three iterations. tr S · I − S is
// the Hessian of tr(RᵀF) on the rotations: positive definite at the polar rotation while det F > 0,
// which is how a lane knows it converged to that fixed point and not to another.
//
// The lanes run side by side in one SSE2 register (x86-64's baseline): the iterations are a chain of
// dependent divisions, and independent chains keep the processor busy where one leaves it waiting.
// (Four lanes in a 32-byte vector without AVX spilled to the stack and gained little.)
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

constexpr int kPolarLanes = 2;

// For each lane k < count (1 to kPolarLanes): f[k] a deformation gradient with det > 0, r[k] a
// rotation near its polar rotation, replaced by that rotation (to |ω| < 1e-8, whose error, O(|ω|²), is
// at rounding), and s[k] = sym(RᵀF) with that rotation (the stretch the elastic force needs).
// Returns the bit mask of the lanes that converged. A lane fails, and keeps r[k] unchanged, when its
// Hessian is not clearly positive definite, when an iteration would turn it by more than 0.1 rad, or
// after 6 iterations: the caller then uses a method that starts from nothing.
unsigned polarRotationsNear(const Mat3* f, Mat3* r, int count, Mat3* s);

}  // namespace needlesteer::engine
