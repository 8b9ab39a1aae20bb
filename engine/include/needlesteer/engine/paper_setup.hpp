#pragma once
// The experimental set-up of the paper (§V, §VI-A), in SI units: the defaults of the demo case.
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine::paper {

// Foam block 120 × 60 × 10 mm, fixed at its four corners (§V-3).
inline const Vec3 kFoamSize{0.120, 0.060, 0.010};
inline constexpr double kFoamYoungModulus = 1300.0;  // Pa (§V-B)
inline constexpr double kFoamPoissonRatio = 0.45;     // not given by the paper: a soft foam's usual value
// 21-gauge, 12 cm Sterican needle (§V-A).
inline constexpr double kNeedleLength = 0.120;
inline constexpr double kNeedleOuterDiameter = 0.8192e-3;
inline constexpr double kNeedleInnerDiameter = 0.514e-3;
inline constexpr double kInsertionDepth = 0.080;  // 8 cm (§VI-A)

}  // namespace needlesteer::engine::paper
