#include "polar_rotations.hpp"

#include <algorithm>

namespace needlesteer::engine {
namespace {

// A double per lane, and the matching lane mask (all bits set where true). GCC's vector extensions:
// elementwise arithmetic and comparisons, a ? b : c per lane.
constexpr int kLanes = kPolarLanes;
typedef double Lanes __attribute__((vector_size(8 * kLanes)));
typedef long long Mask __attribute__((vector_size(8 * kLanes)));

struct Mat3Lanes {
  Lanes m[3][3];
};

inline void load(const Mat3* in, int count, Mat3Lanes& out) {
  for (int k = 0; k < kLanes; ++k) {
    const Mat3& a = in[std::min(k, count - 1)];  // spare lanes repeat the last one
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out.m[i][j][k] = a(i, j);
  }
}

// c = a b, or c = aᵀ b.
inline void multiply(const Mat3Lanes& a, const Mat3Lanes& b, Mat3Lanes& c) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
}
inline void multiplyTransposed(const Mat3Lanes& a, const Mat3Lanes& b, Mat3Lanes& c) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.m[i][j] = a.m[0][i] * b.m[0][j] + a.m[1][i] * b.m[1][j] + a.m[2][i] * b.m[2][j];
}

inline void select(const Mask& where, const Mat3Lanes& yes, Mat3Lanes& into) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) into.m[i][j] = where ? yes.m[i][j] : into.m[i][j];
}

static_assert(kLanes == 2, "anyLane() and the constants of polarRotationsNear() are written for two lanes");
inline bool anyLane(const Mask& m) { return (m[0] | m[1]) != 0; }

}  // namespace

unsigned polarRotationsNear(const Mat3* f, Mat3* r, int count, Mat3* s) {
  count = std::clamp(count, 0, kLanes);
  if (count == 0) return 0;
  Mat3Lanes F, R, G, dR, next;
  load(f, count, F);
  load(r, count, R);
  multiplyTransposed(R, F, G);
  const Mask none{0, 0};
  const Lanes one{1.0, 1.0};
  Mask done = none, failed = none;
  for (int it = 0; it < 6; ++it) {
    const Lanes s00 = G.m[0][0], s11 = G.m[1][1], s22 = G.m[2][2];
    const Lanes s01 = 0.5 * (G.m[0][1] + G.m[1][0]), s02 = 0.5 * (G.m[0][2] + G.m[2][0]),
                s12 = 0.5 * (G.m[1][2] + G.m[2][1]);
    const Lanes a0 = 0.5 * (G.m[2][1] - G.m[1][2]), a1 = 0.5 * (G.m[0][2] - G.m[2][0]),
                a2 = 0.5 * (G.m[1][0] - G.m[0][1]);
    // H = tr S · I − S (symmetric), its cofactors and determinant.
    const Lanes t = s00 + s11 + s22;
    const Lanes h00 = t - s00, h11 = t - s11, h22 = t - s22, h01 = -s01, h02 = -s02, h12 = -s12;
    const Lanes c00 = h11 * h22 - h12 * h12, c01 = h02 * h12 - h01 * h22, c02 = h01 * h12 - h02 * h11;
    const Lanes c11 = h00 * h22 - h02 * h02, c12 = h01 * h02 - h00 * h12, c22 = h00 * h11 - h01 * h01;
    const Lanes det = h00 * c00 + h01 * c01 + h02 * c02;
    // Positive definite by Sylvester's criterion, with margins relative to the scale of S.
    const Mask definite = (t > 0.0) & (h00 > 1e-3 * t) & (c22 > 1e-6 * t * t) & (det > 1e-9 * t * t * t);
    const Lanes k = 2.0 / (definite ? det : one);
    const Lanes w0 = k * (c00 * a0 + c01 * a1 + c02 * a2), w1 = k * (c01 * a0 + c11 * a1 + c12 * a2),
                w2 = k * (c02 * a0 + c12 * a1 + c22 * a2);
    const Lanes turn = w0 * w0 + w1 * w1 + w2 * w2;
    const Mask ok = definite & (turn < 1e-2);
    const Mask open = ~(done | failed);
    failed |= open & ~ok;
    const Mask active = open & ok;
    if (!anyLane(active)) break;
    // ΔR of the quaternion (1, v), v = ω/2: I + 2/(1 + |v|²) ([v]× + v vᵀ − |v|² I).
    const Lanes v0 = 0.5 * w0, v1 = 0.5 * w1, v2 = 0.5 * w2, vv = v0 * v0 + v1 * v1 + v2 * v2;
    const Lanes q = 2.0 / (1.0 + vv);
    dR.m[0][0] = 1.0 + q * (v0 * v0 - vv);
    dR.m[1][1] = 1.0 + q * (v1 * v1 - vv);
    dR.m[2][2] = 1.0 + q * (v2 * v2 - vv);
    dR.m[0][1] = q * (v0 * v1 - v2);
    dR.m[1][0] = q * (v0 * v1 + v2);
    dR.m[0][2] = q * (v0 * v2 + v1);
    dR.m[2][0] = q * (v0 * v2 - v1);
    dR.m[1][2] = q * (v1 * v2 - v0);
    dR.m[2][1] = q * (v1 * v2 + v0);
    multiply(R, dR, next);
    select(active, next, R);
    multiplyTransposed(dR, G, next);
    select(active, next, G);
    done |= active & (turn < 1e-16);
    if (!anyLane(~(done | failed))) break;
  }
  unsigned converged = 0;
  for (int k = 0; k < count; ++k) {
    if (!done[k]) continue;
    converged |= 1u << k;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[k](i, j) = R.m[i][j][k];
    // G = RᵀF of the last rotation (its skew part is at rounding)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s[k](i, j) = 0.5 * (G.m[i][j][k] + G.m[j][i][k]);
  }
  return converged;
}

}  // namespace needlesteer::engine
