#include "needlesteer/engine/needle_properties.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace needlesteer::engine {
namespace {

Error badParameter(const char* name, double value, const char* unit, const char* why) {
  std::ostringstream s;
  s.precision(6);
  s << "needle property " << name << " = " << value << unit << " is invalid: " << why;
  return makeError(s.str());
}

}  // namespace

Status NeedleProperties::validateSection() const {
  // `!(x > 0)` also rejects NaN.
  if (!std::isfinite(outerDiameter) || !(outerDiameter > 0.0)) {
    return badParameter("outerDiameter", outerDiameter, " m", "must be a positive finite number");
  }
  if (!std::isfinite(innerDiameter) || innerDiameter < 0.0) {
    return badParameter("innerDiameter", innerDiameter, " m", "must be finite and >= 0 (0: solid rod)");
  }
  if (innerDiameter >= outerDiameter) {
    std::ostringstream s;
    s << "needle property innerDiameter = " << innerDiameter << " m is invalid: must be smaller than "
      << "outerDiameter = " << outerDiameter << " m";
    return makeError(s.str());
  }
  if (!std::isfinite(youngModulus) || !(youngModulus > 0.0)) {
    return badParameter("youngModulus", youngModulus, " Pa", "must be a positive finite number");
  }
  if (!(poissonRatio > -1.0 && poissonRatio < 0.5)) {
    return badParameter("poissonRatio", poissonRatio, "", "must lie in (-1, 0.5)");
  }
  return Status::success();
}

Status NeedleProperties::validate() const {
  if (!std::isfinite(length) || !(length > 0.0)) {
    return badParameter("length", length, " m", "must be a positive finite number");
  }
  if (beamCount < 1) {
    return badParameter("beamCount", beamCount, "", "must be at least 1");
  }
  return validateSection();
}

double NeedleProperties::area() const {
  const double d2 = outerDiameter * outerDiameter;
  const double i2 = innerDiameter * innerDiameter;
  return std::numbers::pi / 4.0 * (d2 - i2);
}

double NeedleProperties::secondMoment() const {
  return std::numbers::pi / 64.0 * (std::pow(outerDiameter, 4) - std::pow(innerDiameter, 4));
}

double NeedleProperties::polarMoment() const { return 2.0 * secondMoment(); }

double NeedleProperties::shearModulus() const { return youngModulus / (2.0 * (1.0 + poissonRatio)); }

double NeedleProperties::shearCoefficient() const {
  const double nu = poissonRatio;
  const double m = innerDiameter / outerDiameter;
  const double m2 = m * m;
  const double p = (1.0 + m2) * (1.0 + m2);
  return 6.0 * (1.0 + nu) * p / ((7.0 + 6.0 * nu) * p + (20.0 + 12.0 * nu) * m2);
}

double NeedleProperties::shearArea() const { return shearCoefficient() * area(); }

BeamSection NeedleProperties::section() const {
  return BeamSection{youngModulus, shearModulus(), area(), secondMoment(), polarMoment(),
                     shearCoefficient(), shearArea()};
}

}  // namespace needlesteer::engine
