#pragma once
// The plant of the simulated robot (robot_sim_server.hpp): an engine::Scene built from
// engine::sceneDescription(ModelParameters), whose robot is the simulated robot. Each step puts the
// plant's robot at the pose given and advances the plant by one Scene::step() (a failed step is rolled
// back by the engine); its outputs are the markers (the model points in the deformed mesh, with the
// plant's Gaussian noise σ = markers.noise, seed markers.seed) and the needle tip, in the plant's
// frame, which is the robot's frame [m]. Used from one thread: the server's plant thread.
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/scene.hpp"

namespace needlesteer::io {

class RobotSimPlant {
 public:
  static engine::Result<std::unique_ptr<RobotSimPlant>> create(const engine::ModelParameters& model);

  // The plant's initial needle base pose: the robot's home with a plant.
  const engine::Pose& needleBase() const { return needleBase_; }
  std::size_t markerCount() const { return scene_->observations().modelPoints().size(); }

  struct Output {
    std::vector<engine::Vec3> markers;  // with noise [m]
    engine::Vec3 tip = engine::Vec3::Zero();
  };
  // One plant step with its robot at `robot`; on failure the plant is as before the step.
  engine::Result<Output> step(const engine::Pose& robot);

 private:
  RobotSimPlant(engine::Scene scene, const engine::ModelParameters& model, const engine::Pose& base);

  std::optional<engine::Scene> scene_;
  engine::Pose needleBase_;
  double sigma_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace needlesteer::io
