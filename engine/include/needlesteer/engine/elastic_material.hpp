#pragma once
// ElasticMaterial: isotropic linear elasticity (the D matrix of paper eq. 2), SI units.
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::engine {

struct ElasticMaterial {
  double youngModulus = 0.0;  // E [Pa], > 0
  double poissonRatio = 0.0;  // nu, in (-1, 0.5): at the bounds lambda or mu is infinite

  // `where` names the owner in the message, e.g. "tissue region 2".
  Status validate(std::string_view where) const {
    std::ostringstream s;
    if (!std::isfinite(youngModulus) || youngModulus <= 0.0) {
      s << where << ": youngModulus = " << youngModulus << " Pa must be positive and finite";
      return makeError(s.str());
    }
    if (!std::isfinite(poissonRatio) || poissonRatio <= -1.0 || poissonRatio >= 0.5) {
      s << where << ": poissonRatio = " << poissonRatio << " must lie in (-1, 0.5)";
      return makeError(s.str());
    }
    return Status::success();
  }

  // Lame parameters: sigma = lambda tr(eps) I + 2 mu eps.
  double lameLambda() const {
    return youngModulus * poissonRatio / ((1.0 + poissonRatio) * (1.0 - 2.0 * poissonRatio));
  }
  double lameMu() const { return youngModulus / (2.0 * (1.0 + poissonRatio)); }
};

}  // namespace needlesteer::engine
