#include "robot_sim_plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace needlesteer::io {

engine::Result<std::unique_ptr<RobotSimPlant>> RobotSimPlant::create(const engine::ModelParameters& model) {
  // The model's values as the scenario keys name them (docs/scenario-format.md).
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(model.tissueE)) return engine::Error{"robot-sim plant: tissue.E must be > 0"};
  if (!(model.tissueNu > -1 && model.tissueNu < 0.5)) return engine::Error{"robot-sim plant: tissue.nu must be in (-1, 0.5)"};
  if (model.cells[0] < 1 || model.cells[1] < 1 || model.cells[2] < 1) {
    return engine::Error{"robot-sim plant: tissue.cells must be >= 1 each"};
  }
  if (!positive(model.needleE)) return engine::Error{"robot-sim plant: needle.E must be > 0"};
  if (!positive(model.dN)) return engine::Error{"robot-sim plant: d_n must be > 0"};
  if (!(model.muN >= 0) || !std::isfinite(model.muN)) return engine::Error{"robot-sim plant: mu_n must be >= 0"};
  if (!(model.markerNoise >= 0) || !std::isfinite(model.markerNoise)) {
    return engine::Error{"robot-sim plant: markers.noise must be a finite number >= 0"};
  }
  engine::SceneDescription d = engine::sceneDescription(model);
  const engine::Pose base = d.needleBase;
  auto scene = engine::Scene::create(std::move(d));
  if (!scene) return engine::Error{"robot-sim plant: " + scene.error()};
  std::unique_ptr<RobotSimPlant> p(new RobotSimPlant(std::move(*scene), model, base));
  // markers.hold: the foam held at its markers' rest positions, as the closed loop's plant
  // (engine::ModelParameters::holdMarkers): the same plant as `needlesteer-cli insert` simulates.
  if (model.holdMarkers) {
    std::vector<engine::Vec3> rest;
    for (const auto& m : p->scene_->observations().modelPoints()) rest.push_back(m.position(p->scene_->tissue().positions()));
    p->scene_->setObservations(std::move(rest));
  }
  p->scene_->setRobotPose(base);
  return p;
}

RobotSimPlant::RobotSimPlant(engine::Scene scene, const engine::ModelParameters& model, const engine::Pose& base)
    : scene_(std::move(scene)), needleBase_(base), current_(base), sigma_(model.markerNoise), rng_(model.markerSeed) {}

engine::Result<RobotSimPlant::Output> RobotSimPlant::step(const engine::Pose& robot,
                                                          const std::function<void(const Output&)>& onIncrement) {
  const engine::Pose from = current_;
  const double distance = (robot.position - from.position).norm();
  const double angle = from.orientation.angularDistance(robot.orientation);
  if (!(distance <= kMaxJump) || !(angle <= kMaxJumpRotation)) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the robot moved %.1f mm and %.1f deg since the plant's last step: more than one step follows "
                  "(%.0f mm, %.1f deg)",
                  distance * 1e3, angle * 180 / M_PI, kMaxJump * 1e3, kMaxJumpRotation * 180 / M_PI);
    return engine::Error{text};
  }
  const double increments = std::ceil(std::max(distance / kMaxTranslation, angle / kMaxRotation) - 1e-9);
  const int n = std::clamp(static_cast<int>(increments), 1, kMaxIncrements);
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    engine::Pose p;
    p.position = k == n ? robot.position : engine::Vec3(from.position + s * (robot.position - from.position));
    p.orientation = k == n ? robot.orientation : from.orientation.slerp(s, robot.orientation);
    scene_->setRobotPose(p);
    auto r = scene_->step();
    if (!r) {
      scene_->setRobotPose(current_);
      return engine::Error{r.error()};
    }
    current_ = p;
    ++increments_;
    if (k < n && onIncrement) onIncrement(output());
  }
  return output();
}

RobotSimPlant::Output RobotSimPlant::output() {
  Output out;
  const auto& x = scene_->tissue().positions();
  for (const auto& m : scene_->observations().modelPoints()) {
    engine::Vec3 v = m.position(x);
    if (sigma_ > 0) v += sigma_ * engine::Vec3(noise_(rng_), noise_(rng_), noise_(rng_));
    out.markers.push_back(v);
  }
  out.tip = scene_->needle().tipPosition();
  return out;
}

}  // namespace needlesteer::io
